#!/usr/bin/env python3
"""The README's exit-code table lists exactly the exit codes the command-line tool uses.

The codes used are read from the sources: the kExit* constants of apps/reachcast/commands.hpp, the
literal `return N;` of apps/reachcast/main.cpp and 0 (success). The README's table is the rows
"| `N` | ..." after the line "Exit codes:". Usage: exit_codes_test.py SOURCE_DIR
"""
import pathlib
import re
import sys


def used_codes(source):
    apps = source / "apps" / "reachcast"
    codes = {0}
    constants = re.findall(r"constexpr int kExit\w+ = (\d+);", (apps / "commands.hpp").read_text())
    if not constants:
        sys.exit("no kExit* constant in apps/reachcast/commands.hpp: the test no longer reads it")
    codes |= {int(c) for c in constants}
    codes |= {int(c) for c in re.findall(r"\breturn (\d+);", (apps / "main.cpp").read_text())}
    return codes


def documented_codes(source):
    text = (source / "README.md").read_text()
    start = text.find("Exit codes:")
    if start < 0:
        sys.exit("README.md has no 'Exit codes:' table")
    codes = []
    for line in text[start:].splitlines()[1:]:
        if line.startswith("|"):
            m = re.match(r"\| `(\d+)` \|", line)
            if m:
                codes.append(int(m.group(1)))
        elif codes:
            break
    return codes


def main():
    source = pathlib.Path(sys.argv[1])
    used, documented = used_codes(source), documented_codes(source)
    print("used:", sorted(used), "documented:", documented)
    problems = []
    if len(documented) != len(set(documented)):
        problems.append("a code is documented twice")
    if used - set(documented):
        problems.append("not documented in README.md: %s" % sorted(used - set(documented)))
    if set(documented) - used:
        problems.append("documented but never used: %s" % sorted(set(documented) - used))
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
