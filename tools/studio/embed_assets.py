#!/usr/bin/python3
"""Write the studio's page files into one C source (the files the browser loads are served
from the hoplite program itself, nothing else is installed or fetched).
Usage: embed_assets.py OUT.c FILE..."""
import os
import sys

MIME = {".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8",
        ".css": "text/css; charset=utf-8", ".json": "application/json",
        ".svg": "image/svg+xml", ".png": "image/png"}


def main():
    out, files = sys.argv[1], sys.argv[2:]
    lines = ['#include "studio_assets.h"', "#include <string.h>", ""]
    table = []
    for i, f in enumerate(files):
        data = open(f, "rb").read()
        name = "/" + os.path.basename(f)
        mime = MIME[os.path.splitext(f)[1]]
        body = ",".join(str(b) for b in data)
        lines.append(f"static const unsigned char a{i}[] = {{{body},0}};")
        table.append(f'    {{"{name}", "{mime}", a{i}, {len(data)}}},')
    lines.append("static const hl_studio_asset assets[] = {")
    lines += table
    lines.append("};")
    lines.append("""
const hl_studio_asset *hl_studio_asset_find(const char *path)
{
    for (size_t i = 0; i < sizeof assets / sizeof assets[0]; i++)
        if (strcmp(assets[i].path, path) == 0)
            return &assets[i];
    return NULL;
}""")
    with open(out + ".tmp", "w") as fh:
        fh.write("\n".join(lines) + "\n")
    os.replace(out + ".tmp", out)


main()
