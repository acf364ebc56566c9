#!/usr/bin/env python3
"""The documentation's links hold and nothing refers to a file outside the repository.

usage: check_links.py [REPO_ROOT]   (default: two folders up from this file)

Checks, and exits 1 listing every failure as file:line: message:
  1. every relative Markdown link (inline [text](target), reference [id]: target, <a href>) in
     README.md, docs/, schema/, models/ and results/ resolves to a file or folder of the
     repository that git does not ignore; a #anchor into a Markdown file names one of its
     headings (GitHub's slugs) or an explicit <a id="...">;
  2. every docs/... path cited in src/, schema/, studies/, tests/ and bench/ (code comments,
     Doc strings, study comments) resolves the same way, anchor included;
  3. no file of the repository's sources or documentation mentions the design or reference
     notes that live outside it, nor a path into the folder beside it.
Python 3 standard library only.
"""
import os
import re
import subprocess
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
MARKDOWN_DIRS = ["README.md", "docs", "schema", "models", "results"]
CITING_DIRS = ["src", "schema", "studies", "tests", "bench"]
FORBIDDEN_DIRS = ["README.md", "docs", "schema", "models", "results", "src", "studies", "tests", "bench",
                  "cluster", "cmake", "CMakeLists.txt", "CMakePresets.json"]
# Spelled in pieces so that this file does not mention them itself.
FORBIDDEN = ["DESIGN" + ".md", "REFERENCES" + ".md", ".." + "/shared"]
SKIP_DIRS = {".git", "build", "__pycache__"}

problems = []


def walk(entries, suffixes=None):
    for entry in entries:
        path = os.path.join(ROOT, entry)
        if os.path.isfile(path):
            yield path
            continue
        for folder, dirs, files in os.walk(path):
            dirs[:] = sorted(d for d in dirs if d not in SKIP_DIRS)
            for name in sorted(files):
                if suffixes is None or name.endswith(suffixes):
                    yield os.path.join(folder, name)


def read_text(path):
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return None
    if b"\0" in data:
        return None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return None


def rel(path):
    return os.path.relpath(path, ROOT)


def git_ignored(paths):
    """The subset of `paths` that git ignores (empty where git is unavailable)."""
    if not paths:
        return set()
    try:
        out = subprocess.run(["git", "-C", ROOT, "check-ignore", "--no-index", "--stdin"],
                             input="\n".join(paths), capture_output=True, text=True)
    except OSError:
        return set()
    if out.returncode not in (0, 1):
        return set()
    return set(line.strip() for line in out.stdout.splitlines() if line.strip())


def strip_code(text):
    """Blank out code (fenced blocks, indented blocks after a blank line, inline spans): links
    there are examples. Line numbers are kept."""
    out, fence, prev_blank, in_block = [], None, True, False
    for line in text.split("\n"):
        m = re.match(r"\s*(```+|~~~+)", line)
        if fence:
            out.append("")
            if m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence):
                fence = None
            continue
        if m:
            fence = m.group(1)
            out.append("")
            continue
        blank = line.strip() == ""
        in_block = (line.startswith(("    ", "\t")) and not blank) and (prev_blank or in_block)
        prev_blank = blank
        if in_block:
            out.append("")
            continue
        out.append(re.sub(r"(`+)(.+?)\1", lambda s: " " * len(s.group(0)), line))
    return "\n".join(out)


_anchor_cache = {}


def anchors(md_path):
    """GitHub's heading slugs of a Markdown file, with explicit <a id/name> anchors."""
    if md_path in _anchor_cache:
        return _anchor_cache[md_path]
    text = read_text(md_path) or ""
    found, counts, fence = set(), {}, None
    for line in text.split("\n"):
        m = re.match(r"\s*(```+|~~~+)", line)
        if fence:
            if m and m.group(1)[0] == fence[0]:
                fence = None
            continue
        if m:
            fence = m.group(1)
            continue
        h = re.match(r"#{1,6}\s+(.*?)\s*#*\s*$", line)
        if h:
            title = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", h.group(1))  # links -> their text
            title = re.sub(r"<[^>]+>", "", title)
            slug = re.sub(r"[^\w\- ]", "", title.lower()).replace(" ", "-")
            n = counts.get(slug, 0)
            counts[slug] = n + 1
            found.add(slug if n == 0 else f"{slug}-{n}")
        for a in re.finditer(r"<a\s+(?:id|name)=\"([^\"]+)\"", line):
            found.add(a.group(1))
    _anchor_cache[md_path] = found
    return found


pending = []  # (where, line, target path (absolute), anchor, shown target)


def check_target(where, line, base_dir, target):
    target = target.strip()
    if not target or re.match(r"[a-zA-Z][a-zA-Z0-9+.-]*:", target):  # http:, mailto:, ...
        return
    path_part, _, anchor = target.partition("#")
    if path_part.startswith("/"):
        problems.append(f"{where}:{line}: absolute link {target!r}")
        return
    resolved = os.path.normpath(os.path.join(base_dir, path_part)) if path_part else None
    pending.append((where, line, resolved, anchor, target))


def check_markdown(path):
    text = read_text(path)
    if text is None:
        return 0
    where, base, n = rel(path), os.path.dirname(path), 0
    body = strip_code(text)
    for i, line in enumerate(body.split("\n"), 1):
        for m in re.finditer(r"!?\[[^\]]*\]\(\s*<?([^)\s>]*)>?(?:\s+\"[^\"]*\")?\s*\)", line):
            check_target(where, i, base, m.group(1)); n += 1
        m = re.match(r"\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(\s+\".*\")?\s*$", line)
        if m:
            check_target(where, i, base, m.group(1)); n += 1
        for m in re.finditer(r"<a\s+[^>]*href=\"([^\"]+)\"", line):
            check_target(where, i, base, m.group(1)); n += 1
    return n


CITED = re.compile(r"(?<![\w./-])docs/[\w./-]*[\w-](?:#[\w-]+)?")


def check_citations(path):
    text = read_text(path)
    if text is None:
        return 0
    n = 0
    for i, line in enumerate(text.split("\n"), 1):
        for m in CITED.finditer(line):
            check_target(rel(path), i, ROOT, m.group(0)); n += 1
    return n


def check_forbidden(path):
    text = read_text(path)
    if text is None:
        return
    for i, line in enumerate(text.split("\n"), 1):
        for word in FORBIDDEN:
            if word in line:
                problems.append(f"{rel(path)}:{i}: refers to {word!r}, which is outside the repository")


def main():
    links = sum(check_markdown(p) for p in walk(MARKDOWN_DIRS, (".md",)))
    citations = sum(check_citations(p) for p in walk(CITING_DIRS))
    for p in walk(FORBIDDEN_DIRS):
        check_forbidden(p)

    existing = [r for (_, _, r, _, _) in pending if r and os.path.exists(r)]
    ignored = git_ignored(sorted(set(rel(r) for r in existing if r.startswith(ROOT + os.sep))))
    for where, line, resolved, anchor, shown in pending:
        if resolved is not None:
            if not (resolved == ROOT or resolved.startswith(ROOT + os.sep)):
                problems.append(f"{where}:{line}: {shown!r} leaves the repository")
                continue
            if not os.path.exists(resolved):
                problems.append(f"{where}:{line}: {shown!r} does not exist")
                continue
            if rel(resolved) in ignored:
                problems.append(f"{where}:{line}: {shown!r} is git-ignored (absent from a clone)")
                continue
        md = resolved if resolved is not None else os.path.join(ROOT, where)
        if anchor and md.endswith(".md") and os.path.isfile(md) and anchor not in anchors(md):
            problems.append(f"{where}:{line}: no heading or anchor #{anchor} in {rel(md)}")

    # Guard: a check that saw nothing would pass for the wrong reason.
    if links < 20 or citations < 10:
        problems.append(f"only {links} Markdown links and {citations} docs/ citations found: wrong root {ROOT}?")
    for p in problems:
        print(p)
    print(f"check_links: {links} Markdown links, {citations} docs/ citations, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
