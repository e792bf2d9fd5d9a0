#!/usr/bin/env python3
"""Every function declared in the public headers (core/include/hoplite/*.h) is exported by
the hoplite program (`nm -D --defined-only`), so that a plug-in calling it resolves at load
time. static inline accessors (hl_port, hl_in, ...) need no symbol and are skipped.

Environment: HOPLITE_EXE, HOPLITE_SOURCE_ROOT.
"""
import glob
import os
import re
import subprocess
import sys

EXE = os.environ["HOPLITE_EXE"]
INC = os.path.join(os.environ["HOPLITE_SOURCE_ROOT"], "core", "include", "hoplite")


def declared_functions(text):
    """Names of the non-inline functions a header declares (prototypes and definitions at
    file scope), from the text with comments and preprocessor lines removed."""
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    text = re.sub(r"^\s*#(?:[^\n]*\\\n)*[^\n]*", " ", text, flags=re.M)
    # extern "C" { ... } (its closing brace stood under #ifdef __cplusplus, removed above)
    text = re.sub(r'extern\s+"C"\s*\{', " ", text)
    names = set()
    depth = 0
    stmt = ""
    for ch in text:
        if ch == "{":
            if depth == 0:
                stmt = ""  # the head of a body: static inline function, struct, enum
            depth += 1
            continue
        if ch == "}":
            depth = max(0, depth - 1)
            continue
        if depth:
            continue
        stmt += ch
        if ch == ";":
            s = " ".join(stmt.split())
            stmt = ""
            if s.startswith(("typedef", "static")) or "(" not in s:
                continue
            if re.match(r"^(?:struct|enum|union)\b[^(]*;$", s):
                continue
            m = re.match(r"^[\w\s\*]*?\b(hl_\w+)\s*\(", s)
            if m:
                names.add(m.group(1))
    return names


def main():
    headers = sorted(glob.glob(os.path.join(INC, "*.h")))
    if not headers:
        print("no headers in", INC, file=sys.stderr)
        return 1
    declared = {}
    for h in headers:
        with open(h) as f:
            for name in declared_functions(f.read()):
                declared[name] = os.path.basename(h)
    nm = subprocess.run(["nm", "-D", "--defined-only", EXE], capture_output=True, text=True,
                        check=True)
    exported = {line.split()[-1] for line in nm.stdout.splitlines()
                if len(line.split()) >= 3 and line.split()[1] in "TtWi"}
    missing = sorted(n for n in declared if n not in exported)
    print(f"{len(declared)} functions declared in {len(headers)} public headers; "
          f"{len(declared) - len(missing)} exported by {os.path.basename(EXE)}")
    for probe in ("hl_comp_fail", "hl_registry_add", "hl_plugin_load", "hl_start"):
        if probe not in declared:
            print(f"FAIL: the header parser missed {probe}", file=sys.stderr)
            return 1
    for n in missing:
        print(f"FAIL: {n} ({declared[n]}) is not exported", file=sys.stderr)
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
