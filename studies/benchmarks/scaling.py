#!/usr/bin/env python3
"""Benchmark: cost of one Ipopt iteration of the gait against the knot count.

Solves the shipped gait task at each knot count for a fixed number of Ipopt
iterations (one homotopy step, `max_iter` cut to --iterations) and prints
per knot count: NLP variables, iterations, CPU ms per iteration (Ipopt's
process CPU time) split into Hessian / Jacobian / linear solver / rest, and
the least-squares slope of log(ms per iteration) against log(knots) (1 is
linear cost: the KKT system is banded), with the factorizations per
iteration and the systems SparseLdl hands to a pivoting factorization (linear solvers
ldl, ldl_mumps), which move
the linear solver's cost apart from the factor's size.

usage: studies/benchmarks/scaling.py [--knots 25,50,100,200,400]
           [--iterations 15] [--runs 1] [--strategy relaxed]
           [--linear-solver ldl|ldl_mumps|pivoting_ldl|mumps]
           [--workbench build/workbench/cli/workbench]
"""
import argparse
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
GAIT = os.path.join(HERE, "..", "..", "workbench", "tasks", "gait.toml")


def slope(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = statistics.mean(lx), statistics.mean(ly)
    return (sum((a - mx) * (b - my) for a, b in zip(lx, ly)) /
            sum((a - mx) ** 2 for a in lx))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--knots", default="25,50,100,200,400")
    parser.add_argument("--iterations", type=int, default=15)
    parser.add_argument("--runs", type=int, default=1)
    parser.add_argument("--strategy", default="relaxed")
    parser.add_argument("--linear-solver", default="ldl",
                        choices=["ldl", "ldl_mumps", "pivoting_ldl",
                                 "mumps"])
    parser.add_argument("--workbench", default="build/workbench/cli/workbench")
    args = parser.parse_args()
    knots = [int(k) for k in args.knots.split(",")]
    if len(knots) < 2 or min(knots) < 2:
        sys.exit("--knots: expected at least two knot counts >= 2")
    with open(GAIT) as f:
        text = f.read()
    text, count = re.subn(r"max_iter = \d+", f"max_iter = {args.iterations}",
                          text)
    if count != 1:
        sys.exit(f"{GAIT}: expected one max_iter line")
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        task = os.path.join(scratch, "gait_scaling.toml")
        with open(task, "w") as f:
            f.write(text)
        for n in knots:
            per_iteration = []
            for r in range(args.runs):
                out = os.path.join(scratch, f"n{n}_{r}")
                # One homotopy step: the first value of the strategy's own
                # schedule for relaxed (0.1), else its default.
                flags = ["--knots", str(n), "--strategy", args.strategy,
                         "--linear-solver", args.linear_solver]
                if args.strategy == "relaxed":
                    flags += ["--homotopy", "0.1"]
                done = subprocess.run(
                    [args.workbench, "solve", task, "--out", out] + flags,
                    capture_output=True, text=True)
                if done.returncode not in (0, 3):
                    sys.exit(f"{n} knots: exit {done.returncode}: "
                             f"{done.stderr.strip()}")
                with open(os.path.join(out, "summary.json")) as f:
                    s = json.load(f)
                stage = s["stages"][0]
                its = max(stage["iterations"], 1)
                parts = [stage["cpu_time_s"], stage["hessian_cpu_time_s"],
                         stage["jacobian_cpu_time_s"],
                         stage["linear_solver_cpu_time_s"]]
                parts.append(parts[0] - sum(parts[1:]))
                per_iteration.append([1e3 * p / its for p in parts])
                counts = (stage.get("ldl_factorizations", 0) / its,
                          stage.get("ldl_handovers", 0))
            median = [statistics.median(col) for col in zip(*per_iteration)]
            rows.append((n, stage["variables"], its, median, counts))
            print(f"  {n} knots: {median[0]:.1f} ms per iteration", flush=True)
    print()
    print("| knots | variables | iterations | ms/iteration total | Hessian | "
          "Jacobian | linear solver | rest | factorizations / iteration | "
          "systems handed over |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n, variables, its, m, (factorizations, fallbacks) in rows:
        print(f"| {n} | {variables} | {its} | " +
              " | ".join(f"{x:.1f}" for x in m) +
              f" | {factorizations:.2f} | {fallbacks} |")
    total = slope([r[0] for r in rows], [r[3][0] for r in rows])
    linear = slope([r[0] for r in rows], [max(r[3][3], 1e-9) for r in rows])
    print(f"\nlog-log slope of ms per iteration against knots: {total:.2f} "
          f"(linear solver alone: {linear:.2f})")


if __name__ == "__main__":
    main()
