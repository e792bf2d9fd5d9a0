#!/usr/bin/python3
"""`hoplite plot` and `hoplite render` run as a user would: exit codes, messages, and the
files written (or not written). Usage: cli_plot.py HOPLITE_EXE MODELS_DIR TEST_NAME.

MODELS_DIR holds examples/step-response/model.xml's folder layout: the test runs that model
to get real results files, then plots them. Each test works in a fresh temporary folder
and checks that a failing command leaves no file behind."""
import json
import os
import struct
import subprocess
import sys
import tempfile
import zlib

EXE, STEP_MODEL, RENDER_MODELS, NAME = sys.argv[1:5]


def run(*args, cwd):
    p = subprocess.run([EXE, *args], cwd=cwd, capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def fail(msg):
    print("FAIL:", msg, file=sys.stderr)
    sys.exit(1)


def expect(cond, msg):
    if not cond:
        fail(msg)


def files(d):
    return sorted(f for f in os.listdir(d) if not f.startswith("."))


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    expect(head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG")
    return struct.unpack(">II", head[16:24])


def png_pixels(path):
    """Decode an 8-bit RGB or RGBA, non-interlaced PNG (what hoplite writes)."""
    data = open(path, "rb").read()
    pos, idat, w, h, ctype = 8, b"", 0, 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            expect(depth == 8 and ctype in (2, 6), "unexpected PNG format")
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    rows, prev, stride = [], bytearray(w * bpp), w * bpp
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        rows.append(bytes(line))
        prev = line
    return w, h, bpp, rows


def results(d):
    """Run the step-response example into d: results.json and results.csv."""
    code, _, err = run("run", STEP_MODEL, "-o", "results.json", "--csv", "results.csv", cwd=d)
    expect(code == 0, f"hoplite run failed: {err}")


def t_help(d):
    options = {"plot": ["-o FILE", "--var", "--panel", "--unit", "--measured", "--xy",
                        "--xunit", "--size", "--title"],
               "render": ["-o FILE", "--size", "--system", "--auto-layout"]}
    for cmd, opts in options.items():
        code, out, _ = run(cmd, "--help", cwd=d)
        expect(code == 0 and f"Usage: hoplite {cmd}" in out, f"{cmd} --help")
        expect("Exit codes:" in out and "  3  unreadable or invalid input" in out,
               f"{cmd} --help lists exit codes")
        for o in opts:
            expect(o in out, f"{cmd} --help names {o}")
        for other in (["help", cmd], [cmd, "-h"]):
            code2, out2, _ = run(*other, cwd=d)
            expect(code2 == 0 and out2 == out, f"'{' '.join(other)}' is the same text")
    code, out, _ = run("--help", cwd=d)
    expect("plot" in out and "render" in out, "main help lists plot and render")


def t_plot_png(d):
    results(d)
    code, _, err = run("plot", "results.json", "-o", "fig.png", "--panel", "gauge.out",
                       "--unit", "bar", "--panel", "orifice.P2.q", "--unit", "L/min",
                       "--size", "640x480", cwd=d)
    expect(code == 0, f"plot failed: {err}")
    expect(png_size(os.path.join(d, "fig.png")) == (640, 480), "size from --size")
    expect(files(d) == ["fig.png", "results.csv", "results.json"], f"files: {files(d)}")
    # The same figure from the CSV results is the same image, byte for byte, and running
    # again gives the same bytes.
    code, _, err = run("plot", "results.csv", "-o", "fig2.png", "--panel", "gauge.out",
                       "--unit", "bar", "--panel", "orifice.P2.q", "--unit", "L/min",
                       "--size", "640x480", cwd=d)
    expect(code == 0, f"plot from CSV failed: {err}")
    a = open(os.path.join(d, "fig.png"), "rb").read()
    b = open(os.path.join(d, "fig2.png"), "rb").read()
    expect(a == b, "JSON and CSV results give the same PNG bytes")


def t_plot_units(d):
    """The final pressure (100 bar supply, settled) lands on the row of 100 in bar."""
    results(d)
    code, _, err = run("plot", "results.json", "-o", "p.svg", "--var", "gauge.out", "--unit",
                       "bar", cwd=d)
    expect(code == 0, f"plot failed: {err}")
    svg = open(os.path.join(d, "p.svg")).read()
    expect(svg.count("<path") == 1, "one trace, one path")
    expect(">gauge.out [bar]</text>" in svg, "axis label with the display unit")
    expect(">100</text>" in svg, "a tick at 100 bar")
    doc = json.load(open(os.path.join(d, "results.json")))
    final_bar = doc["variables"]["gauge.out"]["values"][-1] / 1e5
    expect(abs(final_bar - 100.0) < 0.5, f"final pressure {final_bar} bar")
    # Wrong dimension: clear error, no file.
    code, _, err = run("plot", "results.json", "-o", "q.svg", "--var", "gauge.out", "--unit",
                       "L/min", cwd=d)
    expect(code == 3 and "cannot show 'gauge.out' in 'L/min'" in err, f"unit error: {err}")
    expect(not os.path.exists(os.path.join(d, "q.svg")), "no output after a unit error")


def t_plot_measured_xy(d):
    results(d)
    doc = json.load(open(os.path.join(d, "results.json")))
    t = doc["time"]
    p = doc["variables"]["gauge.out"]["values"]
    with open(os.path.join(d, "measured.csv"), "w") as f:
        f.write("time,gauge.out [bar]\n")
        for i in range(0, len(t), 10):
            f.write(f"{t[i]},{p[i] / 1e5 * 1.02}\n")
    code, _, err = run("plot", "results.json", "--measured", "measured.csv", "-o", "m.svg",
                       "--var", "gauge.out", "--unit", "bar", cwd=d)
    expect(code == 0, f"plot --measured failed: {err}")
    svg = open(os.path.join(d, "m.svg")).read()
    expect(svg.count('class="trace"') == 2, "simulated and measured traces")
    expect(">gauge.out (measured)</text>" in svg, "legend names the measured trace")
    dashed = [l for l in svg.splitlines() if 'class="trace"' in l and "dasharray" in l]
    expect(len(dashed) == 1, "the measured trace is dashed")
    # The measured trace (2 % above, in bar) ends within the plot's 0..100 bar range: its
    # last point sits a little above the simulated one's.
    def last_y(line):
        return float(line.split('"')[-2].split()[-1])
    sim = [l for l in svg.splitlines() if 'class="trace"' in l and "dasharray" not in l][0]
    expect(last_y(dashed[0]) < last_y(sim), "measured trace above simulated")
    # A measured file with no matching column is an error.
    with open(os.path.join(d, "other.csv"), "w") as f:
        f.write("time,nothing\n0,1\n1,2\n")
    code, _, err = run("plot", "results.json", "--measured", "other.csv", "-o", "n.svg",
                       "--var", "gauge.out", cwd=d)
    expect(code == 3 and "no column of the measured data" in err, f"measured mismatch: {err}")
    expect(not os.path.exists(os.path.join(d, "n.svg")), "no output")
    # XY mode: flow against pressure.
    code, _, err = run("plot", "results.json", "-o", "xy.png", "--xy",
                       "gauge.out,orifice.P2.q", "--xunit", "bar", "--unit", "L/min", cwd=d)
    expect(code == 0, f"--xy failed: {err}")
    code, _, err = run("plot", "results.json", "-o", "xy.svg", "--xy",
                       "gauge.out,orifice.P2.q", "--xunit", "bar", "--unit", "L/min", cwd=d)
    svg = open(os.path.join(d, "xy.svg")).read()
    expect(">gauge.out [bar]</text>" in svg and ">orifice.P2.q [L/min]</text>" in svg,
           "XY axis labels")
    expect(svg.count("<path") == 1, "one XY trace")


def t_plot_pixels(d):
    """A constant signal (command.out after its step, 99 bar in Pa) drawn from the CLI:
    the PNG has the trace colour on one row across the right part of the plot."""
    results(d)
    code, _, err = run("plot", "results.json", "-o", "c.png", "--var", "command.out",
                       "--size", "600x400", cwd=d)
    expect(code == 0, f"plot failed: {err}")
    w, h, bpp, rows = png_pixels(os.path.join(d, "c.png"))
    def is_blue(x, y):
        # The trace colour (31, 119, 180) blended with white by the antialiasing: blue
        # well above red. Nothing else in the figure is blue.
        px = rows[y][x * bpp:x * bpp + 3]
        return px[2] - px[0] > 50
    # Columns after the step (left of any legend): one run of blue rows, on one row.
    found = set()
    for x in range(w // 4, w // 2, 5):
        ys = [y for y in range(h) if is_blue(x, y)]
        expect(ys and ys[-1] - ys[0] <= 2, f"column {x}: blue rows {ys[:5]}...")
        found.add(ys[0])
    expect(len(found) <= 2, f"the constant trace changes row: {sorted(found)}")


def t_plot_bad_input(d):
    results(d)
    # Unknown variable: named, with a suggestion, exit 3, no file.
    code, _, err = run("plot", "results.json", "-o", "x.png", "--var", "gauge.ot", cwd=d)
    expect(code == 3, f"unknown variable exit {code}")
    expect("gauge.ot" in err and "did you mean 'gauge.out'" in err, f"message: {err}")
    # Empty results file.
    open(os.path.join(d, "empty.json"), "w").close()
    code, _, err = run("plot", "empty.json", "-o", "x.png", cwd=d)
    expect(code == 3 and "empty.json" in err and "empty file" in err, f"empty: {err}")
    # Results with a header but no samples.
    with open(os.path.join(d, "nosamples.csv"), "w") as f:
        f.write("time,a\ns,Pa\n")
    code, _, err = run("plot", "nosamples.csv", "-o", "x.png", cwd=d)
    expect(code == 3 and "no samples" in err, f"no samples: {err}")
    # Missing file.
    code, _, err = run("plot", "missing.json", "-o", "x.png", cwd=d)
    expect(code == 3 and "missing.json" in err, f"missing: {err}")
    # Unwritable output path.
    code, _, err = run("plot", "results.json", "-o", "no_such_dir/x.png", cwd=d)
    expect(code == 4 and "no_such_dir/x.png" in err, f"unwritable: {err}")
    # Usage errors (exit 2): unknown extension, no -o, bad size, --xy with --panel.
    for args, needle in ((["results.json", "-o", "x.gif"], ".png or .svg"),
                         (["results.json"], "missing -o"),
                         (["-o", "x.png"], "missing RESULTS"),
                         (["results.json", "-o", "x.png", "--size", "10x10"], "--size"),
                         (["results.json", "-o", "x.png", "--xy", "a"], "--xy"),
                         (["results.json", "-o", "x.png", "--xy", "a,b", "--var", "c"],
                          "--xy"),
                         (["results.json", "-o", "x.png", "--bogus"], "unknown option")):
        code, _, err = run("plot", *args, cwd=d)
        expect(code == 2 and needle in err, f"usage {args}: exit {code}, {err}")
    expect(files(d) == ["empty.json", "nosamples.csv", "results.csv", "results.json"],
           f"stray files: {files(d)}")


def t_render(d):
    code, _, err = run("render", STEP_MODEL, "-o", "d.png", cwd=d)
    expect(code == 0, f"render failed: {err}")
    w, h = png_size(os.path.join(d, "d.png"))
    expect(200 < w < 2000 and 100 < h < 1500, f"size {w}x{h}")
    code, _, err = run("render", STEP_MODEL, "-o", "d.svg", "--size", "800x300", cwd=d)
    expect(code == 0, f"render svg failed: {err}")
    svg = open(os.path.join(d, "d.svg")).read()
    for name in ("command", "supply", "orifice", "chamber", "gauge"):
        expect(f">{name}</text>" in svg, f"component {name} drawn")
    expect(svg.count('class="wire"') == 4, "four connections")
    code, _, err = run("render", os.path.join(RENDER_MODELS, "circuit_nopos.xml"), "-o",
                       "a.png", cwd=d)
    expect(code == 0, f"auto layout render failed: {err}")
    code, _, err = run("render", os.path.join(RENDER_MODELS, "circuit.xml"), "--system",
                       "meter", "-o", "s.png", cwd=d)
    expect(code == 0, f"--system render failed: {err}")
    # Bad input.
    code, _, err = run("render", "missing.xml", "-o", "x.png", cwd=d)
    expect(code == 3 and "missing.xml" in err, f"missing model: {err}")
    code, _, err = run("render", os.path.join(RENDER_MODELS, "circuit.xml"), "--system",
                       "nope", "-o", "x.png", cwd=d)
    expect(code == 3 and "no subsystem 'nope'" in err, f"bad --system: {err}")
    code, _, err = run("render", STEP_MODEL, "-o", "no_such_dir/x.png", cwd=d)
    expect(code == 4 and "no_such_dir/x.png" in err, f"unwritable: {err}")
    code, _, err = run("render", STEP_MODEL, "-o", "x.jpg", cwd=d)
    expect(code == 2 and ".png or .svg" in err, f"extension: {err}")
    code, _, err = run("render", STEP_MODEL, cwd=d)
    expect(code == 2 and "missing -o" in err, f"no -o: {err}")
    expect(files(d) == ["a.png", "d.png", "d.svg", "s.png"], f"stray files: {files(d)}")


def t_plot_label_overlap(d):
    """The tutorial's four panels of the crane (two with two variables) at 900x600: each
    y-axis label stays within its panel's height, so no label runs into its neighbour's
    (issue 24: "[bar]load.P2.x [mm]"). By the pixels: the dark pixels of the label column
    (left of the tick labels) lie within the rows of some panel's frame."""
    crane = os.path.join(os.path.dirname(os.path.dirname(STEP_MODEL)), "crane", "model.xml")
    code, _, err = run("run", crane, "-o", "crane.json", cwd=d)
    expect(code == 0, f"run failed: {err}")
    panels = ["--panel", "load.P2.x", "--unit", "mm",
              "--panel", "pline.P1[1].p,cyl.P1[1].p", "--unit", "bar",
              "--panel", "pump.P2.q,relief.P2.q", "--unit", "L/min",
              "--panel", "valve.xv", "--unit", "mm"]
    for out in ("p.png", "p.svg"):
        code, _, err = run("plot", "crane.json", "-o", out, "--size", "900x600", *panels, cwd=d)
        expect(code == 0, f"plot failed: {err}")
    # the panels' frames from the SVG (the same layout as the PNG: one font, one measure)
    import re
    svg = open(os.path.join(d, "p.svg")).read()
    spans = [(float(y), float(y) + float(hh)) for y, hh in re.findall(
        r'<rect class="axis" x="[^"]*" y="([^"]*)" width="[^"]*" height="([^"]*)"', svg)]
    expect(len(spans) == 4, f"four panel frames: {spans}")
    w, h, bpp, rows = png_pixels(os.path.join(d, "p.png"))
    def dark(x, y):
        px = rows[y][x * bpp:x * bpp + 3]
        return max(px) < 110
    # the label column: x < 19 (13 px font, labels at 0.5 font size from the edge)
    label_rows = sorted({y for y in range(h) for x in range(0, 19) if dark(x, y)})
    expect(label_rows, "the y-axis labels are drawn")
    outside = [y for y in label_rows if not any(a <= y <= b for a, b in spans)]
    expect(len(label_rows) > 4 * 10, f"four labels drawn: {len(label_rows)} rows")
    expect(not outside, f"label pixels outside every panel (rows {outside[:8]}...), "
           f"panels {spans}")


def t_pump_symbols(d):
    # ISO 1219-1: a fixed-displacement pump is a circle with the delivery triangle; a
    # variable one has an arrow across it (a line and its head). Issue 24: the fixed pump
    # was drawn with a diagonal stroke that read as variable displacement.
    counts = {}
    for kind in ("fixed_pump", "variable_pump"):
        model = os.path.join(d, kind + ".xml")
        with open(model, "w") as f:
            f.write('<?xml version="1.0"?>\n<model name="p" version="1">\n'
                    '  <simulation start="0" stop="0.01" step="1e-4" samples="11"/>\n'
                    f'  <component type="hydraulic.{kind}" name="pump"/>\n'
                    '</model>\n')
        code, _, err = run("render", model, "-o", kind + ".svg", cwd=d)
        expect(code == 0, f"render {kind}: {err}")
        svg = open(os.path.join(d, kind + ".svg")).read()
        counts[kind] = (svg.count("<polygon"), svg.count("<line") + svg.count("<path"))
    (fp, fl), (vp, vl) = counts["fixed_pump"], counts["variable_pump"]
    expect(vp == fp + 1 and vl == fl + 1,
           f"the variable pump has one arrow (line and head) more than the fixed one: {counts}")


TESTS = {n[2:]: f for n, f in globals().items() if n.startswith("t_")}

if NAME not in TESTS:
    fail(f"no test named {NAME}")
with tempfile.TemporaryDirectory(prefix="hoplite-plot-cli-") as tmp:
    TESTS[NAME](tmp)
print("ok", NAME)
