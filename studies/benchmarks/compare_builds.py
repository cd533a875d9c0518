#!/usr/bin/env python3
"""Benchmark: two builds of the workbench on the thesis tasks, in turn.

On a machine whose speed drifts between runs, a before/after ratio is
only fair from runs that alternate: each round solves every task with
both builds, one right after the other, and the order of the two builds
flips from round to round. Prints per task: the median process CPU time
of `workbench solve TASK` (s) of each build over the rounds, the median
of the rounds' paired ratios (after / before), the range of those ratios,
the Ipopt iterations and task objectives of the last round, and whether
the two builds' trajectory.csv and multipliers.csv are equal byte for
byte (then their paths are the same and the ratio is the cost alone).

usage: studies/benchmarks/compare_builds.py --before BIN --after BIN
           [--runs 3] [--tasks gait,perturbation,falling,getting_up]
           [--flags "--linear-solver ldl"]
"""
import argparse
import filecmp
import os
import shlex
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import thesis_tasks  # noqa: E402  (solve, child_cpu_seconds, task_name)

COMPARED_FILES = ("trajectory.csv", "multipliers.csv")


def same_results(before_dir, after_dir):
    """Whether both result folders hold byte-equal COMPARED_FILES."""
    return all(
        filecmp.cmp(os.path.join(before_dir, f), os.path.join(after_dir, f),
                    shallow=False) for f in COMPARED_FILES)


def timed_solve(workbench, task, flags, out):
    before = thesis_tasks.child_cpu_seconds()
    summary = thesis_tasks.solve(workbench, task, flags, out, counter="")
    return thesis_tasks.child_cpu_seconds() - before, summary


def comparison_table(rows):
    lines = [
        "| task | before: CPU time [s] | after: CPU time [s] | after / before "
        "(median of paired rounds) | paired ratios (min – max) | iterations "
        "before / after | task objective before / after | results equal |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, before_cpu, after_cpu, ratios, last, equal in rows:
        objective = " / ".join(
            f"{s.get('task_objective', s.get('objective', float('nan'))):.4g}"
            for s in last)
        lines.append(
            f"| {name} | {statistics.median(before_cpu):.1f} | "
            f"{statistics.median(after_cpu):.1f} | "
            f"{statistics.median(ratios):.3f} | {min(ratios):.3f} – "
            f"{max(ratios):.3f} | {last[0]['iterations']} / "
            f"{last[1]['iterations']} | {objective} | "
            f"{'yes' if equal else 'no'} |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", required=True, help="workbench binary")
    parser.add_argument("--after", required=True, help="workbench binary")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--tasks",
                        default="gait,perturbation,falling,getting_up")
    parser.add_argument("--flags", default="",
                        help="options added to every solve")
    args = parser.parse_args()
    if args.runs < 1:
        sys.exit("--runs: expected a positive number of rounds")
    for option, path in (("--before", args.before), ("--after", args.after)):
        if not os.access(path, os.X_OK):
            sys.exit(f"{option}: no executable file '{path}'")
    flags = shlex.split(args.flags)
    tasks = args.tasks.split(",")
    scratch = tempfile.mkdtemp(prefix="compare_builds_")
    cpu = {(t, b): [] for t in tasks for b in ("before", "after")}
    last = {}
    for r in range(args.runs):
        order = ("before", "after") if r % 2 == 0 else ("after", "before")
        for task in tasks:
            name = thesis_tasks.task_name(task)
            for build in order:
                binary = args.before if build == "before" else args.after
                out = os.path.join(scratch, f"{name}_{build}")
                seconds, summary = timed_solve(binary, task, flags, out)
                cpu[(task, build)].append(seconds)
                last[(task, build)] = summary
                print(f"  round {r + 1}, {name}, {build}: {seconds:.1f} s CPU, "
                      f"{summary['iterations']} iterations", flush=True)
    rows = []
    for task in tasks:
        name = thesis_tasks.task_name(task)
        before_cpu, after_cpu = cpu[(task, "before")], cpu[(task, "after")]
        ratios = [a / b for a, b in zip(after_cpu, before_cpu)]
        equal = same_results(os.path.join(scratch, f"{name}_before"),
                             os.path.join(scratch, f"{name}_after"))
        rows.append((name, before_cpu, after_cpu, ratios,
                     (last[(task, "before")], last[(task, "after")]), equal))
    print()
    print(comparison_table(rows))
    print(f"(result folders of the last round in {scratch})")


if __name__ == "__main__":
    main()
