#!/usr/bin/env python3
"""Benchmark: the four thesis tasks with the workbench's default settings and
with the thesis's setting (1st-order trapezoidal, explicit dynamics, strict
complementarity, limited-memory quasi-Newton Hessian).

Prints, per task and setting: median wall time over the runs (s), Ipopt
iterations, status, objective, and the final complementarity residuals
(normal pairs in m N, friction pairs in N m/s).

usage: studies/benchmarks/thesis_tasks.py [--runs 3] [--tasks gait,...]
                                          [--workbench build/workbench/cli/workbench]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

SETTINGS = {
    "default": [],
    "thesis": ["--scheme", "trapezoidal", "--form", "explicit",
               "--strategy", "strict", "--hessian", "limited-memory"],
}

THESIS_MINUTES = {"gait": 38, "perturbation": 14, "falling": 83,
                  "getting_up": 37}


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
                times, last = [], None
                for r in range(args.runs):
                    out = os.path.join(scratch, f"{task}_{setting}_{r}")
                    last = run(args.workbench, task, SETTINGS[setting], out)
                    times.append(last["wall_time_s"])
                rows.append((task, setting, statistics.median(times), last))
                print(f"  {task} / {setting}: {last['status']}, "
                      f"median {statistics.median(times):.1f} s", flush=True)
    print()
    print("| task | setting | wall time [s], median of "
          f"{args.runs} | iterations | status | objective | "
          "complementarity normal [m N] | friction [N m/s] | thesis [min] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for task, setting, median, s in rows:
        print(f"| {task} | {setting} | {median:.1f} | {s['iterations']} | "
              f"{s['status']} | {s['objective']:.4g} | "
              f"{s['complementarity_normal_m_N']:.2e} | "
              f"{s['complementarity_friction_N_m_per_s']:.2e} | "
              f"{THESIS_MINUTES.get(task, '')} |")


if __name__ == "__main__":
    main()
