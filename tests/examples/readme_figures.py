#!/usr/bin/python3
"""Every figure an example's README quotes comes from a script of the example and equals its
output today: this runs the scripts and compares.

  readme_figures.py README.md [--update] [NAME=VALUE]...

A block of the README

    <!-- figures: SCRIPT ARG... -->
    ...the script's standard output, verbatim...
    <!-- end figures -->

is checked by running `/usr/bin/python3 SCRIPT ARG...` in the README's folder, with every
ARG that is a NAME given on the command line replaced by its VALUE (HOPLITE=build/tools/
hoplite, ...). The output must equal the block line by line, except cells of a Markdown
table column whose header says "CPU": times measured on a shared machine, which must only
be numbers on both sides. --update rewrites the blocks with the output instead (the file
is replaced atomically). Exit 0 when every block matches, 1 when one does not or a script
fails.
"""
import os
import re
import subprocess
import sys
import tempfile

BLOCK = re.compile(r"<!-- figures: (.*?) -->\n(.*?)<!-- end figures -->\n", re.S)


def cells(line):
    return [c.strip() for c in line.strip().strip("|").split("|")]


def is_number(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


def compare(want, got):
    """Differences between the README block and the script's output, as text lines."""
    wl, gl = want.splitlines(), got.splitlines()
    diffs = []
    if len(wl) != len(gl):
        diffs.append("the README has %d lines, the script printed %d" % (len(wl), len(gl)))
    cpu, prev_table = set(), False
    for n, (w, g) in enumerate(zip(wl, gl), 1):
        in_table = w.startswith("|")
        if in_table and not prev_table:   # a table's header row: its CPU columns
            cpu = {i for i, c in enumerate(cells(w)) if "CPU" in c}
        prev_table = in_table
        if w == g:
            continue
        if in_table and g.startswith("|"):
            cw, cg = cells(w), cells(g)
            if len(cw) == len(cg) and all(
                    a == b or (i in cpu and is_number(a) and is_number(b))
                    for i, (a, b) in enumerate(zip(cw, cg))):
                continue
        diffs.append("line %d: README  %s\n         script  %s" % (n, w, g))
    return diffs


def main():
    args = sys.argv[1:]
    if not args:
        raise SystemExit(__doc__)
    readme = os.path.abspath(args[0])
    update = "--update" in args
    subst = dict(a.split("=", 1) for a in args[1:] if "=" in a)
    with open(readme) as f:
        text = f.read()
    blocks = list(BLOCK.finditer(text))
    if not blocks:
        raise SystemExit("%s: no <!-- figures: ... --> block" % readme)
    bad = 0
    out = []
    pos = 0
    for b in blocks:
        argv = [subst.get(a, a) for a in b.group(1).split()]
        r = subprocess.run(["/usr/bin/python3"] + argv, cwd=os.path.dirname(readme),
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.stderr.write(r.stderr)
            print("FAIL %s: `%s` exited with %d" % (readme, b.group(1), r.returncode))
            bad += 1
            continue
        diffs = compare(b.group(2), r.stdout)
        if update:
            out.append(text[pos:b.start(2)] + r.stdout)
            pos = b.end(2)
        print("%s %s: %s (%d lines)%s" % ("ok  " if not diffs or update else "FAIL", readme,
                                           b.group(1), len(r.stdout.splitlines()),
                                           " updated" if update and diffs else ""))
        if diffs and not update:
            bad += 1
            print("\n".join("     " + d for d in diffs))
    if update and not bad:
        out.append(text[pos:])
        fd, tmp = tempfile.mkstemp(dir=os.path.dirname(readme), prefix=".readme.")
        with os.fdopen(fd, "w") as f:
            f.write("".join(out))
        os.replace(tmp, readme)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
