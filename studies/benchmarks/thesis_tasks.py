#!/usr/bin/env python3
"""Benchmark: the four thesis tasks, per complementarity setting.

Settings: `default` (the shipped task file as it is), `relaxed` (the
relaxed homotopy of eight epsilons the task files shipped before the
elastic mode; falling from 0.01), `thesis` (1st-order trapezoidal,
explicit dynamics, strict complementarity, limited-memory Hessian, Table
4.1's torque limits, the gait on 4 then 49 knots as in thesis §4.6.1), and
any `--extra NAME=FLAGS` (e.g. `--extra "scale1=--effort-scale 1"`).

Prints per task and setting (medians over --runs where a time is
concerned): the process CPU time of the whole command (s), Ipopt
iterations, CPU ms per iteration split into Hessian / Jacobian / linear
solver (Ipopt's augmented-system solves) / rest (Ipopt itself, values,
gradients), status, task objective (without a strategy's own penalty or
slack term), complementarity residuals (normal pairs m N, friction N m/s)
and, from `workbench analyze --no-rollout`, the largest eta per unit (m,
rad, m/s, rad/s; thesis eq. 4.5.8). The thesis's wall times (minutes,
Ryzen 5 PRO 4650U) are given beside the CPU times with their ratio.
With the MUMPS counter (build/studies/libmumps_call_counter.so, preloaded;
--mumps-counter '' turns it off) it also prints MUMPS factorizations per
Ipopt iteration, CPU ms per factorization and per solve, and the largest
number of delayed pivots of a factorization.

usage: studies/benchmarks/thesis_tasks.py [--runs 1] [--tasks gait,...]
           [--settings default,relaxed,thesis] [--extra NAME=FLAGS]...
           [--workbench build/workbench/cli/workbench] [--keep DIR]
           [--mumps-counter build/studies/libmumps_call_counter.so]
           [--update docs/results.md [--note TEXT]]

--update writes the table (with the command line and --note, e.g. what
else ran on the machine) between the markers `<!-- speed benchmark table:
begin -->` and `<!-- speed benchmark table: end -->` of that file.
"""
import argparse
import csv
import json
import os
import resource
import shlex
import statistics
import subprocess
import sys
import tempfile

RELAXED = "0.1,0.03,0.01,0.003,0.001,1e-4,1e-5,1e-6"
RELAXED_FALLING = "0.01,0.003,0.001,1e-4,1e-5,1e-6"

SETTINGS = {
    "default": [],
    "relaxed": ["--strategy", "relaxed", "--homotopy", RELAXED],
    "thesis": ["--scheme", "trapezoidal", "--form", "explicit",
               "--strategy", "strict", "--hessian", "limited-memory",
               "--effort-scale", "1"],
}

THESIS_MINUTES = {"gait": 38, "perturbation": 14, "falling": 83,
                  "getting_up": 37}

# Knot sequences of the thesis's own runs where they differ from the task's.
THESIS_KNOTS = {"gait": "4,49"}

UNITS = ["m", "rad", "m/s", "rad/s"]


def task_name(task):
    return os.path.splitext(os.path.basename(task))[0]


def child_cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def flags_for(setting, name, extra):
    if setting in extra:
        return shlex.split(extra[setting])
    flags = list(SETTINGS[setting])
    if setting == "relaxed" and name == "falling":
        flags[flags.index("--homotopy") + 1] = RELAXED_FALLING
    if setting == "thesis" and name in THESIS_KNOTS:
        flags += ["--knots", THESIS_KNOTS[name]]
    return flags


def solve(workbench, task, flags, out, counter):
    env = dict(os.environ)
    counts = out + ".mumps_counts"
    if counter:
        env["LD_PRELOAD"] = os.path.abspath(counter)
        env["WORKBENCH_MUMPS_COUNTS"] = counts
    completed = subprocess.run([workbench, "solve", task, "--out", out] + flags,
                               capture_output=True, text=True, env=env)
    if completed.returncode not in (0, 3):
        sys.exit(f"{task}: workbench exited {completed.returncode}: "
                 f"{completed.stderr.strip()}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    if counter and os.path.exists(counts):
        with open(counts) as f:
            words = f.read().split()
        summary["mumps"] = dict(zip(words[0::2], words[1::2]))
        # The per-phase CPU seconds follow each count.
        summary["mumps"]["factorization_cpu_s"] = words[7]
        summary["mumps"]["solve_cpu_s"] = words[11]
    return summary


def mumps_cells(summary):
    """Factorizations per iteration, CPU ms per factorization and solve,
    the largest delayed-pivot count."""
    m = summary.get("mumps")
    if not m:
        return "- | - | -"
    factorizations = int(m["factorizations"])
    solves = int(m["solves"])
    per_iteration = factorizations / max(summary["iterations"], 1)
    ms_factor = 1e3 * float(m["factorization_cpu_s"]) / max(factorizations, 1)
    ms_solve = 1e3 * float(m["solve_cpu_s"]) / max(solves, 1)
    return (f"{per_iteration:.2f} | {ms_factor:.1f} / {ms_solve:.1f} | "
            f"{m['delayed_pivots_max']}")


def max_eta_per_unit(workbench, out):
    """Largest eta per unit over segments and rows, from errors.csv."""
    completed = subprocess.run(
        [workbench, "analyze", out, "--no-rollout"], capture_output=True,
        text=True)
    path = os.path.join(out, "errors.csv")
    if completed.returncode not in (0, 3) or not os.path.exists(path):
        return {}
    worst = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            for column, value in row.items():
                if not column.startswith("eta."):
                    continue
                unit = column[column.rindex("[") + 1:-1]
                worst[unit] = max(worst.get(unit, 0.0), float(value))
    return worst


def split_ms(summary):
    """CPU ms per iteration: Hessian, Jacobian, linear solver, rest."""
    iterations = max(summary["iterations"], 1)
    total = summary.get("cpu_time_s", 0.0)
    hessian = summary.get("hessian_cpu_time_s", 0.0)
    jacobian = summary.get("jacobian_cpu_time_s", 0.0)
    linear = summary.get("linear_solver_cpu_time_s", 0.0)
    rest = total - hessian - jacobian - linear
    return [1e3 * x / iterations for x in (total, hessian, jacobian, linear,
                                            rest)]


def benchmark_table(rows):
    """The markdown table of the rows, one line per task and setting."""
    lines = []
    lines.append("| task | setting | CPU time [s] | iterations | ms/iteration: "
                 "total / Hessian / Jacobian / linear solver / rest | MUMPS "
                 "factorizations / iteration | MUMPS CPU ms per factorization / "
                 "solve | delayed pivots (max) | status | "
                 "task objective | complementarity normal [m N] / friction "
                 "[N m/s] | max eta [m / rad / m/s / rad/s] | thesis [min] | "
                 "thesis / CPU time |")
    lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for task, setting, cpu, s, eta in rows:
        split = " / ".join(f"{x:.0f}" for x in split_ms(s))
        etas = " / ".join(f"{eta[u]:.3g}" if u in eta else "-" for u in UNITS)
        minutes = THESIS_MINUTES.get(task)
        ratio = f"{60.0 * minutes / cpu:.0f}" if minutes else ""
        objective = s.get("task_objective", s.get("objective", float("nan")))
        lines.append(f"| {task} | {setting} | {cpu:.1f} | {s['iterations']} | "
                     f"{split} | {mumps_cells(s)} | {s['status']} | {objective:.4g} | "
                     f"{s['complementarity_normal_m_N']:.2e} / "
                     f"{s['complementarity_friction_N_m_per_s']:.2e} | {etas} | "
                     f"{minutes or ''} | {ratio} |")
    return "\n".join(lines)


def shown_arguments(argv):
    """The command line without --update, --note and --keep (and their
    values): what a reader needs to reproduce the table."""
    shown, skip = [], False
    for arg in argv:
        if skip:
            skip = False
            continue
        name = arg.split("=", 1)[0]
        if name in ("--update", "--note", "--keep"):
            skip = "=" not in arg
            continue
        shown.append(shlex.quote(arg))
    return shown


BEGIN_MARKER = "<!-- speed benchmark table: begin -->"
END_MARKER = "<!-- speed benchmark table: end -->"


def update_marked_table(path, text):
    """Replaces what stands between the markers of `path` with `text`."""
    with open(path) as f:
        page = f.read()
    begin, end = page.find(BEGIN_MARKER), page.find(END_MARKER)
    if begin < 0 or end < begin:
        sys.exit(f"{path}: expected the markers '{BEGIN_MARKER}' and "
                 f"'{END_MARKER}'")
    page = (page[:begin + len(BEGIN_MARKER)] + "\n" + text + "\n" +
            page[end:])
    with open(path + ".tmp", "w") as f:
        f.write(page)
    os.replace(path + ".tmp", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1)
    parser.add_argument("--tasks", default="gait,perturbation,falling,getting_up")
    parser.add_argument("--settings", default="default,relaxed,thesis")
    parser.add_argument("--extra", action="append", default=[],
                        help="NAME=FLAGS: another setting")
    parser.add_argument("--workbench", default="build/workbench/cli/workbench")
    parser.add_argument("--keep", help="keep the result folders here")
    parser.add_argument("--update", help="file whose marked table to replace")
    parser.add_argument("--note", default="", help="caption for --update")
    parser.add_argument("--mumps-counter",
                        default="build/studies/libmumps_call_counter.so")
    args = parser.parse_args()
    if args.runs < 1:
        sys.exit("--runs: expected a positive number of runs")
    extra = {}
    for item in args.extra:
        if "=" not in item:
            sys.exit(f"--extra: expected NAME=FLAGS, got '{item}'")
        key, value = item.split("=", 1)
        extra[key] = value
    for setting in args.settings.split(","):
        if setting not in SETTINGS and setting not in extra:
            sys.exit(f"--settings: unknown setting '{setting}', expected one "
                     f"of {', '.join(list(SETTINGS) + list(extra))}")
    counter = args.mumps_counter
    if counter and not os.path.exists(counter):
        sys.exit(f"--mumps-counter: no such file '{counter}' (build the "
                 "target mumps_call_counter, or pass '' to go without)")
    rows = []
    scratch = args.keep or tempfile.mkdtemp(prefix="thesis_tasks_")
    os.makedirs(scratch, exist_ok=True)
    for task in args.tasks.split(","):
        name = task_name(task)
        for setting in args.settings.split(","):
            flags = flags_for(setting, name, extra)
            cpu, last, out = [], None, None
            for r in range(args.runs):
                out = os.path.join(scratch, f"{name}_{setting}_{r}")
                before = child_cpu_seconds()
                last = solve(args.workbench, task, flags, out, counter)
                cpu.append(child_cpu_seconds() - before)
            eta = max_eta_per_unit(args.workbench, out)
            rows.append((name, setting, statistics.median(cpu), last, eta))
            print(f"  {name} / {setting}: {last['status']}, "
                  f"{last['iterations']} iterations, median "
                  f"{statistics.median(cpu):.1f} s CPU", flush=True)
    table = benchmark_table(rows)
    print()
    print(table)
    if args.update:
        command = " ".join(shown_arguments(sys.argv[1:]))
        caption = f"`python3 studies/benchmarks/thesis_tasks.py {command}`"
        if args.note:
            caption += f": {args.note}"
        update_marked_table(args.update, caption + "\n\n" + table)
    if not args.keep:
        print(f"(result folders in {scratch})")


if __name__ == "__main__":
    main()
