#!/usr/bin/env python3
"""Renders the generated part of docs/results.md from study and result folders.

Usage: python3 scripts/results_page.py [--page PAGE] DIR...

Each DIR is a study folder (`workbench study ... --out DIR`, its study.csv)
or a result folder (`workbench solve|refine ... --out DIR`, its
summary.json). The tables replace the text between the two marker lines of
PAGE (default docs/results.md); the rest of the page is kept as it is.

study.csv gives one table per study: the grid columns that vary, then
status, iterations, solve time [s], objective, max eta per unit and the
NLP size of the last solve. summary.json folders give one row each in a
table of solved tasks: task, scheme, status, iterations, objective, max
constraint violation, complementarity residuals [m N, N m/s], wall time [s].

Exit 0 when the page was written, 2 for bad input (one line naming the file
and what was expected).
"""

import argparse
import csv
import json
import math
import os
import sys

BEGIN = "<!-- results_page.py: begin -->"
END = "<!-- results_page.py: end -->"
GRID = ["task", "scheme", "degree", "knots", "strategy", "refine"]


def fail(where, what):
    print(f"{where}: expected {what}", file=sys.stderr)
    sys.exit(2)


def number(text):
    """3 significant digits; the text itself when it is not a number."""
    try:
        value = float(text)
    except ValueError:
        return text
    if math.isnan(value):
        return "—"
    if value == int(value) and abs(value) < 1e6:
        return str(int(value))
    return f"{value:.3g}"


def markdown_table(header, rows):
    lines = ["| " + " | ".join(header) + " |",
             "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def read_study(directory):
    path = os.path.join(directory, "study.csv")
    with open(path, newline="", encoding="utf-8") as f:
        records = list(csv.reader(f))
    if not records or "status" not in records[0]:
        fail(path, "a study.csv header with a 'status' column")
    header, rows = records[0], records[1:]
    for line, row in enumerate(rows, start=2):
        if len(row) != len(header):
            fail(f"{path}:{line}", f"{len(header)} fields as in the header")
    return path, header, rows


def study_section(directory):
    path, header, rows = read_study(directory)
    column = {name: i for i, name in enumerate(header)}
    grid = [c for c in header
            if (c in GRID or c.startswith("override."))
            and len({r[column[c]] for r in rows}) > 1]
    measures = ["status", "iterations", "solve_time [s]",
                "objective [task units]"]
    measures += [c for c in header if c.startswith("max_eta.")
                 and any(number(r[column[c]]) != "—" for r in rows)]
    measures += ["knots_final", "variables"]
    shown = grid + [c for c in measures if c in column]
    table = [[number(r[column[c]]) for c in shown] for r in rows]
    converged = sum(r[column["converged"]] == "true" for r in rows)
    name = os.path.basename(os.path.normpath(directory))
    return (f"### Study `{name}`\n\n"
            f"From `{path}`: {len(rows)} cases, {converged} converged.\n\n"
            + markdown_table(shown, table))


def result_row(directory):
    path = os.path.join(directory, "summary.json")
    try:
        with open(path, encoding="utf-8") as f:
            s = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(path, f"a readable summary.json ({e})")
    keys = ["task", "scheme", "status", "iterations", "objective",
            "max_constraint_violation", "complementarity_normal_m_N",
            "complementarity_friction_N_m_per_s", "wall_time_s"]
    for key in keys:
        if key not in s:
            fail(path, f"key '{key}'")
    return [str(s["task"]), str(s["scheme"]), str(s["status"])] + [
        number(str(s[k])) for k in keys[3:]]


def generated_text(directories):
    sections, results = [], []
    for d in directories:
        if os.path.isfile(os.path.join(d, "study.csv")):
            sections.append(study_section(d))
        elif os.path.isfile(os.path.join(d, "summary.json")):
            results.append(result_row(d))
        else:
            fail(d, "a study folder (study.csv) or a result folder "
                 "(summary.json)")
    if results:
        header = ["task", "scheme", "status", "iterations", "objective",
                  "max violation", "complementarity normal [m N]",
                  "complementarity friction [N m/s]", "wall time [s]"]
        sections.insert(0, "### Solved tasks\n\n"
                        + markdown_table(header, results))
    if not sections:
        return "No study or result folder rendered.\n"
    return "\n".join(sections)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--page", default=os.path.normpath(os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "docs",
        "results.md")))
    parser.add_argument("directories", nargs="*")
    args = parser.parse_args()
    try:
        with open(args.page, encoding="utf-8") as f:
            page = f.read()
    except OSError:
        fail(args.page, "a readable page")
    begin, end = page.find(BEGIN), page.find(END)
    if begin < 0 or end < begin:
        fail(args.page, f"the marker lines '{BEGIN}' and '{END}'")
    command = "python3 scripts/results_page.py " + " ".join(args.directories)
    body = (f"{BEGIN}\n\n<!-- Written by `{command.strip()}`; "
            f"edit outside the markers. -->\n\n"
            + generated_text(args.directories) + "\n")
    text = page[:begin] + body + page[end:]
    with open(args.page, "w", encoding="utf-8") as f:
        f.write(text)
    print(f"wrote {args.page}")


if __name__ == "__main__":
    main()
