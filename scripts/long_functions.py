#!/usr/bin/env python3
"""Functions longer than a limit (default 120 lines) in src/ and apps/: a brace-matching scan of
each file's function bodies (lambdas count with the function that holds them).

    scripts/long_functions.py [LIMIT]      exit status 1 when there is one
"""
import glob
import re
import sys

limit = int(sys.argv[1]) if len(sys.argv) > 1 else 120
found = []
for path in sorted(glob.glob("src/**/*.cpp", recursive=True) + glob.glob("apps/**/*.cpp", recursive=True)):
    lines = open(path, encoding="utf-8").read().split("\n")
    depth, start, start_depth, signature = 0, None, 0, ""
    for i, line in enumerate(lines):
        code = re.sub(r"//.*", "", line)
        code = re.sub(r'"(\\.|[^"\\])*"', '""', code)
        code = re.sub(r"'(\\.|[^'\\])'", "''", code)
        for ch in code:
            if ch == "{":
                depth += 1
                opens_scope = re.match(r"\s*(namespace|struct|class|enum|extern|union)", line) or \
                    re.search(r"\b(namespace|struct|class|enum|union)\b[^;()]*\{", code)
                if start is None and not opens_scope:
                    start, start_depth, signature = i, depth, line.strip()
            elif ch == "}":
                if start is not None and depth == start_depth:
                    n = i - start + 1
                    if n > limit:
                        found.append((n, path, start + 1, signature))
                    start = None
                depth -= 1
for n, path, line, sig in sorted(found, reverse=True):
    print(f"{n:4d} lines  {path}:{line}  {sig}")
sys.exit(1 if found else 0)
