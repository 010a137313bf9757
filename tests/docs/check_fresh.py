#!/usr/bin/env python3
"""The committed generated docs match the program: regenerates the cheap parts (cli.md,
solvers.md, experiments.md, the README's solver table) from a freshly built omnilrf into a
scratch copy of README.md + docs/ and fails, naming each stale file, when they differ.

    check_fresh.py --omnilrf BINARY --source REPO_ROOT
"""
import argparse
import difflib
import pathlib
import shutil
import subprocess
import sys
import tempfile

REFRESH = "scripts/gen-docs.py --omnilrf build/ci/bin/omnilrf --out docs"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--omnilrf", required=True)
    parser.add_argument("--source", required=True)
    args = parser.parse_args()
    source = pathlib.Path(args.source)
    with tempfile.TemporaryDirectory(prefix="omnilrf-docs-") as scratch:
        scratch = pathlib.Path(scratch)
        shutil.copytree(source / "docs", scratch / "docs")
        shutil.copy(source / "README.md", scratch / "README.md")
        proc = subprocess.run([sys.executable, str(source / "scripts" / "gen-docs.py"),
                               "--omnilrf", args.omnilrf, "--out", str(scratch / "docs")],
                              capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            print("gen-docs.py failed:\n" + proc.stdout + proc.stderr)
            return 1
        stale = 0
        fresh_files = sorted(p.relative_to(scratch) for p in scratch.rglob("*") if p.is_file())
        for rel in fresh_files:
            committed = source / rel
            fresh = (scratch / rel).read_text(encoding="utf-8").splitlines(keepends=True)
            old = committed.read_text(encoding="utf-8").splitlines(keepends=True) \
                if committed.exists() else []
            if fresh == old:
                continue
            stale += 1
            what = "is stale" if committed.exists() else "is missing"
            print(f"{rel} {what}: run {REFRESH} (from the repository root) and commit it")
            diff = list(difflib.unified_diff(old, fresh, "committed/" + str(rel),
                                             "generated/" + str(rel), n=1))
            sys.stdout.writelines(diff[:40])
            if len(diff) > 40:
                print(f"... ({len(diff) - 40} more diff lines)")
        if stale:
            return 1
        print(f"docs fresh: {len(fresh_files)} files match what {REFRESH} writes")
        return 0


if __name__ == "__main__":
    sys.exit(main())
