#!/usr/bin/python3
"""The libraries export exactly their public API (issue 17, "What it must show").

Every function (and variable) declared in the public headers (the include/hoplite/ folders
of core/, components/, netlist/ and tools/*/) is exported by its library (`nm -D
--defined-only`): libhoplite-draw for the drawing headers, libhoplite for the others, so
that a plug-in or an embedder calling it resolves. And nothing else is: every symbol the
libraries export is a declared one (internal functions stay hidden, -fvisibility=hidden),
and the hoplite program exports no hl_ symbol at all (plug-ins resolve the kernel from
libhoplite, not from the program). static inline accessors (hl_port, hl_in, ...) need no
symbol and are skipped.

Environment: HOPLITE_EXE, HOPLITE_SOURCE_ROOT, HOPLITE_BUILD_ROOT.
"""
import glob
import os
import re
import subprocess
import sys

EXE = os.environ["HOPLITE_EXE"]
SRC = os.environ["HOPLITE_SOURCE_ROOT"]
BUILD = os.environ["HOPLITE_BUILD_ROOT"]
LIB = os.path.join(BUILD, "tools", "libhoplite.so")
DRAW = os.path.join(BUILD, "tools", "libhoplite-draw.so")
DRAW_HEADERS = {"draw.h", "plot.h", "render.h", "draw_api.h"}


def declared_names(text):
    """Names of the non-inline functions and extern variables a header declares at file
    scope, from the text with comments and preprocessor lines removed."""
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
            if s.startswith(("typedef", "static")):
                continue
            if re.match(r"^(?:struct|enum|union)\b[^(]*;$", s):
                continue
            m = re.match(r"^[\w\s\*]*?\b(hl_\w+)\s*\(", s)
            if m:
                names.add(m.group(1))
                continue
            m = re.match(r"^(?:HL_API\s+)?extern\s[\w\s\*]*?\b(hl_\w+)\s*(?:\[\])?;$", s)
            if m:
                names.add(m.group(1))
    return names


def exported(path):
    """The symbols path defines and exports, the sanitizers' own (__asan_*, __odr_asan.*,
    __ubsan_*, in a -Db_sanitize build) left out."""
    nm = subprocess.run(["nm", "-D", "--defined-only", path], capture_output=True, text=True,
                        check=True)
    return {line.split()[-1] for line in nm.stdout.splitlines()
            if len(line.split()) >= 3 and line.split()[1] in "TtWiDRBV" and
            not line.split()[-1].startswith(("__asan", "__odr_asan", "__ubsan", "__lsan"))}


def main():
    headers = sorted(glob.glob(os.path.join(SRC, "core", "include", "hoplite", "*.h")) +
                     glob.glob(os.path.join(SRC, "components", "include", "hoplite", "*.h")) +
                     glob.glob(os.path.join(SRC, "netlist", "include", "hoplite", "*.h")) +
                     glob.glob(os.path.join(SRC, "tools", "*", "include", "hoplite", "*.h")))
    if not headers:
        print("no public headers under", SRC, file=sys.stderr)
        return 1
    want = {LIB: {}, DRAW: {}}
    for h in headers:
        lib = DRAW if os.path.basename(h) in DRAW_HEADERS else LIB
        with open(h) as f:
            for name in declared_names(f.read()):
                want[lib][name] = os.path.basename(h)
    for probe in ("hl_comp_fail", "hl_registry_add", "hl_plugin_load", "hl_start",
                  "hl_job_load", "hl_hmf_types"):
        if probe not in want[LIB]:
            print(f"FAIL: the header parser missed {probe}", file=sys.stderr)
            return 1
    bad = 0
    for lib, declared in want.items():
        have = exported(lib)
        missing = sorted(n for n in declared if n not in have)
        extra = sorted(n for n in have if n not in declared)
        print(f"{os.path.basename(lib)}: {len(declared)} declared in the public headers, "
              f"{len(have)} exported")
        for n in missing:
            print(f"FAIL: {n} ({declared[n]}) is not exported by {os.path.basename(lib)}",
                  file=sys.stderr)
        for n in extra:
            print(f"FAIL: {os.path.basename(lib)} exports {n}, which no public header "
                  f"declares (an internal symbol)", file=sys.stderr)
        bad += len(missing) + len(extra)
    from_exe = sorted(n for n in exported(EXE) if n.startswith("hl_"))
    for n in from_exe:
        print(f"FAIL: the hoplite program exports {n}", file=sys.stderr)
    bad += len(from_exe)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
