#!/usr/bin/env python3
"""Benchmark: initial guesses compared on the falling and perturbation tasks.

For each task, guess (linear interpolation, the initial state held, the
physics-first guess of workbench/guess/physics_guess.h) and noise seed, the
task is solved with `workbench solve` from a copy of its task file whose
[guess] table is replaced (the task's noise level is kept, the seed varies)
and, with --max-iter, whose Ipopt iteration limit is lowered. Prints one
markdown row per solve (Ipopt iterations over all stages, wall time [s],
status and objective of the last stage, the physics fit's own time [s])
and a summary per task and guess (solves converged, median iterations and
wall time).

These solves take minutes each; a reduced run (one seed, fewer knots, a
lower iteration limit) checks the script.

usage: studies/benchmarks/guess_comparison.py [--tasks falling,perturbation]
           [--guesses linear,hold,physics] [--seeds 1,2,3,4,5] [--knots 60]
           [--max-iter N] [--homotopy-steps N]
           [--workbench build/workbench/cli/workbench]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))

# Options of the physics-first guess per task (the task file's [guess] keys).
PHYSICS_OPTIONS = {
    "falling": ['controller = "passive"'],
    "perturbation": ['controller = "pd"', 'posture = "initial"'],
}


def task_text(name):
    path = os.path.join(ROOT, "workbench", "tasks", name + ".toml")
    try:
        with open(path) as f:
            return f.read()
    except OSError as error:
        sys.exit(f"--tasks: cannot read task '{name}' ({path}): {error}")


def table_value(text, table, key):
    """The raw value of `key` in [table] of a task file, or None."""
    match = re.search(r"^\[" + re.escape(table) + r"\]\s*$(.*?)(?=^\[|\Z)",
                      text, re.M | re.S)
    if not match:
        return None
    value = re.search(r"^" + re.escape(key) + r"\s*=\s*([^#\n]+)",
                      match.group(1), re.M)
    return value.group(1).strip() if value else None


def replace_table(text, table, lines):
    """The task file with [table] replaced by `lines` (appended if absent)."""
    body = "[" + table + "]\n" + "".join(line + "\n" for line in lines)
    pattern = re.compile(r"^\[" + re.escape(table) + r"\]\s*$.*?(?=^\[|\Z)",
                         re.M | re.S)
    if pattern.search(text):
        return pattern.sub(lambda _: body + "\n", text, count=1)
    return text.rstrip("\n") + "\n\n" + body


def with_guess(text, name, guess, seed, max_iter, homotopy_steps):
    noise = table_value(text, "guess", "noise") or "0.0"
    lines = [f'method = "{guess}"', f"noise = {noise}", f"seed = {seed}"]
    if guess == "physics":
        lines += PHYSICS_OPTIONS.get(name, [])
    text = replace_table(text, "guess", lines)
    if homotopy_steps is not None:
        def first_steps(match):
            steps = [v.strip() for v in match.group(2).split(",")]
            return match.group(1) + ", ".join(steps[:homotopy_steps]) + "]"
        text, count = re.subn(r"^(homotopy\s*=\s*\[)([^\]]*)\]", first_steps,
                              text, flags=re.M)
        if count == 0:
            sys.exit(f"{name}: no [contact] homotopy to shorten")
    if max_iter is not None:
        text, count = re.subn(r"^max_iter\s*=.*$", f"max_iter = {max_iter}",
                              text, flags=re.M)
        if count == 0:
            sys.exit(f"{name}: no [ipopt] max_iter to lower")
    return text


def solve(workbench, task_file, knots, out):
    command = [workbench, "solve", task_file, "--out", out]
    if knots:
        command += ["--knots", str(knots)]
    completed = subprocess.run(command, capture_output=True, text=True)
    if completed.returncode not in (0, 3):
        sys.exit(f"{task_file}: workbench exited {completed.returncode}: "
                 f"{completed.stderr.strip()}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", default="falling,perturbation")
    parser.add_argument("--guesses", default="linear,hold,physics")
    parser.add_argument("--seeds", default="1,2,3,4,5")
    parser.add_argument("--knots", type=int, default=60)
    parser.add_argument("--max-iter", type=int, default=None)
    parser.add_argument("--homotopy-steps", type=int, default=None,
                        help="solve only the first N relaxation steps")
    parser.add_argument("--workbench", default="build/workbench/cli/workbench")
    args = parser.parse_args()
    guesses = args.guesses.split(",")
    for guess in guesses:
        if guess not in ("linear", "hold", "physics"):
            sys.exit(f"--guesses: unknown guess '{guess}', expected linear, "
                     "hold or physics")
    try:
        seeds = [int(s) for s in args.seeds.split(",")]
    except ValueError:
        sys.exit(f"--seeds: expected comma-separated integers, got "
                 f"'{args.seeds}'")
    if args.knots < 2:
        sys.exit("--knots: expected at least 2 knots")
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        for name in args.tasks.split(","):
            text = task_text(name)
            for guess in guesses:
                for seed in seeds:
                    task_file = os.path.join(scratch, f"{name}_{guess}_{seed}.toml")
                    with open(task_file, "w") as f:
                        f.write(with_guess(text, name, guess, seed,
                                           args.max_iter,
                                           args.homotopy_steps))
                    out = os.path.join(scratch, f"{name}_{guess}_{seed}")
                    s = solve(args.workbench, task_file, args.knots, out)
                    fit = s.get("guess", {}).get("fit_time_s")
                    rows.append((name, guess, seed, s, fit))
                    print(f"  {name} / {guess} / seed {seed}: {s['status']}, "
                          f"{s['iterations']} iterations, "
                          f"{s['wall_time_s']:.1f} s", flush=True)
    print()
    print(f"{args.knots} knots" +
          (f", Ipopt max_iter {args.max_iter}" if args.max_iter else "") +
          (f", first {args.homotopy_steps} homotopy step(s)"
           if args.homotopy_steps else ""))
    print()
    print("| task | guess | seed | iterations | wall time [s] | status | "
          "objective | converged | fit time [s] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, guess, seed, s, fit in rows:
        fit_text = f"{fit:.1f}" if fit is not None else ""
        print(f"| {name} | {guess} | {seed} | {s['iterations']} | "
              f"{s['wall_time_s']:.1f} | {s['status']} | "
              f"{s['objective']:.4g} | {'yes' if s['converged'] else 'no'} | "
              f"{fit_text} |")
    print()
    print("| task | guess | converged | median iterations | "
          "median wall time [s] |")
    print("|---|---|---|---|---|")
    for name in args.tasks.split(","):
        for guess in guesses:
            runs = [r for r in rows if r[0] == name and r[1] == guess]
            converged = sum(1 for r in runs if r[3]["converged"])
            print(f"| {name} | {guess} | {converged}/{len(runs)} | "
                  f"{statistics.median(r[3]['iterations'] for r in runs):g} | "
                  f"{statistics.median(r[3]['wall_time_s'] for r in runs):.1f}"
                  " |")


if __name__ == "__main__":
    main()
