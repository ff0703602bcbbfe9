#!/usr/bin/python3
"""No issue numbers or branch names in the repository's tracked files.

Code, comments, data and documents say what is meant, not which tracker entry
or working branch it came from (CONTRIBUTING.md, "Documents").

    /usr/bin/python3 tests/check_repository_text.py SOURCE_DIR

Walks the files `git ls-files` lists in SOURCE_DIR, skips binary files (a NUL
byte in the file), and prints file:line for every line that matches one of the
patterns below. Exit 0 when none matches, 1 when one does, 2 when the file list
cannot be read.
"""
import os
import re
import subprocess
import sys

PATTERNS = [
    re.compile(r"\b[Ii]ssue ?#?[0-9]+\b"),  # an issue number
    re.compile(r"\bwt-[a-z]+\b"),  # a worktree branch name
    re.compile(r"issue[0-9]+"),  # an issue number run into a name
]


def tracked_files(source_dir):
    out = subprocess.run(["git", "ls-files", "-z"], cwd=source_dir, capture_output=True, check=True)
    return [f for f in out.stdout.decode("utf-8", "surrogateescape").split("\0") if f]


def main(argv):
    if len(argv) != 2:
        print("usage: check_repository_text.py SOURCE_DIR", file=sys.stderr)
        return 2
    source_dir = argv[1]
    try:
        files = tracked_files(source_dir)
    except (OSError, subprocess.CalledProcessError) as e:
        print("cannot list the tracked files of %s: %s" % (source_dir, e), file=sys.stderr)
        return 2
    found = 0
    for name in files:
        path = os.path.join(source_dir, name)
        if not os.path.isfile(path):  # deleted in the working tree, or a submodule
            continue
        with open(path, "rb") as f:
            data = f.read()
        if b"\0" in data:
            continue
        text = data.decode("utf-8", "replace")
        for number, line in enumerate(text.splitlines(), 1):
            if any(p.search(line) for p in PATTERNS):
                print("%s:%d: %s" % (name, number, line.strip()[:160]))
                found += 1
    if found:
        print("%d line(s) name an issue number or a branch; say what is meant instead" % found)
        return 1
    print("no issue numbers or branch names in %d tracked files" % len(files))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
