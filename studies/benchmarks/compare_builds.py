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

A change of the numerics moves a contact task's homotopy to another path,
and one instance's iterations then say little: `--seeds 1,2,3,4` solves
each task once per guess seed (a copy of its file with `[guess] seed`
set), and the table ends with the sums over all instances (the medians'
CPU time, iterations) and how many instances need fewer and more
iterations after.

usage: studies/benchmarks/compare_builds.py --before BIN --after BIN
           [--runs 3] [--tasks gait,perturbation,falling,getting_up]
           [--flags "--linear-solver ldl"] [--seeds 1,2,3,4]
"""
import argparse
import filecmp
import os
import re
import shlex
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import thesis_tasks  # noqa: E402  (solve, child_cpu_seconds, task_name)

COMPARED_FILES = ("trajectory.csv", "multipliers.csv")
SHIPPED_TASKS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                             "..", "workbench", "tasks")
SECTION = re.compile(r"^\s*\[([^\]]+)\]")
SEED = re.compile(r"^\s*seed\s*=")


def task_file(task):
    """The file of a task given by name (a shipped task) or by path."""
    if task.endswith(".toml"):
        return task
    return os.path.join(SHIPPED_TASKS, task + ".toml")


def with_seed(task, seed, directory):
    """A copy of the task's file in `directory` with `[guess] seed = seed`
    (the line replaced, or added to [guess], or a [guess] table added)."""
    source = task_file(task)
    try:
        with open(source) as f:
            lines = f.read().splitlines()
    except OSError as error:
        sys.exit(f"--tasks: cannot read '{source}': {error.strerror}")
    out, section, written = [], None, False
    for line in lines:
        header = SECTION.match(line)
        if header:
            if section == "guess" and not written:
                out.append(f"seed = {seed}")
                written = True
            section = header.group(1).strip()
        elif section == "guess" and SEED.match(line):
            line = f"seed = {seed}"
            written = True
        out.append(line)
    if not written:
        if section != "guess":
            out.append("[guess]")
        out.append(f"seed = {seed}")
    path = os.path.join(directory,
                        f"{thesis_tasks.task_name(source)}_seed{seed}.toml")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
    return path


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
    if len(rows) > 1:
        sums = [sum(statistics.median(row[k]) for row in rows) for k in (1, 2)]
        iterations = [sum(row[4][k]["iterations"] for row in rows)
                      for k in (0, 1)]
        fewer = sum(row[4][1]["iterations"] < row[4][0]["iterations"]
                    for row in rows)
        more = sum(row[4][1]["iterations"] > row[4][0]["iterations"]
                   for row in rows)
        lines.append(
            f"| all {len(rows)} | {sums[0]:.1f} | {sums[1]:.1f} | "
            f"{sums[1] / sums[0]:.3f} | | {iterations[0]} / {iterations[1]} "
            f"({fewer} instances with fewer after, {more} with more) | | |")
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
    parser.add_argument("--seeds", default="",
                        help="guess seeds, each task solved once per seed")
    args = parser.parse_args()
    if args.runs < 1:
        sys.exit("--runs: expected a positive number of rounds")
    try:
        seeds = [int(s) for s in args.seeds.split(",")] if args.seeds else []
    except ValueError:
        sys.exit(f"--seeds: expected integers separated by commas, got "
                 f"'{args.seeds}'")
    for option, path in (("--before", args.before), ("--after", args.after)):
        if not os.access(path, os.X_OK):
            sys.exit(f"{option}: no executable file '{path}'")
    flags = shlex.split(args.flags)
    scratch = tempfile.mkdtemp(prefix="compare_builds_")
    tasks = args.tasks.split(",")
    if seeds:
        tasks = [with_seed(t, s, scratch) for t in tasks for s in seeds]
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
