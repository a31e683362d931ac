#!/usr/bin/python3
"""The house rules that the code's shape must keep (docs/architecture.md), checked on the sources:

  function-length  no function (lambdas counted in the function that holds them) in biped/,
                   gaits/, controllers/ or experiments/engine/ is longer than 120 lines, from the
                   first line of its declaration to its closing brace; --report lists every room's
                   longest functions.
  front-ends       the command line is a front end like the others: no header of experiments/cli/
                   is included outside it, and no CLI11 type (CLI::) is named outside it; the Python
                   module includes no experiments/cli/ header.

Usage: check_architecture.py SOURCE_DIR {function-length | front-ends} [--report]
Exit status 0 when the rule holds, 1 with one line per violation (file:line: what).
"""
import os
import re
import sys

LIMIT = 120
CHECKED_ROOMS = ("biped", "gaits", "controllers", os.path.join("experiments", "engine"))
ALL_ROOMS = ("biped", "gaits", "controllers", "experiments")


def sources(root, rooms, extensions=(".cpp", ".hpp")):
    for room in rooms:
        for folder, _, files in os.walk(os.path.join(root, room)):
            for name in sorted(files):
                if name.endswith(extensions):
                    yield os.path.join(folder, name)


def code_only(text):
    """The text with comments, string and character literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i) and re.match(r'R"([^(\s]*)\(', text[i:]):
            delimiter = re.match(r'R"([^(\s]*)\(', text[i:]).group(1)
            close = text.find(")" + delimiter + '"', i)
            end = n if close < 0 else close + len(delimiter) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:end]))
            i = end
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


CONTAINER = re.compile(r"^\s*(template\s*<[^>]*>\s*)?(inline\s+)?(namespace|class|struct|union|enum)\b|^\s*extern\b|^\s*$")
FUNCTION = re.compile(r"\)\s*(const|override|final|noexcept|mutable|->\s*[\w:<>&*, ]+|\s)*$|\)\s*:\s*[\s\S]*\)\s*$")


def functions(path):
    """(name, first line, last line) of every outermost function body of the file."""
    text = code_only(open(path, encoding="utf-8").read())
    found, stack, start = [], [], 0  # stack: "container" | "function" | "inner"
    line_of = lambda pos: text.count("\n", 0, pos) + 1
    for pos, c in enumerate(text):
        if c in ";{}" and (not stack or stack[-1][0] == "container"):
            if c == "{":
                head = text[start:pos]
                if FUNCTION.search(head) and not CONTAINER.search(head.split("(")[0]):
                    stack.append(("function", line_of(start + len(head) - len(head.lstrip())), head))
                else:
                    stack.append(("container", 0, head))
            elif c == "}":
                stack.pop() if stack else None
            start = pos + 1
            continue
        if c == "{":
            stack.append(("inner", 0, ""))
        elif c == "}":
            kind, first, head = stack.pop()
            if kind == "function":
                name = re.findall(r"([~\w:]+)\s*\(", head)
                found.append((name[0] if name else "?", first, line_of(pos)))
            if not stack or stack[-1][0] == "container":
                start = pos + 1
    return found


def function_length(root, report):
    violations, longest = [], []
    for path in sources(root, ALL_ROOMS):
        rel = os.path.relpath(path, root)
        for name, first, last in functions(path):
            length = last - first + 1
            longest.append((length, f"{rel}:{first}: {name}"))
            if length > LIMIT and rel.startswith(CHECKED_ROOMS):
                violations.append(f"{rel}:{first}: {name} is {length} lines, more than {LIMIT}")
    if report:
        for length, where in sorted(longest, reverse=True)[:25]:
            print(f"{length:5d}  {where}")
    return violations


def front_ends(root, report):
    violations = []
    cli = os.path.join("experiments", "cli") + os.sep
    for path in sources(root, ALL_ROOMS):
        rel = os.path.relpath(path, root)
        if rel.startswith(cli):
            continue
        text = open(path, encoding="utf-8").read()
        for number, (line, code) in enumerate(zip(text.split("\n"), code_only(text).split("\n")), 1):
            if re.search(r'#include\s+"experiments/cli/', line):
                violations.append(f"{rel}:{number}: includes a command-line header: {line.strip()}")
            if re.search(r"\bCLI::|#include\s+<CLI/", code):
                violations.append(f"{rel}:{number}: names CLI11 outside experiments/cli: {line.strip()}")
    return violations


def main():
    if len(sys.argv) < 3 or sys.argv[2] not in ("function-length", "front-ends"):
        print(__doc__, file=sys.stderr)
        return 2
    root, rule, report = sys.argv[1], sys.argv[2], "--report" in sys.argv[3:]
    violations = (function_length if rule == "function-length" else front_ends)(root, report)
    for v in violations:
        print(v)
    print(f"{rule}: {'holds' if not violations else str(len(violations)) + ' violations'}")
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
