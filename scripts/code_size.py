#!/usr/bin/env python3
"""Sizes of the C++ sources: the largest files and function bodies.

    python3 scripts/code_size.py [--top N] [--max-file-lines L]
                                 [--max-function-lines F] [ROOT]

Lists the N largest source files (lines) and the N longest function bodies
outside tests/ (lines from the opening line of the definition to its closing
brace), then exits 1 when a file has more than L lines (default 800) or a
function outside tests/ more than F (default 120), 0 otherwise.

Functions are found by scanning braces with comments, string and character
literals left out: a brace opened at namespace or class level after a
parameter list ')' is a function body; lambdas and blocks inside it count
as its lines.
"""

import argparse
import pathlib
import re
import sys

FOLDERS = ["workbench", "integrators", "meshrefine", "studies", "plots",
           "tests", "examples"]


def strip_literals(text):
    """The text with comments and literals blanked, newlines kept."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif c == "R" and text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    """(name, first line, line count) of each function body in the file."""
    text = strip_literals(path.read_text(encoding="utf-8", errors="replace"))
    found = []
    stack = []  # per open brace: "scope" (namespace, class) or "body"
    head_start = 0  # where the text before the next brace starts
    line = 1
    for i, c in enumerate(text):
        if c == "\n":
            line += 1
        elif c in ";}":
            if c == "}" and stack:
                kind, name, first = stack.pop()
                if kind == "function":
                    found.append((name, first, line - first + 1))
            head_start = i + 1
        elif c == "{":
            head = text[head_start:i]
            inside_function = any(k != "scope" for k, _, _ in stack)
            kind = "other"
            name = ""
            if not inside_function:
                if re.search(r"\b(namespace|class|struct|union|enum)\b",
                             head) and ")" not in head:
                    kind = "scope"
                elif re.search(r"\)\s*(const|override|final|noexcept|"
                               r"->[^{]*|:[^{]*|\s)*$", head):
                    kind = "function"
                    m = re.search(r"([~\w:<>]+)\s*\([^()]*", head)
                    name = m.group(1) if m else "?"
                else:
                    kind = "scope" if "=" not in head else "other"
            first = line - head.rstrip().count("\n") if kind == "function" \
                else line
            if kind == "function":
                # The definition starts at the line of its name.
                start = head.find(name)
                first = line - head[start:].count("\n") if start >= 0 \
                    else line
            stack.append((kind, name, first))
            head_start = i + 1
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root", nargs="?", default=".")
    parser.add_argument("--top", type=int, default=5)
    parser.add_argument("--max-file-lines", type=int, default=800)
    parser.add_argument("--max-function-lines", type=int, default=120)
    args = parser.parse_args()
    root = pathlib.Path(args.root)
    sources = sorted(p for folder in FOLDERS
                     for p in (root / folder).rglob("*")
                     if p.suffix in (".cc", ".h") and p.is_file())
    files = []
    bodies = []
    for p in sources:
        rel = p.relative_to(root).as_posix()
        files.append((len(p.read_text(errors="replace").splitlines()), rel))
        if not rel.startswith("tests/"):
            for name, first, count in functions(p):
                bodies.append((count, f"{rel}:{first}", name))
    files.sort(reverse=True)
    bodies.sort(reverse=True)
    print(f"largest files (lines), of {len(files)}:")
    for count, rel in files[:args.top]:
        print(f"  {count:5d}  {rel}")
    print(f"longest functions outside tests/ (lines), of {len(bodies)}:")
    for count, where, name in bodies[:args.top]:
        print(f"  {count:5d}  {where}  {name}")
    over = [f"{rel}: {count} lines" for count, rel in files
            if count > args.max_file_lines]
    over += [f"{where} {name}: {count} lines" for count, where, name in bodies
             if count > args.max_function_lines]
    for problem in over:
        print(f"over the limit: {problem}", file=sys.stderr)
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main())
