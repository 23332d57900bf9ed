#!/usr/bin/python3
"""The repository stands alone: no tracked file refers to a place outside it, and every
relative link of the Markdown pages (README.md, docs/) names a file that is there.

    stands_alone.py REPO

What counts as outside: a path that climbs out of the checkout (`../shared/...`, or any
relative link that resolves above the repository's root), and the names of the design notes
that lived beside it before they moved into docs/ (`ARCHITECTURE.md`, `paper.tex`). Third-
party packages installed into the tree (node_modules) are not ours and are not read.
Exit 0, or 1 with every offender listed.
"""
import os
import re
import subprocess
import sys

OUTSIDE = re.compile(r"\.\./shared\b|\bARCHITECTURE\.md\b|\bpaper\.tex\b")
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
THIS = "tests/repo/stands_alone.py"  # names the patterns it looks for


def tracked(repo):
    p = subprocess.run(["git", "-C", repo, "ls-files", "-z"], capture_output=True)
    if p.returncode != 0:
        sys.exit(f"stands_alone: {repo} is not a git checkout: {p.stderr.decode().strip()}")
    return [f for f in p.stdout.decode().split("\0") if f and "node_modules/" not in f]


def main():
    repo = os.path.abspath(sys.argv[1])
    files = tracked(repo)
    if len(files) < 100:
        sys.exit(f"stands_alone: only {len(files)} tracked files in {repo}: not this repository")
    problems = []
    pages = 0
    for f in files:
        path = os.path.join(repo, f)
        try:
            with open(path, encoding="utf-8") as fh:
                text = fh.read()
        except (UnicodeDecodeError, IsADirectoryError, FileNotFoundError):
            continue  # binary files (images), submodule entries
        if f != THIS:
            for n, line in enumerate(text.splitlines(), 1):
                if OUTSIDE.search(line):
                    problems.append(f"{f}:{n}: refers outside the repository: {line.strip()[:120]}")
        if f.endswith(".md") and (f == "README.md" or f.startswith("docs/")):
            pages += 1
            for n, line in enumerate(text.splitlines(), 1):
                for target in LINK.findall(line):
                    if re.match(r"^[a-z]+:", target) or target.startswith("#"):
                        continue  # a URL, or an anchor on the same page
                    rel = target.split("#", 1)[0]
                    where = os.path.normpath(os.path.join(os.path.dirname(path), rel))
                    if not where.startswith(repo + os.sep):
                        problems.append(f"{f}:{n}: link leaves the repository: {target}")
                    elif not os.path.exists(where):
                        problems.append(f"{f}:{n}: link to a missing file: {target}")
    if pages < 3:
        problems.append(f"only {pages} Markdown pages found: README.md and docs/ expected")
    for p in problems:
        print(p)
    if problems:
        print(f"stands_alone: {len(problems)} problems")
        return 1
    print(f"stands_alone: {len(files)} files, {pages} pages: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
