#!/usr/bin/env python3
"""Lists the C++ functions of the library and programs that are longer than a limit.

    function_size.py REPO [--max-lines 120] [--allow FILE:FUNCTION ...]

Reads every .cpp and .hpp under core/, dem/, io/ and apps/ of REPO, finds the function bodies
(free functions, member functions, constructors, lambdas at namespace scope) with a small
brace scanner (comments, strings and preprocessor lines removed first), and prints each one
over the limit as `path:line: name: N lines` (from its signature's last line to the closing
brace). Exit code 1 when there is one that is not allowed, 0 otherwise. A function body here
holds all its lambdas: a long lambda makes its function long.
"""
import argparse
import os
import re
import sys

FOLDERS = ("core", "dem", "io", "apps")
CONTROL = {"if", "for", "while", "switch", "catch", "do", "else", "try", "return"}
SCOPES = ("namespace", "class", "struct", "union", "enum", "extern")


def strip(text):
    """The text with comments, string and char literals and preprocessor lines blanked
    (newlines kept, so line numbers stay)."""
    out = []
    i, n = 0, len(text)
    line_start = True
    while i < n:
        c = text[i]
        if line_start and c == "#":
            while i < n and text[i] != "\n":  # a directive, with its continuations
                if text[i] == "\\" and i + 1 < n and text[i + 1] == "\n":
                    out.append("\n")
                    i += 2
                    continue
                i += 1
            continue
        if c == "/" and text.startswith("//", i):
            while i < n and text[i] != "\n":
                i += 1
            continue
        if c == "/" and text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("\n" * text.count("\n", i, j))
            i = j
            continue
        if c == "R" and text.startswith('R"', i) and (i == 0 or not text[i - 1].isalnum()):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if m:
                end = text.find(")" + m.group(1) + '"', i)
                end = n if end < 0 else end + len(m.group(1)) + 2
                out.append('""' + "\n" * text.count("\n", i, end))
                i = end
                continue
        if c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
            line_start = False
            continue
        out.append(c)
        if c == "\n":
            line_start = True
        elif not c.isspace():
            line_start = False
        i += 1
    return "".join(out)


def opens_function(chunk):
    """Whether `{` after this statement text (at namespace or class scope) opens a function."""
    s = " ".join(chunk.split())
    s = re.sub(r"^(template\s*<[^{;]*?>\s*)+", "", s)
    if not s:
        return False
    first = re.match(r"[A-Za-z_]\w*", s)
    if first and (first.group(0) in SCOPES or first.group(0) in CONTROL):
        return False
    if "(" not in s:
        return False
    tail = r"(\s*(const|noexcept(\([^)]*\))?|override|final|mutable|&&|&|->[^{}]*|requires[^{}]*))*\s*$"
    if re.search(r"\)" + tail, s):
        return True
    # A constructor whose initializer list ends with a braced member: ") : a_{}, b_{}".
    return bool(re.search(r"\)\s*:\s*[^;]*[)}]\s*$", s))


def function_name(chunk):
    s = " ".join(chunk.split())
    m = re.search(r"([~\w:<>=!+\-*/\[\]]+|operator\s*\S+)\s*\(", s)
    return m.group(1) if m else s[:40]


def functions(text):
    """(line, name, lines) of every function body in `text`."""
    code = strip(text)
    found = []
    stack = []  # per open brace: ("scope" | "function" | "other", start line, name)
    chunk = []
    line = 1
    for c in code:
        if c == "\n":
            line += 1
        in_function = any(kind == "function" for kind, _, _ in stack)
        if c == "{":
            text_before = "".join(chunk)
            if in_function:
                stack.append(("other", line, ""))
            elif opens_function(text_before):
                stack.append(("function", line, function_name(text_before)))
            elif re.match(r"\s*(template\s*<.*>\s*)?(%s)\b" % "|".join(SCOPES), text_before,
                          re.S) or not text_before.strip():
                stack.append(("scope", line, ""))
            else:
                stack.append(("init", line, ""))  # a braced initializer: part of the statement
            if stack[-1][0] != "init":
                chunk = []
            else:
                chunk.append(c)
            continue
        if c == "}":
            kind, start, name = stack.pop() if stack else ("scope", line, "")
            if kind == "function":
                found.append((start, name, line - start + 1))
            if kind == "init":
                chunk.append(c)
            else:
                chunk = []
            continue
        if c == ";" and not in_function:
            if not (stack and stack[-1][0] == "init"):
                chunk = []
                continue
        chunk.append(c)
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("repo")
    ap.add_argument("--max-lines", type=int, default=120)
    ap.add_argument("--allow", nargs="*", default=[],
                    help="PATH:NAME of a function that may be longer (say why where it is given)")
    a = ap.parse_args()
    allowed = set(a.allow)
    bad = 0
    for folder in FOLDERS:
        for root, dirs, files in os.walk(os.path.join(a.repo, folder)):
            dirs.sort()
            for f in sorted(files):
                if not f.endswith((".cpp", ".hpp")):
                    continue
                path = os.path.join(root, f)
                rel = os.path.relpath(path, a.repo)
                with open(path, encoding="utf-8") as fh:
                    text = fh.read()
                for start, name, lines in functions(text):
                    if lines > a.max_lines:
                        ok = f"{rel}:{name}" in allowed
                        print(f"{rel}:{start}: {name}: {lines} lines"
                              + (" (allowed)" if ok else ""))
                        bad += 0 if ok else 1
    if bad:
        print(f"{bad} function(s) over {a.max_lines} lines: split them into named steps")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
