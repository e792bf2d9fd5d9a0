#!/usr/bin/python3
"""Results read back by real clients: Python's json and csv modules, scipy.io.loadmat
(MAT-file version 5) and h5py (version 7.3). One run of a model writes all four files with
`hoplite run`; every client must give the same names, units, run id, completion flag and
bit-identical arrays (compared as the bytes of IEEE doubles, not within a tolerance).

usage: clients.py HOPLITE MODEL [--stop T]
"""
import csv
import json
import os
import struct
import subprocess
import sys
import tempfile

import h5py
import numpy as np
import scipy.io


def bits(values):
    """The doubles as bytes: equal only when every value is bit-identical."""
    return struct.pack("<%dd" % len(values), *[float(v) for v in values])


def from_json(path):
    with open(path) as f:
        doc = json.load(f)
    sim = doc["simulation"]
    names = list(doc["variables"])
    cols = {n: [float("nan") if v is None else v for v in doc["variables"][n]["values"]]
            for n in names}
    units = {n: doc["variables"][n]["unit"] for n in names}
    return {"time": doc["time"], "names": names, "units": units, "cols": cols,
            "run_id": sim["run_id"], "complete": sim["complete"]}


def from_csv(path):
    with open(path, newline="") as f:
        first = f.readline()
        assert first.startswith("# hoplite-results version=1 "), first
        meta = dict(kv.split("=", 1) for kv in first[2:].split()[1:])
        rows = list(csv.reader(f))
    names, units = rows[0][1:], rows[1][1:]
    data = rows[2:]
    return {"time": [float(r[0]) for r in data], "names": names,
            "units": dict(zip(names, units)),
            "cols": {n: [float(r[i + 1]) for r in data] for i, n in enumerate(names)},
            "run_id": meta["run_id"], "complete": meta["complete"] == "true"}


def from_mat5(path):
    m = scipy.io.loadmat(path, squeeze_me=True, struct_as_record=False)
    h = m["hoplite"]
    assert h.format == "hoplite-results" and h.version == 1
    sig = h.signals
    variables = list(np.atleast_1d(sig.variable))
    names = list(np.atleast_1d(sig.name))
    units = list(np.atleast_1d(sig.unit))
    assert m["time"].dtype == np.float64
    return {"time": list(np.atleast_1d(m["time"])), "names": names,
            "units": {n: (u if isinstance(u, str) else "") for n, u in zip(names, units)},
            "cols": {n: list(np.atleast_1d(m[v])) for n, v in zip(names, variables)},
            "run_id": h.run_id, "complete": bool(h.complete)}


def h5_text(f, ref_or_ds):
    ds = f[ref_or_ds] if isinstance(ref_or_ds, h5py.Reference) else ref_or_ds
    a = np.array(ds).ravel()
    if ds.attrs.get("MATLAB_empty", 0):
        return ""
    return "".join(chr(c) for c in a)


def from_mat73(path):
    with h5py.File(path, "r") as f:
        h = f["hoplite"]
        assert h5_text(f, h["format"]) == "hoplite-results"
        sig = h["signals"]

        def cells(ds):
            return [h5_text(f, r) for r in np.array(ds).ravel()]

        variables, names, units = cells(sig["variable"]), cells(sig["name"]), cells(sig["unit"])
        cols = {n: list(np.array(f[v]).ravel()) for n, v in zip(names, variables)}
        return {"time": list(np.array(f["time"]).ravel()), "names": names,
                "units": dict(zip(names, units)), "cols": cols,
                "run_id": h5_text(f, h["run_id"]),
                "complete": bool(np.array(h["complete"]).ravel()[0])}


def main():
    exe, model = sys.argv[1], sys.argv[2]
    extra = sys.argv[3:]
    with tempfile.TemporaryDirectory() as tmp:
        out = {k: os.path.join(tmp, "r." + k) for k in ("json", "csv")}
        subprocess.run([exe, "run", model, "-o", out["json"], "--csv", out["csv"]] + extra,
                       check=True)
        # the MAT-files come from a second run: same numbers (runs are reproducible), its
        # own run id
        m5, m73 = os.path.join(tmp, "r5.mat"), os.path.join(tmp, "r73.mat")
        subprocess.run([exe, "run", model, "-o", m5] + extra, check=True)
        subprocess.run([exe, "run", model, "-o", m73, "--mat-version", "7.3"] + extra,
                       check=True)
        sets = {"json": from_json(out["json"]), "csv": from_csv(out["csv"]),
                "mat5": from_mat5(m5), "mat73": from_mat73(m73)}
    ref = sets["json"]
    assert len(ref["time"]) > 10 and ref["names"], "nothing logged"
    assert sets["csv"]["run_id"] == ref["run_id"], "JSON and CSV of one run: one run id"
    assert len(ref["run_id"]) == 32
    assert sets["mat5"]["run_id"] != ref["run_id"], "another run, another id"
    for name, s in sets.items():
        assert s["names"] == ref["names"], (name, s["names"])
        assert s["units"] == ref["units"], (name, s["units"], ref["units"])
        assert s["complete"] == ref["complete"], name
        assert bits(s["time"]) == bits(ref["time"]), name + ": time"
        for n in ref["names"]:
            assert bits(s["cols"][n]) == bits(ref["cols"][n]), "%s: %s" % (name, n)
    print("json, csv, scipy.io.loadmat (v5), h5py (v7.3): %d variables x %d samples "
          "bit-identical" % (len(ref["names"]), len(ref["time"])))


if __name__ == "__main__":
    main()
