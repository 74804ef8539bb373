#!/usr/bin/env python3
"""Compares two plots-bench CSVs run by run.

    scripts/compare_runs.py BASE.csv NEW.csv

Both files are `plots-bench --csv` output. Runs are matched by (environment,
agent, seed). Per (environment, agent) pair this prints whether every run
has the same outcome, episodes, steps, backtracks and plan length (or how many
differ or are missing from one side), and the paired mean difference in
episodes (NEW - BASE) with its standard error over the matched runs.

This is how a change that must not change behaviour (a refactor, a speed-up)
proves it, and how a change to an agent's rules reports what it moved.

Exit codes: 0 every run identical; 1 some run differs or is missing;
2 bad arguments or an unreadable file.
"""
import argparse
import collections
import csv
import math
import sys

COMPARED = ["outcome", "episodes", "steps", "backtracks", "plan_length"]


class InputError(Exception):
    pass


def load(path):
    try:
        with open(path, newline="") as handle:
            reader = csv.DictReader(handle)
            missing = [field for field in ["environment", "agent", "seed"] + COMPARED
                       if field not in (reader.fieldnames or [])]
            if missing:
                raise InputError(f"{path}: not a plots-bench CSV (no column {missing[0]!r})")
            return {(row["environment"], row["agent"], row["seed"]): row for row in reader}
    except OSError as error:
        raise InputError(f"{path}: {error.strerror}") from None


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("base")
    parser.add_argument("new")
    args = parser.parse_args()
    try:
        base, new = load(args.base), load(args.new)
    except InputError as error:
        print(f"compare_runs.py: {error}", file=sys.stderr)
        return 2

    pairs = collections.defaultdict(list)
    for key in sorted(set(base) | set(new)):
        pairs[key[:2]].append(key)
    all_identical = True
    for (environment, agent), keys in sorted(pairs.items()):
        missing = [key for key in keys if key not in base or key not in new]
        matched = [key for key in keys if key in base and key in new]
        differing = [key for key in matched if any(base[key][f] != new[key][f] for f in COMPARED)]
        diffs = [float(new[key]["episodes"]) - float(base[key]["episodes"]) for key in matched]
        n = len(diffs)
        mean = sum(diffs) / n if n else 0.0
        se = math.sqrt(sum((d - mean) ** 2 for d in diffs) / (n - 1) / n) if n > 1 else 0.0
        if differing or missing:
            all_identical = False
            status = f"{len(differing)} differ, {len(missing)} missing"
        else:
            status = "identical"
        print(f"{environment:10s} {agent:16s} {status:24s} mean diff {mean:+.2f} +- {se:.2f}")
    return 0 if all_identical else 1


if __name__ == "__main__":
    sys.exit(main())
