#!/usr/bin/env python3
"""Compares two scan matchers on the convergence basin of a CARMEN log (the protocol of
../shared/data/README.md), through the omnilrf Python module. Prints what `omnilrf match basin`
prints for the same log, solvers, stride, seed and pairs; with --json, writes its JSON's
"solvers" list, so the two can be compared number for number:

    PYTHONPATH=build/release/python examples/python/compare_solvers.py \\
        --log ../shared/data/carmen/intel-corrected.log.gz --stride 3 --max-pairs 20
    build/release/bin/omnilrf match basin --log ../shared/data/carmen/intel-corrected.log.gz \\
        --stride 3 --max-pairs 20 --solver icp-line --solver ceres --json cli.json
"""
import argparse
import json
import sys

import omnilrf


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--log", required=True, help="CARMEN log or ROS1 bag")
    parser.add_argument("--solver", action="append", help="solver name (twice; default icp-line, ceres)")
    parser.add_argument("--stride", type=int, default=3)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--max-pairs", type=int, default=20)
    parser.add_argument("--json", help="write the per-solver results here")
    args = parser.parse_args()
    names = args.solver or ["icp-line", "ceres"]
    results = []
    print(f"{'solver':22} {'grid':>8} {'median_ms':>10} {'evaluations':>12}")
    for name in names:
        try:
            r = omnilrf.basin(args.log, name, stride=args.stride, seed=args.seed,
                              max_pairs=args.max_pairs)
        except omnilrf.Error as e:
            sys.exit(f"compare_solvers: error: {e}")
        results.append(r)
        print(f"{r['name']:22} {r['grid_average']:8.3f} {r['median_ms_per_pair']:10.3f} "
              f"{r['mean_evaluations']:12.1f}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"solvers": results}, f, indent=2)


if __name__ == "__main__":
    main()
