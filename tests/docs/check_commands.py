#!/usr/bin/python3
"""docs/commands.md against the program's own --help, both ways.

Usage: check_commands.py STEADYHAND_BINARY DOCS_COMMANDS_MD [OTHER_MD...]

- Every subcommand that `steadyhand --help` lists has a section "## `NAME`" in the document, once.
- Every long option (--foo) that `steadyhand NAME --help` lists appears in NAME's section.
- Every long option the document gives a subcommand exists in that subcommand's --help.
- The document names no subcommand that --help does not list (a "## `NAME`" heading, or
  `steadyhand NAME` in code).

Which subcommand an option in the document belongs to:
- in code (a fenced block, or an inline `code span`) that runs `steadyhand NAME ...`: NAME's,
  up to a shell comment (" #") or the next `steadyhand NAME`; an option in that comment belongs
  to the section's subcommand;
- in code that does not run steadyhand (scripts, cmake, benchmarks): to no subcommand, unchecked;
- anywhere else in a subcommand's section (prose, a table, a code span without `steadyhand`):
  to the section's subcommand. Outside the subcommands' sections prose is not checked.
--help and --version may appear anywhere and need not.

In the other documents (the README, the other pages of docs/), only the examples are checked: every
`steadyhand NAME --option` in code names a subcommand and an option that exist.

Each problem is one line naming the subcommand and the option; the exit code is 1 when there is
any, 0 otherwise.
"""
import os
import re
import subprocess
import sys

FLAG = re.compile(r"(?<![\w-])--[A-Za-z0-9][A-Za-z0-9_-]*")
RUNS = re.compile(r"(?<![\w.-])steadyhand[ \t]+([a-z][a-z0-9_-]*)(?!\w)")
SECTION = re.compile(r"^## (.*?)\s*$")
COMMAND_HEADING = re.compile(r"^`([^`\s]+)`$")
SPAN = re.compile(r"`([^`]+)`")
ALWAYS = {"--help", "--version"}


def run_help(binary, *args):
    r = subprocess.run([binary, *args, "--help"], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"check_commands: `steadyhand {' '.join(args + ('--help',))}` exited {r.returncode}: {r.stderr.strip()}")
    return r.stdout


def help_block(text, title):
    """The lines of one block of CLI11's help ("Options:", "Subcommands:") up to the next block."""
    lines, inside = [], False
    for line in text.splitlines():
        if re.match(r"^\S.*:$", line):
            inside = line == title
            continue
        if inside:
            lines.append(line)
    return lines


def subcommands(binary):
    # A subcommand's line starts at column 2; a wrapped description is indented further.
    names = [m.group(1) for line in help_block(run_help(binary), "Subcommands:")
             if (m := re.match(r"^  ([a-z0-9][a-z0-9-]*)\s", line))]
    if not names:
        sys.exit("check_commands: `steadyhand --help` lists no subcommands (has its format changed?)")
    return names


def long_options(binary, sub):
    flags = set()
    for line in help_block(run_help(binary, sub), "Options:"):
        m = re.match(r"^  (-\S+)", line)  # the names' column: "  -p,--pathway TEXT=1"
        if m:
            flags.update(n for n in m.group(1).split(",") if n.startswith("--"))
    if "--help" not in flags:
        sys.exit(f"check_commands: `steadyhand {sub} --help` lists no options (has its format changed?)")
    return flags - ALWAYS


def code_uses(text, section_sub):
    """(subcommand or None, flag) pairs of one line of code, and the subcommands it runs."""
    uses, runs = [], []
    found = list(RUNS.finditer(text))
    if not found:
        return uses, runs
    for i, m in enumerate(found):
        runs.append(m.group(1))
        end = found[i + 1].start() if i + 1 < len(found) else len(text)
        part = text[m.end():end]
        comment = re.search(r"(?:^|\s)#", part)
        command, note = (part[:comment.start()], part[comment.start():]) if comment else (part, "")
        uses += [(m.group(1), f) for f in FLAG.findall(command)]
        uses += [(section_sub, f) for f in FLAG.findall(note)]
    return uses, runs


def read_doc(path, known, examples_only=False):
    """The document's sections by subcommand, and every (line, subcommand, flag, section) it names;
    with examples_only, only the flags of `steadyhand NAME ...` in code."""
    sections, uses, problems = {}, [], []
    section_sub, in_code, pending = None, False, ""
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    for number, line in enumerate(lines, 1):
        if line.lstrip().startswith("```"):
            in_code, pending = not in_code, ""
            continue
        where = f"{path}:{number}"
        if in_code:
            # A shell line continued with a backslash is read as one line.
            if line.endswith("\\"):
                pending += line[:-1] + " "
                continue
            text, pending = pending + line, ""
            found, runs = code_uses(text, section_sub)
            uses += [(where, s, fl, section_sub) for s, fl in found]
            problems += [f"{where}: `steadyhand {r}`: no such subcommand in `steadyhand --help`"
                         for r in runs if r not in known]
            continue
        heading = SECTION.match(line)
        if heading:
            m = COMMAND_HEADING.match(heading.group(1))
            section_sub = m.group(1) if m and not examples_only else None
            if section_sub is not None:
                if section_sub not in known:
                    problems.append(f"{where}: section `{section_sub}`: no such subcommand in `steadyhand --help`")
                elif section_sub in sections:
                    problems.append(f"{where}: section `{section_sub}` again (first at line {sections[section_sub]})")
                sections.setdefault(section_sub, number)
            continue
        if line.startswith("# "):
            section_sub = None
            continue
        prose = line
        for span in SPAN.finditer(line):
            found, runs = code_uses(span.group(1), section_sub)
            if runs:
                prose = prose.replace(span.group(0), " ")
                uses += [(where, s, fl, section_sub) for s, fl in found]
                problems += [f"{where}: `steadyhand {r}`: no such subcommand in `steadyhand --help`"
                             for r in runs if r not in known]
        uses += [(where, section_sub, fl, section_sub) for fl in FLAG.findall(prose)]
    return sections, uses, problems


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__.strip().splitlines()[2])
    binary, doc = sys.argv[1], sys.argv[2]
    others = [o for o in sys.argv[3:] if os.path.abspath(o) != os.path.abspath(doc)]
    known = subcommands(binary)
    options = {s: long_options(binary, s) for s in known}
    sections, uses, problems = read_doc(doc, set(known))
    for other in others:
        _, other_uses, other_problems = read_doc(other, set(known), examples_only=True)
        uses += other_uses
        problems += other_problems

    for where, sub, flag, _ in uses:
        if sub is None or sub not in options or flag in ALWAYS:
            continue
        if flag not in options[sub]:
            problems.append(f"{where}: `steadyhand {sub}` has no option {flag} (extra: not in `steadyhand {sub} --help`)")
    for sub in known:
        if sub not in sections:
            problems.append(f"{doc}: no section \"## `{sub}`\" for the subcommand {sub} (`steadyhand --help` lists it)")
            continue
        # An option counts for its subcommand's section only when it is named inside that section.
        inside = {fl for _, s, fl, sec in uses if s == sub and sec == sub}
        for flag in sorted(options[sub] - inside):
            problems.append(f"{doc}:{sections[sub]}: section `{sub}` is missing {flag} "
                            f"(`steadyhand {sub} --help` lists it)")
    for p in problems:
        print(p)
    if problems:
        print(f"check_commands: {len(problems)} problem(s) between {doc} and steadyhand --help")
        return 1
    print(f"check_commands: {doc} matches --help: {len(known)} subcommands, "
          f"{sum(len(o) for o in options.values())} options")
    return 0


if __name__ == "__main__":
    sys.exit(main())
