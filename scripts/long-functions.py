#!/usr/bin/env python3
"""Lists the project's non-test functions longer than a limit (80 lines by default), longest first.

A function is counted from the line that ends its signature with '{' at namespace level to its
closing brace; tests, benchmarks, fuzzers and build trees are left out. Exit 1 when any is found.
    scripts/long-functions.py [LIMIT]
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SKIP = ("build", "tests", "fuzz", "bench", "web")
NAMESPACE_OPEN = re.compile(r"^\s*namespace\b")
NAMESPACE_CLOSE = re.compile(r"^\}\s*//\s*namespace")
NOT_A_FUNCTION = re.compile(r"^\s*(struct|class|enum|union)\b")


def long_functions(path, limit):
    depth, start, statement = 0, None, ""
    for number, line in enumerate(path.read_text().split("\n"), 1):
        code = line.split("//")[0]
        if NAMESPACE_OPEN.match(code) or NAMESPACE_CLOSE.match(line):
            statement = ""
            continue
        if depth == 0:
            statement += code
            if code.rstrip().endswith("{") and "(" in statement and not NOT_A_FUNCTION.match(statement):
                start, signature = number, " ".join(statement.split())[:80]
            elif code.rstrip().endswith((";", "}")):
                statement = ""
        opened, closed = code.count("{"), code.count("}")
        depth += opened - closed
        if depth == 0 and start is not None and (opened or closed):
            if number - start + 1 > limit:
                yield number - start + 1, start, signature
            start, statement = None, ""


def main():
    limit = int(sys.argv[1]) if len(sys.argv) > 1 else 80
    found = []
    for path in sorted(ROOT.rglob("*.cc")):
        relative = path.relative_to(ROOT)
        if relative.parts[0].startswith(SKIP) or path.name.endswith("_test.cc"):
            continue
        for lines, start, signature in long_functions(path, limit):
            found.append((lines, f"{relative}:{start}", signature))
    for lines, where, signature in sorted(found, reverse=True):
        print(f"{lines:4d} {where}  {signature}")
    print(f"{len(found)} function(s) over {limit} lines")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
