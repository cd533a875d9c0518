#!/usr/bin/env python3
"""Benchmark: the four thesis tasks with the workbench's default settings and
with the thesis's setting (1st-order trapezoidal, explicit dynamics, strict
complementarity, limited-memory quasi-Newton Hessian, Table 4.1's torque
limits: the shipped getting-up task raises them 1.5 times).

Prints, per task and setting: median wall time and median process CPU time
over the runs (s; CPU time is the steadier figure on a shared machine),
Ipopt iterations, status, objective, and the final complementarity residuals
(normal pairs in m N, friction pairs in N m/s). The thesis's setting solves
the gait on 4 and then 49 knots, as the thesis did (§4.6.1).

usage: studies/benchmarks/thesis_tasks.py [--runs 3] [--tasks gait,...]
                                          [--workbench build/workbench/cli/workbench]
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile

SETTINGS = {
    "default": [],
    "thesis": ["--scheme", "trapezoidal", "--form", "explicit",
               "--strategy", "strict", "--hessian", "limited-memory",
               "--effort-scale", "1"],
}

THESIS_MINUTES = {"gait": 38, "perturbation": 14, "falling": 83,
                  "getting_up": 37}

# Knot sequences of the thesis's own runs where they differ from the task's.
THESIS_KNOTS = {"gait": "4,49"}


def task_name(task):
    return os.path.splitext(os.path.basename(task))[0]


def child_cpu_seconds():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run(workbench, task, flags, out):
    completed = subprocess.run([workbench, "solve", task, "--out", out] + flags,
                               capture_output=True, text=True)
    if completed.returncode not in (0, 3):
        sys.exit(f"{task}: workbench exited {completed.returncode}: "
                 f"{completed.stderr.strip()}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--tasks", default="gait,perturbation,falling,getting_up")
    parser.add_argument("--settings", default="default,thesis")
    parser.add_argument("--workbench", default="build/workbench/cli/workbench")
    args = parser.parse_args()
    if args.runs < 1:
        sys.exit("--runs: expected a positive number of runs")
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        for task in args.tasks.split(","):
            for setting in args.settings.split(","):
                if setting not in SETTINGS:
                    sys.exit(f"--settings: unknown setting '{setting}', "
                             f"expected one of {', '.join(SETTINGS)}")
                flags = list(SETTINGS[setting])
                name = task_name(task)
                if setting == "thesis" and name in THESIS_KNOTS:
                    flags += ["--knots", THESIS_KNOTS[name]]
                times, cpu, last = [], [], None
                for r in range(args.runs):
                    out = os.path.join(scratch, f"{name}_{setting}_{r}")
                    before = child_cpu_seconds()
                    last = run(args.workbench, task, flags, out)
                    cpu.append(child_cpu_seconds() - before)
                    times.append(last["wall_time_s"])
                rows.append((name, setting, statistics.median(times),
                             statistics.median(cpu), last))
                print(f"  {name} / {setting}: {last['status']}, "
                      f"median {statistics.median(times):.1f} s wall, "
                      f"{statistics.median(cpu):.1f} s CPU", flush=True)
    print()
    print(f"| task | setting | wall time [s] | CPU time [s] | iterations | "
          "status | objective | complementarity normal [m N] | "
          "friction [N m/s] | thesis [min] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for task, setting, median, cpu, s in rows:
        print(f"| {task} | {setting} | {median:.1f} | {cpu:.1f} | "
              f"{s['iterations']} | "
              f"{s['status']} | {s['objective']:.4g} | "
              f"{s['complementarity_normal_m_N']:.2e} | "
              f"{s['complementarity_friction_N_m_per_s']:.2e} | "
              f"{THESIS_MINUTES.get(task, '')} |")


if __name__ == "__main__":
    main()
