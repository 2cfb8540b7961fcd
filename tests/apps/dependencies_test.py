#!/usr/bin/env python3
"""Every package scripts/install-deps.sh installs is documented in docs/testing.md ("Dependencies")
with a file that uses it, and that file still contains the use. Usage: dependencies_test.py SOURCE_DIR
"""
import pathlib
import re
import sys


def installed(source):
    script = (source / "scripts" / "install-deps.sh").read_text()
    m = re.search(r"^packages=\((.*?)^\)", script, re.S | re.M)
    if not m:
        sys.exit("scripts/install-deps.sh has no packages=( ... ) list: the test no longer reads it")
    names = set(m.group(1).split())
    names |= set(re.findall(r"missing\+=\(([\w.+-]+)\)", script))
    return names


def documented(source):
    text = (source / "docs" / "testing.md").read_text()
    start = text.find("## Dependencies")
    if start < 0:
        sys.exit("docs/testing.md has no '## Dependencies' section")
    rows = {}
    for line in text[start:].splitlines():
        m = re.match(r"\| `([^`]+)` \| `([^`]+)` \| `(.+?)` \|", line)
        if m:
            rows[m.group(1)] = (m.group(2), m.group(3))
    return rows


def main():
    source = pathlib.Path(sys.argv[1])
    packages, rows = installed(source), documented(source)
    problems = []
    for p in sorted(packages - rows.keys()):
        problems.append(f"{p}: installed but not documented in docs/testing.md")
    for p in sorted(rows.keys() - packages):
        problems.append(f"{p}: documented but not installed by scripts/install-deps.sh")
    for p, (path, use) in sorted(rows.items()):
        f = source / path
        if not f.is_file() or use not in f.read_text():
            problems.append(f"{p}: {path} does not contain {use!r}")
    print(f"{len(packages)} packages, {len(rows)} documented")
    for p in problems:
        print(p)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
