#!/usr/bin/env python3
"""The command synopsis in docs/commands.md against every `kpe SUBCOMMAND --help`,
both ways, and the relative links of README.md and the docs.

Usage: test_synopsis.py KPE_BINARY [SOURCE_DIR]

An option of a command's --help (all its names, e.g. -o,--output) must appear in that
command's synopsis under at least one of its names, and every option the synopsis names
must be one of the command's --help options; --help itself is exempt. Every command of
`kpe --help` (and of its command groups, e.g. `kpe kpg`) must have a synopsis entry.
README.md's short synopsis (the indented block under '## Command synopsis') may leave
options out ("..."), but every option it names must be one of that command's options and
every command must have a line.
Every relative link [text](path#anchor) in README.md, BENCHMARKS.md and docs/*.md must
name an existing file and, with an anchor, an existing heading of a Markdown file.
"""
import pathlib
import re
import subprocess
import sys

OPTION = re.compile(r"(?<![\w/.:-])(--?[A-Za-z][A-Za-z0-9-]*)")


def run_help(kpe, words):
    out = subprocess.run([kpe, *words, "--help"], capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"`kpe {' '.join(words)} --help` exited {out.returncode}: {out.stderr.strip()}")
    return out.stdout


def help_options(text):
    """Each option of a CLI11 help as the set of its names; subcommand names."""
    options, subcommands, section = [], [], None
    for line in text.splitlines():
        if re.match(r"^\S.*:$", line):
            section = line[:-1]
            continue
        if section == "Options":
            m = re.match(r"^\s+(-[^\s]+)", line)
            if m:
                names = set(m.group(1).split(","))
                if "--help" not in names:
                    options.append(names)
        elif section == "Subcommands":
            m = re.match(r"^\s+([a-z][a-z0-9-]*)\s", line)
            if m:
                subcommands.append(m.group(1))
    return options, subcommands


def commands(kpe, words=()):
    """Every leaf command: a tuple of words -> its options."""
    options, subcommands = help_options(run_help(kpe, list(words)))
    if words and not subcommands:
        return {tuple(words): options}
    found = {}
    for sub in subcommands:
        found.update(commands(kpe, (*words, sub)))
    return found


def synopsis(commands_md):
    """Options per command in the first ``` block after '## Synopsis'."""
    text = commands_md.read_text()
    m = re.search(r"^## Synopsis\n.*?^```\n(.*?)^```$", text, flags=re.S | re.M)
    if not m:
        raise SystemExit(f"{commands_md}: no ``` block under '## Synopsis'")
    entries, current = {}, None
    for line in m.group(1).splitlines():
        if line.startswith("kpe "):
            tokens = line.split()[1:]
            words = []
            for t in tokens:
                if not re.fullmatch(r"[a-z]+", t):
                    break
                words.append(t)
            current = tuple(words) if words else None
            if current is not None:
                entries.setdefault(current, set())
            rest = " ".join(tokens[len(words):])
        elif line[:1].isspace():
            rest = line
        else:
            current, rest = None, ""
        if current is not None:
            entries[current] |= set(OPTION.findall(rest))
    for names in entries.values():
        names.discard("--help")
    return entries


def check_synopsis(kpe, root):
    errors = []
    documented = synopsis(root / "docs" / "commands.md")
    actual = commands(kpe)
    for words, options in sorted(actual.items()):
        name = "kpe " + " ".join(words)
        if words not in documented:
            errors.append(f"{name}: no synopsis entry in docs/commands.md")
            continue
        doc = documented[words]
        for names in options:
            if not names & doc:
                errors.append(f"{name}: option {','.join(sorted(names))} of --help is not in the synopsis")
        known = set().union(*options) if options else set()
        for opt in sorted(doc - known):
            errors.append(f"{name}: synopsis option {opt} is not in `{name} --help`")
    for words in sorted(set(documented) - set(actual)):
        errors.append(f"kpe {' '.join(words)}: in the synopsis but not a command of kpe")
    return errors


def readme_synopsis(readme):
    """Options per command in README.md's indented block under '## Command synopsis'."""
    m = re.search(r"^## Command synopsis\n(.*?)(?=^## )", readme.read_text(), flags=re.S | re.M)
    if not m:
        raise SystemExit(f"{readme}: no '## Command synopsis' section")
    entries = {}
    for line in m.group(1).splitlines():
        if not line.startswith("    "):
            continue
        for part in line.strip().split(", "):
            tokens = part.split()
            if not tokens or tokens[0] != "kpe":
                continue
            words = []
            for tok in tokens[1:]:
                if not re.fullmatch(r"[a-z]+", tok):
                    break
                words.append(tok)
            if words:
                rest = " ".join(tokens[1 + len(words):])
                entries.setdefault(tuple(words), set()).update(OPTION.findall(rest))
    return entries


def check_readme_synopsis(kpe, root):
    errors = []
    actual = commands(kpe)
    short = readme_synopsis(root / "README.md")
    for words, doc in sorted(short.items()):
        name = "kpe " + " ".join(words)
        if words not in actual:
            errors.append(f"README.md: {name} is not a command of kpe")
            continue
        known = set().union(*actual[words]) if actual[words] else set()
        for opt in sorted(doc - known - {"--help"}):
            errors.append(f"README.md: {name}: option {opt} is not in `{name} --help`")
    for words in sorted(set(actual) - set(short)):
        errors.append(f"README.md: kpe {' '.join(words)} has no line in the short synopsis")
    return errors


def anchors(md):
    """GitHub's heading anchors of a Markdown file."""
    found = set()
    for line in md.read_text().splitlines():
        m = re.match(r"^#{1,6}\s+(.*)$", line)
        if m:
            slug = re.sub(r"[^\w\- ]", "", m.group(1).strip().lower()).replace(" ", "-")
            found.add(slug)
    return found


def check_links(root):
    errors = []
    pages = [root / "README.md", root / "BENCHMARKS.md", *sorted((root / "docs").glob("*.md"))]
    for page in pages:
        if not page.exists():
            errors.append(f"{page.relative_to(root)}: missing")
            continue
        text = re.sub(r"^```.*?^```$", "", page.read_text(), flags=re.S | re.M)
        for target in re.findall(r"\]\(([^)\s]+)\)", text):
            if re.match(r"^[a-z]+:", target):
                continue
            path, _, anchor = target.partition("#")
            dest = (page.parent / path).resolve() if path else page
            where = f"{page.relative_to(root)}: link ({target})"
            if not dest.exists():
                errors.append(f"{where}: no such file")
            elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
                errors.append(f"{where}: no heading #{anchor} in {dest.name}")
    readme = (root / "README.md").read_text()
    for needed in ("docs/commands.md", "BENCHMARKS.md"):
        if f"]({needed}" not in readme:
            errors.append(f"README.md: no link to {needed}")
    return errors


def main():
    if len(sys.argv) < 2:
        raise SystemExit(__doc__)
    kpe = sys.argv[1]
    root = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else pathlib.Path(__file__).resolve().parents[2]
    errors = check_synopsis(kpe, root) + check_readme_synopsis(kpe, root) + check_links(root)
    for e in errors:
        print(e)
    if errors:
        print(f"{len(errors)} problem(s)")
        return 1
    print("synopsis matches every --help; every relative link resolves")
    return 0


if __name__ == "__main__":
    sys.exit(main())
