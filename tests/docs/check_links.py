#!/usr/bin/python3
"""Every relative link of the given Markdown files points to a file that exists, and a link to a
heading (file.md#anchor, or #anchor) to a heading that exists (GitHub's anchors).

Usage: check_links.py FILE.md...

Each broken link is one line naming the file, the line and the link; the exit code is 1 when there
is any, 0 otherwise. Links in code (fenced blocks, `code spans`) and to other sites are not read.
"""
import os
import re
import sys

LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")


def prose_lines(path):
    """(number, line) of the lines outside fenced code, with code spans blanked."""
    in_code = False
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f.read().splitlines(), 1):
            if line.lstrip().startswith("```"):
                in_code = not in_code
                continue
            if not in_code:
                yield number, line


def slug(text):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", text)  # a link in a heading: its text
    text = text.replace("`", "").lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path, cache={}):
    if path not in cache:
        seen, out = {}, set()
        for _, line in prose_lines(path):
            m = HEADING.match(line)
            if m:
                s = slug(m.group(2))
                n = seen.get(s, 0)
                seen[s] = n + 1
                out.add(s if n == 0 else f"{s}-{n}")
        cache[path] = out
    return cache[path]


def main():
    problems = []
    for doc in sys.argv[1:]:
        for number, line in prose_lines(doc):
            line = re.sub(r"`[^`]*`", "", line)
            for m in LINK.finditer(line):
                target = m.group(1)
                if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                    continue
                path, _, anchor = target.partition("#")
                file = os.path.normpath(os.path.join(os.path.dirname(doc), path)) if path else doc
                where = f"{doc}:{number}: ({target})"
                if not os.path.exists(file):
                    problems.append(f"{where}: no such file {file}")
                elif anchor and file.endswith(".md") and anchor not in anchors(file):
                    problems.append(f"{where}: {file} has no heading with the anchor #{anchor}")
    for p in problems:
        print(p)
    if problems:
        print(f"check_links: {len(problems)} broken link(s)")
        return 1
    print(f"check_links: every relative link of {len(sys.argv) - 1} file(s) resolves")
    return 0


if __name__ == "__main__":
    sys.exit(main())
