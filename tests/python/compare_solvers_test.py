"""examples/python/compare_solvers.py prints the numbers of `omnilrf match basin` for the same log,
solvers, stride, seed and pairs (timing aside). Needs the real data (skips without it)."""
import json
import os
import pathlib
import subprocess
import sys
import tempfile


def scratch_base():
    """$OMNILRF_TEST_TMP (set by CTest; created here) or the system temp folder."""
    base = os.environ.get("OMNILRF_TEST_TMP")
    if base:
        os.makedirs(base, exist_ok=True)
    return base

source = pathlib.Path(__file__).resolve().parents[2]
data = pathlib.Path(os.environ.get("OMNILRF_DATA") or source / ".." / "shared" / "data")
if (source / "data" / "real").is_dir() and not os.environ.get("OMNILRF_DATA"):
    data = source / "data" / "real"
log = data / "carmen" / "intel-corrected.log.gz"
if not log.is_file():
    print(f"skipped: real data not found: {log} (scripts/fetch-data.sh)")
    sys.exit(77)
out = pathlib.Path(tempfile.mkdtemp(dir=scratch_base()))
common = ["--log", str(log), "--stride", "3", "--max-pairs", "6"]
solvers = ["--solver", "icp-line", "--solver", "ceres"]
subprocess.run([sys.executable, str(source / "examples" / "python" / "compare_solvers.py"), *common,
                *solvers, "--json", str(out / "py.json")], check=True)
subprocess.run([os.environ["OMNILRF_BINARY"], "match", "basin", *common, *solvers, "--json",
                str(out / "cli.json")], check=True, stdout=subprocess.DEVNULL)
py = json.load(open(out / "py.json"))["solvers"]
cli = json.load(open(out / "cli.json"))["solvers"]
assert len(py) == len(cli) == 2, (py, cli)
for a, b in zip(py, cli):
    differ = {k: (a[k], b[k]) for k in a if "ms" not in k and "time" not in k and a[k] != b[k]}
    assert not differ, f"{a['name']}: {differ}"
print("compare_solvers.py equals omnilrf match basin for", [a["name"] for a in py])
