#!/usr/bin/env python3
"""Checks that every reference in the repository's documents and comments resolves inside it.

    references.py REPO [--help-of PROGRAM ...]

Fails (exit 1, one line per problem: path:line: what) on
  - a pointer outside the repository: DESIGN.md, ../shared, /work/ (a clone has none of them);
  - a Markdown link [text](target) whose target file does not exist;
  - a path in backquotes that starts at a top folder of the repository (`core/...`, `docs/...`,
    `tests/...`, ...) and does not exist (placeholders such as <preset> or NNN are skipped);
  - a section cited as docs/NAME.md "Title" (or NAME.md, "Title") that NAME.md has no heading
    for;
  - an option --name in a document or a comment that no program's --help lists: the PROGRAMs
    given with --help-of (each run with --help; mgcd-sweep's subcommands too), cmake and ctest,
    and the parsers of the repository's own programs and scripts read from their source (C++
    option strings under apps/ and tests/, argparse's add_argument, shell case arms).
Documents are the Markdown files; comments are the // lines of C++ and the # lines of TOML,
CMake, shell and Python files.
"""
import argparse
import os
import re
import subprocess
import sys

TOP = ("core/", "dem/", "dist/", "io/", "apps/", "tests/", "docs/", "python/", "cmake/", ".ci/")
TEXT_ENDINGS = (".md", ".cpp", ".hpp", ".h", ".py", ".sh", ".toml", ".cmake", ".txt", ".in",
                ".json")
OUTSIDE = [re.compile(r"\bDESIGN\.md\b"), re.compile(r"\.\./shared\b"), re.compile(r"/work/")]
# Options of tools outside the repository that its documents name, and that may not be
# installed where the check runs (their --help is then not available).
EXTERNAL = {
    "--allow-run-as-root": "mpirun (Open MPI), tests/dem/peer_compare.sh",
    "--oversubscribe": "mpirun (Open MPI), tests/dist/CMakeLists.txt",
    "--bind-to": "mpirun (Open MPI), docs/distributed.md",
    "--hostfile": "mpirun (Open MPI), README.md",
    "--map-by": "mpirun (Open MPI), README.md",
    "--mca": "mpirun (Open MPI), README.md, docs/distributed.md",
    "--no-install-recommends": "apt-get (Debian), tests/dem/peers/README.md",
    # A script of the repository without a --help: its usage is its header comment.
    "--merge": "tests/fuzz/run_fuzzers.sh, docs/reliability.md",
    "--no-balance": "tests/dist/dist_throughput.cpp (usage in its header), docs/distributed.md",
}
SKIP_DIRS = {".git", "build", "runs", "results", "__pycache__", "node_modules"}


def repo_files(repo):
    try:
        out = subprocess.run(["git", "-C", repo, "ls-files", "--cached", "--others",
                              "--exclude-standard"], capture_output=True, text=True, check=True)
        files = [f for f in out.stdout.splitlines() if f]
    except (OSError, subprocess.CalledProcessError):
        files = []
        for root, dirs, names in os.walk(repo):
            dirs[:] = [d for d in dirs if d not in SKIP_DIRS]
            files += [os.path.relpath(os.path.join(root, n), repo) for n in names]
    keep = []
    for f in files:
        if any(part in SKIP_DIRS for part in f.split("/")[:-1]):
            continue
        base = os.path.basename(f)
        if f.endswith(TEXT_ENDINGS) or base == "CMakeLists.txt":
            if os.path.isfile(os.path.join(repo, f)):
                keep.append(f)
    return sorted(keep)


def comment_lines(path, text):
    """(line number, text) of the lines a reader reads as prose."""
    lines = text.split("\n")
    if path.endswith(".md"):
        in_code = False
        for k, line in enumerate(lines, 1):
            yield k, line
        return
    if path.endswith((".cpp", ".hpp", ".h")):
        for k, line in enumerate(lines, 1):
            at = line.find("//")
            if at >= 0:
                yield k, line[at + 2:]
        return
    if path.endswith(".json"):
        return
    for k, line in enumerate(lines, 1):
        s = line.lstrip()
        if s.startswith("#") and not s.startswith("#!"):
            yield k, s[1:]
        elif path.endswith(".py") and k <= 40:  # module docstrings
            yield k, line


def headings(path):
    out = set()
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"#+\s+(.*?)\s*$", line)
            if m:
                out.add(m.group(1).strip().strip("`"))
    return out


def help_options(programs, repo):
    """Every --option that a program lists, and where it was found."""
    texts = []
    def command(p):
        return [sys.executable, p] if p.endswith(".py") else [p]

    runs = [command(p) + ["--help"] for p in programs]
    for p in programs:
        if p.endswith("mgcd-sweep.py"):
            runs += [command(p) + [sub, "--help"] for sub in ("run", "status", "collect")]
    runs += [["cmake", "--help"], ["cmake", "--build"], ["cmake", "--install"], ["ctest", "--help"]]
    for cmd in runs:
        try:
            r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
            texts.append(r.stdout + r.stderr)
        except (OSError, subprocess.TimeoutExpired):
            continue
    found = set()
    # The repository's own parsers, read from their source: option strings in C++ programs
    # (CLI11's add_option, a hand-written argv loop), argparse's add_argument, and the case
    # arms of shell scripts.
    for f in repo_files(repo) + [".ci/install-deps", ".ci/run"]:
        p = os.path.join(repo, f)
        if not os.path.isfile(p):
            continue
        with open(p, encoding="utf-8", errors="replace") as fh:
            src = fh.read()
        if f.endswith((".cpp", ".hpp")) and f.startswith(("apps/", "tests/")):
            found.update(re.findall(r'"(--[a-z][\w-]*)', src))
        elif f.endswith(".py"):
            found.update(re.findall(r'add_argument\(\s*(?:"-\w",\s*)?"(--[a-z][\w-]*)"', src))
        elif f.endswith(".sh") or f.startswith(".ci/"):
            found.update(re.findall(r"(?<![\w-])(--[a-z][\w-]*)(?=[|)])", src))
    for t in texts:
        found.update(re.findall(r"(?<![\w-])(--[a-z][a-z0-9]*(?:[-_][a-z0-9]+)*)", t))
    return found


OPTION = re.compile(r"(?<![\w/.-])(--[a-z][a-z0-9]*(?:[-_][a-z0-9]+)*)")
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
TICKED = re.compile(r"`([^`\s]+)`")
SECTION = re.compile(r"((?:docs/)?[\w-]+\.md)[\"',]*\s*,?\s*\"([^\"]+)\"")


def check(repo, programs):
    problems = []
    known = help_options(programs, repo)
    files = repo_files(repo)
    self_path = os.path.relpath(os.path.abspath(__file__), os.path.abspath(repo))
    for f in files:
        if f == self_path:
            continue
        path = os.path.join(repo, f)
        with open(path, encoding="utf-8", errors="replace") as fh:
            text = fh.read()
        here = os.path.dirname(f)
        is_doc = f.endswith(".md")
        for k, line in comment_lines(f, text):
            for pat in OUTSIDE:
                if pat.search(line):
                    problems.append(f"{f}:{k}: points outside the repository: "
                                    f"'{pat.pattern}' in: {line.strip()[:100]}")
            if is_doc:
                for target in LINK.findall(line):
                    if re.match(r"[a-z]+:", target) or target.startswith("#"):
                        continue
                    t = target.split("#")[0]
                    if t and not os.path.exists(os.path.normpath(os.path.join(repo, here, t))):
                        problems.append(f"{f}:{k}: link to a missing file: {target}")
            for tok in TICKED.findall(line):
                tok = tok.rstrip(".,;:)")
                if not tok.startswith(TOP) or re.search(r"[<>*{}$]|NNN|\.\.\.|…", tok):
                    continue
                t = tok.split(":")[0].split("#")[0]
                if not os.path.exists(os.path.join(repo, t)):
                    problems.append(f"{f}:{k}: names a missing file: {tok}")
            for doc, title in SECTION.findall(line):
                target = doc if doc.startswith("docs/") else None
                for cand in ([doc] if target else [os.path.join(here, doc), "docs/" + doc, doc]):
                    p = os.path.join(repo, cand)
                    if os.path.isfile(p):
                        target = cand
                        break
                p = os.path.join(repo, target) if target else None
                if not p or not os.path.isfile(p):
                    problems.append(f"{f}:{k}: cites a section of a missing file: {doc}")
                elif title not in headings(p):
                    problems.append(f"{f}:{k}: {doc} has no section \"{title}\"")
            if is_doc or not f.endswith((".py", ".sh")):
                for opt in OPTION.findall(line):
                    if opt not in known and opt not in EXTERNAL:
                        problems.append(f"{f}:{k}: option {opt} is listed by no program's --help")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("repo")
    ap.add_argument("--help-of", nargs="*", default=[], metavar="PROGRAM",
                    help="programs whose --help lists the options documents may name")
    a = ap.parse_args()
    problems = check(a.repo, a.help_of)
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} reference(s) that do not resolve in the repository")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
