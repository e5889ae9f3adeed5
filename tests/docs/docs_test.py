#!/usr/bin/env python3
"""The documentation says only what exists (README.md and docs/).

- Every relative link resolves to a file of the repository.
- Every `pilesafe ...` command line the docs show (in code spans and code blocks) names
  subcommands that exist, and options that the subcommand's --help lists; the same for the
  service, driver and example programs.
- No path of a particular machine: the checkout's own absolute path, or a home folder.
- docs/cli.md is what tools/cli_reference.py prints now.

    docs_test.py SOURCE_DIR BINARY_DIR
"""
import pathlib
import re
import subprocess
import sys

source = pathlib.Path(sys.argv[1]).resolve()
binary = pathlib.Path(sys.argv[2]).resolve()
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tools"))
import cli_reference  # noqa: E402  (tools/cli_reference.py)

programs = {"pilesafe": binary / "tools/pilesafe/pilesafe", **dict(cli_reference.programs(binary))}

documents = [source / "README.md"] + sorted((source / "docs").rglob("*.md"))
problems = []
helps = {}


def help_of(words):
    key = tuple(words)
    if key not in helps:
        run = subprocess.run([str(programs[words[0]]), *words[1:], "--help"], capture_output=True, text=True)
        helps[key] = run.stdout + run.stderr if run.returncode == 0 else None
    return helps[key]


subcommands = cli_reference.subcommands


def check_command(words, where):
    """words: a program and what follows it up to the end of the command."""
    path = [words[0]]
    text = help_of(path)
    if text is None:
        problems.append(f"{where}: `{' '.join(path)} --help` fails")
        return
    rest = words[1:]
    while rest and rest[0] in subcommands(text):
        path.append(rest.pop(0))
        text = help_of(path)
        if text is None:
            problems.append(f"{where}: `{' '.join(path)} --help` fails")
            return
    if words[0] == "pilesafe" and rest and re.fullmatch(r"[a-z]+", rest[0]) and len(path) == 1:
        problems.append(f"{where}: `pilesafe {rest[0]}` is not a subcommand")
    for word in rest:
        for option in re.findall(r"^(--[a-z][a-z0-9-]*)", word):
            if not re.search(rf"(^|[\s,]){re.escape(option)}\b", text, re.M):
                problems.append(f"{where}: `{' '.join(path)}` has no option {option}")


def commands_in(snippet):
    """Each command line of a snippet that starts with a known program (after environment
    assignments, sudo, exec or time), split into words; prose that names a program is not one."""
    for line in re.split(r"[;|&\n]+|\$\(", snippet):
        words = line.replace("\\", " ").split()
        for i, word in enumerate(words):
            name = pathlib.PurePosixPath(word).name
            if name in programs and all("=" in w or w in ("sudo", "exec", "time") for w in words[:i]):
                yield [name] + words[i + 1:]
                break


for document in documents:
    text = document.read_text()
    name = document.relative_to(source)
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"^[a-z]+:", target) or target.startswith("#"):
            continue
        if not (document.parent / target.split("#")[0]).exists():
            problems.append(f"{name}: the link {target} leads nowhere")
    for path in re.findall(rf"(?<![\w.])(?:{re.escape(str(source))}|/home|/root)/[^\s`)]*", text):
        problems.append(f"{name}: names a machine path {path}")
    blocks = re.findall(r"```[a-z]*\n(.*?)```", text, re.S)
    spans = re.findall(r"`([^`\n]+)`", re.sub(r"```.*?```", "", text, flags=re.S))
    for snippet in blocks + spans:
        for words in commands_in(snippet):
            check_command(words, name)

cli_md = source / "docs/cli.md"
try:
    if not cli_md.exists():
        problems.append("docs/cli.md is missing: tools/cli_reference.py build/release > docs/cli.md")
    elif cli_md.read_text().rstrip() != cli_reference.reference(binary):
        problems.append("docs/cli.md is stale: tools/cli_reference.py build/release > docs/cli.md")
except subprocess.CalledProcessError as e:
    problems.append(f"tools/cli_reference.py: {e}")

for problem in problems:
    print(problem)
print(f"{len(documents)} documents, {len(helps)} help texts read, {len(problems)} problems")
sys.exit(1 if problems else 0)
