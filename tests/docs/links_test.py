#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Every relative link and image in README.md and docs/*.md names a file or directory that
exists, and every #anchor a heading of the page it points into (GitHub's heading ids). Links in
code (fenced or indented blocks, `spans`) are not links.

Usage: links_test.py SOURCE_DIR
"""
import glob
import os
import re
import sys

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def prose(text, keep_code_spans=False):
    """The text outside code: fenced blocks, indented blocks after a blank line, and code spans
    unless keep_code_spans (a heading's id keeps their text)."""
    lines, fenced, indented, previous_blank = [], False, False, True
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        if fenced:
            continue
        is_code = line.startswith(("    ", "\t")) and (previous_blank or indented)
        indented = is_code or (indented and not line.strip())
        previous_blank = not line.strip()
        if not is_code:
            lines.append(line.replace("`", "") if keep_code_spans else re.sub(r"`[^`]*`", "", line))
    return lines


def anchors(path):
    """GitHub's ids of the headings of a page: lower case, punctuation dropped, spaces to
    hyphens, a repeated id numbered."""
    seen = {}
    with open(path, encoding="utf-8") as f:
        for line in prose(f.read(), keep_code_spans=True):
            heading = re.match(r"#{1,6}\s+(.*?)\s*#*\s*$", line)
            if not heading:
                continue
            slug = re.sub(r"[^\w\- ]", "", heading.group(1).lower()).replace(" ", "-")
            seen[slug] = seen.get(slug, -1) + 1
            yield slug if seen[slug] == 0 else f"{slug}-{seen[slug]}"


def broken_links(page):
    with open(page, encoding="utf-8") as f:
        text = f.read()
    for line in prose(text):
        for target in LINK.findall(line):
            if re.match(r"[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                continue
            path, _, anchor = target.partition("#")
            resolved = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
            if not os.path.exists(resolved):
                yield f"{page}: {target}: no such file"
            elif anchor and resolved.endswith(".md") and anchor not in set(anchors(resolved)):
                yield f"{page}: {target}: no heading #{anchor}"


def main():
    root = sys.argv[1]
    pages = [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "docs", "*.md")))
    problems = [p for page in pages for p in broken_links(page)]
    for p in problems:
        print(p)
    if problems:
        sys.exit(f"{len(problems)} broken links in {len(pages)} pages")
    print(f"links resolve in {len(pages)} pages")


if __name__ == "__main__":
    main()
