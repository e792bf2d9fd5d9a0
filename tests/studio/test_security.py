#!/usr/bin/python3
"""hoplite studio's security rules over plain HTTP, without a browser (issue 20):
the token on every request (missing or wrong: 403), Host and Origin checked (403), paths
only under the served folder (`../`, absolute paths and links out: 403), request size
limit (413), a bound on concurrent runs (429), a run stopped when its event stream closes,
plug-ins never loaded by a page request or a model's <plugin>.

Usage: test_security.py CASE   (environment: HOPLITE_EXE, HOPLITE_SOURCE_ROOT,
HOPLITE_PUMP_LOGIC)
"""
import http.client
import json
import os
import shutil
import socket
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from studio_server import Studio  # noqa: E402

SRC = os.environ["HOPLITE_SOURCE_ROOT"]
STEP = os.path.join(SRC, "examples", "step-response", "model.xml")


def expect(cond, what):
    if not cond:
        raise AssertionError(what)
    print("ok:", what)


def folder():
    d = tempfile.mkdtemp(prefix="hoplite-studio-")
    os.makedirs(os.path.join(d, "served", "sub"))
    shutil.copy(STEP, os.path.join(d, "served", "model.xml"))
    with open(os.path.join(d, "outside.xml"), "w") as f:
        f.write(open(STEP).read())
    os.symlink(os.path.join(d, "outside.xml"), os.path.join(d, "served", "link_out.xml"))
    os.symlink(d, os.path.join(d, "served", "dir_out"))
    os.symlink("model.xml", os.path.join(d, "served", "link_in.xml"))
    return d


def model_doc(s):
    st, j, _ = s.request("GET", "/api/open?path=model.xml")
    assert st == 200, (st, j)
    return j["model"]


def case_token(s, d):
    st, j, _ = s.request("GET", "/api/registry", token=None)
    print("no token:", st, j)
    expect(st == 403 and "token" in j["error"], "a request without the token is refused, 403")
    st, j, _ = s.request("GET", "/api/registry", token="0" * 32)
    print("wrong token:", st, j)
    expect(st == 403, "a wrong token is refused, 403")
    st, j, _ = s.request("GET", "/api/registry", token=s.token[:-1])
    expect(st == 403, "a token one character short is refused, 403")
    st, j, _ = s.request("GET", "/api/registry")
    expect(st == 200 and len(j["types"]) > 50, "the token in the header is taken, 200")
    st, j, _ = s.request("GET", "/api/registry", token=None,
                         headers={"Cookie": "hoplite_token=" + s.token})
    expect(st == 200, "the token in the cookie is taken, 200")
    st, j, _ = s.request("GET", "/api/registry?token=" + s.token, token=None)
    expect(st == 403, "the URL's token opens the page only, not the API")
    st, page, h = s.request("GET", "/?token=" + s.token, token=None)
    cookie = h.get("Set-Cookie", "")
    print("page:", st, cookie)
    expect(st == 200 and "hoplite studio" in page, "the printed URL opens the page")
    expect(cookie.startswith("hoplite_token=" + s.token) and "HttpOnly" in cookie and
           "SameSite=Strict" in cookie, "the page sets the token as an HttpOnly SameSite cookie")
    st, page, h = s.request("GET", "/", token=None)
    expect(st == 403 and "Set-Cookie" not in h, "the page without the token: 403, no cookie")
    st, j, _ = s.request("POST", "/api/check", body=model_doc(s), token=None)
    expect(st == 403, "a POST without the token is refused")


def case_origin(s, d):
    for origin in ["http://evil.example", "http://127.0.0.1:1", "null",
                   f"http://127.0.0.1:{s.port}.evil.example"]:
        st, j, _ = s.request("GET", "/api/registry", headers={"Origin": origin})
        print("Origin", origin, "->", st, j)
        expect(st == 403, f"a foreign Origin {origin!r} is refused, 403")
    st, j, _ = s.request("POST", "/api/save?path=x.xml", body=model_doc(s),
                         headers={"Origin": "http://evil.example"})
    expect(st == 403 and not os.path.exists(os.path.join(d, "served", "x.xml")),
           "a cross-site save is refused and writes nothing")
    for origin in [f"http://127.0.0.1:{s.port}", f"http://localhost:{s.port}"]:
        st, j, _ = s.request("GET", "/api/registry", headers={"Origin": origin})
        expect(st == 200, f"the studio's own Origin {origin} is taken")
    for host in ["evil.example", f"evil.example:{s.port}", "127.0.0.1", f"127.0.0.2:{s.port}"]:
        st, j, _ = s.request("GET", "/api/registry", host=host)
        print("Host", host, "->", st, j)
        expect(st == 403, f"Host {host!r} is refused (DNS rebinding), 403")
    st, j, _ = s.request("GET", "/api/registry", host=f"localhost:{s.port}")
    expect(st == 200, "Host localhost:PORT is taken")


def case_paths(s, d):
    for p in ["../outside.xml", "sub/../../outside.xml", "/etc/passwd", d + "/outside.xml",
              "link_out.xml", "dir_out/outside.xml", "./model.xml", "sub//model.xml",
              "model.xml%00.xml"]:
        st, j, _ = s.request("GET", "/api/open?path=" + p.replace("%", "%25"))
        print("open", p, "->", st, j.get("error") if isinstance(j, dict) else j)
        expect(st == 403, f"open {p!r} is refused, 403")
    st, j, _ = s.request("GET", "/api/open?path=link_in.xml")
    expect(st == 200, "a link inside the folder to a file inside it opens")
    doc = model_doc(s)
    before = open(os.path.join(d, "outside.xml")).read()
    for p in ["../written.xml", "/tmp/written.xml", "link_out.xml", "dir_out/written.xml",
              "sub/../../written.xml", "model.txt"]:
        st, j, _ = s.request("POST", "/api/save?path=" + p, body=doc)
        print("save", p, "->", st, j.get("error"))
        expect(st == 403, f"save to {p!r} is refused, 403")
    expect(not os.path.exists(os.path.join(d, "written.xml")) and
           open(os.path.join(d, "outside.xml")).read() == before,
           "nothing was written outside the folder")
    os.symlink(os.path.join(d, "nowhere.xml"), os.path.join(d, "served", "dangling.xml"))
    st, j, _ = s.request("POST", "/api/save?path=dangling.xml", body=doc)
    expect(st == 403 and not os.path.exists(os.path.join(d, "nowhere.xml")),
           "a save through a dangling link is refused")
    st, j, _ = s.request("POST", "/api/save?path=sub/new.xml", body=doc)
    expect(st == 200 and j["written"] and os.path.isfile(os.path.join(d, "served", "sub", "new.xml")),
           "a save to a new file under the folder is written")
    # a document naming a subsystem file outside the folder is refused
    doc["system"]["items"].append({"name": "ext", "system": {
        "name": "ext", "file": "../outside.xml", "source": os.path.join(d, "outside.xml"),
        "edited": False, "params": [], "ports": [], "items": [], "connects": []}})
    st, j, _ = s.request("POST", "/api/save?path=sub/ext.xml", body=doc)
    print("save with an outside subsystem ->", st, j["messages"])
    expect(st == 422 and any("outside the served folder" in m["text"] for m in j["messages"]),
           "a model reading a subsystem file from outside the folder is not saved")
    st, j, _ = s.request("GET", "/api/files")
    expect("link_out.xml" not in j["files"] and not any(f.startswith("dir_out") for f in j["files"])
           and "model.xml" in j["files"], "the file list follows no links")


def send_raw(s, head, body_chunks):
    """Send a raw request; return the status line (or '' when the server closed first)."""
    sock = socket.create_connection(("127.0.0.1", s.port), timeout=30)
    sock.sendall(head.encode())
    try:
        for c in body_chunks:
            sock.sendall(c)
    except (BrokenPipeError, ConnectionResetError):
        pass
    data = b""
    try:
        while b"\r\n" not in data:
            k = sock.recv(4096)
            if not k:
                break
            data += k
    except (ConnectionResetError, socket.timeout):
        pass
    sock.close()
    return data.split(b"\r\n")[0].decode()


def case_size(s, d):
    big = 17 << 20
    head = (f"POST /api/check HTTP/1.1\r\nHost: 127.0.0.1:{s.port}\r\n"
            f"X-Hoplite-Token: {s.token}\r\nContent-Length: {big}\r\n\r\n")
    line = send_raw(s, head, [b"x" * 65536])
    print("Content-Length 17 MiB ->", line)
    expect(" 413 " in line, "a request announcing a body over the limit is refused, 413")
    head = (f"POST /api/check HTTP/1.1\r\nHost: 127.0.0.1:{s.port}\r\n"
            f"X-Hoplite-Token: {s.token}\r\nTransfer-Encoding: chunked\r\n\r\n")
    chunk = b"%x\r\n" % (1 << 20) + b"y" * (1 << 20) + b"\r\n"
    line = send_raw(s, head, [chunk] * 17 + [b"0\r\n\r\n"])
    print("chunked 17 MiB ->", line)
    expect(" 413 " in line, "a chunked body growing over the limit is refused, 413")
    line = send_raw(s, f"GET /api/registry?{'a' * 100000} HTTP/1.1\r\nHost: 127.0.0.1:{s.port}\r\n"
                    f"X-Hoplite-Token: {s.token}\r\n\r\n", [])
    print("100 kB URL ->", line)
    expect(" 414 " in line or " 413 " in line or " 431 " in line,
           "an oversized request line is refused")
    st, j, _ = s.request("GET", "/api/registry")
    expect(st == 200, "the studio still answers")


def long_doc(s, stop):
    doc = model_doc(s)
    doc["simulation"]["stop"] = stop
    doc["simulation"]["samples"] = 101
    return doc


def case_runs(s, d):
    doc = long_doc(s, 1e5)  # 1e9 steps: never ends by itself within the test
    ids = []
    for i in range(2):
        st, j, _ = s.request("POST", "/api/run", body=doc)
        expect(st == 200 and j["ok"], f"run {i + 1} of 2 is accepted")
        ids.append(j["run"])
    st, j, _ = s.request("POST", "/api/run", body=doc)
    print("third run ->", st, j)
    expect(st == 429, "a third run at once is refused, 429")
    # open the first run's stream, read one progress event, go away
    c = http.client.HTTPConnection("127.0.0.1", s.port, timeout=30)
    c.request("GET", f"/api/events?run={ids[0]}",
              headers={"Host": f"127.0.0.1:{s.port}", "X-Hoplite-Token": s.token})
    r = c.getresponse()
    expect(r.status == 200 and r.getheader("Content-Type") == "text/event-stream",
           "the run's event stream opens")
    seen = b""
    t0 = time.monotonic()
    while b"event: progress" not in seen or seen.count(b"\n\n") < 3:
        seen += r.fp.read1(4096)
        assert time.monotonic() - t0 < 20, seen
    print(seen.decode().splitlines()[:2])
    expect(b"steps_done" in seen, "progress events arrive while it runs")
    r.close()  # the page goes away: its stream's connection closes
    c.close()
    t0 = time.monotonic()
    while True:
        st, j, _ = s.request("GET", f"/api/results?run={ids[0]}")
        if st == 200 or time.monotonic() - t0 > 20:
            break
        time.sleep(0.1)
    print("after the stream closed:", st, {k: j[k] for k in ("complete", "status")},
          f"{time.monotonic() - t0:.2f} s")
    expect(st == 200 and j["complete"] is False and j["status"] == "HL_ERR_STOPPED",
           "the run stopped when its event stream closed (results kept, incomplete)")
    expect(len(j["time"]) >= 1, "the samples logged so far are kept")
    st, j, _ = s.request("POST", "/api/run", body=doc)
    expect(st == 200, "with one run stopped, a new one is accepted")


def case_sweep_concurrent(s, d):
    """A sweep does not hold up the other requests on the model: checks and layouts are
    answered while its runs go on (before, every model request waited for the sweep)."""
    doc = long_doc(s, 2000.0)  # 2e7 steps a run: seconds each
    out = {}

    def sweep():
        out["t0"] = time.monotonic()
        out["res"] = s.request("POST", "/api/sweep", body={
            "model": doc, "param": "kc", "values": ["1e-11", "2e-11", "3e-11", "4e-11"],
            "summary": "gauge.out"})
        out["t1"] = time.monotonic()

    th = threading.Thread(target=sweep)
    th.start()
    time.sleep(0.5)
    answered = []
    while th.is_alive():
        t = time.monotonic()
        st, j, _ = s.request("POST", "/api/check", body=model_doc(s))
        if th.is_alive():
            answered.append((time.monotonic() - t, st == 200 and j["ok"]))
        time.sleep(0.1)
    th.join()
    st, j, _ = out["res"]
    print(f"sweep: {st}, {out['t1'] - out['t0']:.2f} s; checks answered during it:",
          [f"{a:.3f}" for a, _ in answered])
    expect(st == 200 and j["ok"] and len(j["runs"]) == 4 and
           all(r["state"] == "ok" for r in j["runs"]), "the sweep ran its four runs")
    expect(len(answered) >= 3 and all(ok for _, ok in answered),
           "checks were answered while the sweep went on")
    med = sorted(a for a, _ in answered)[len(answered) // 2]
    expect(med < 1.0, f"their median time is under 1 s ({med:.3f} s)")


def case_plugins(s, d):
    plug = os.environ["HOPLITE_PUMP_LOGIC"]
    demo = os.path.join(SRC, "examples", "plugins", "pump-logic", "demo.xml")
    text = open(demo).read()
    import re
    text = re.sub(r'<plugin path="[^"]*"', f'<plugin path="{plug}"', text)
    with open(os.path.join(d, "served", "demo.xml"), "w") as f:
        f.write(text)
    st, j, _ = s.request("GET", "/api/open?path=demo.xml")
    print("open a netlist with <plugin> ->", st, [m["line"] for m in j["messages"]][:2])
    expect(st == 422 and any(m["status"] == "HL_ERR_UNKNOWN_TYPE" for m in j["messages"]),
           "a model's <plugin> is not loaded by the studio (its types stay unknown)")
    st, j, _ = s.request("GET", "/api/registry")
    expect(not any(t["origin"] != "built-in" for t in j["types"]),
           "the registry holds the built-in types only")
    doc = model_doc(s)
    doc["plugins"] = [plug]
    doc["system"]["items"].append({"name": "logic", "type": "signal.pump_logic",
                                   "params": [], "starts": []})
    st, j, _ = s.request("POST", "/api/check", body=doc)
    expect(not j["ok"] and any(m["status"] == "HL_ERR_UNKNOWN_TYPE" for m in j["messages"]),
           "a plug-in named by the page's document is not loaded")


def case_data_files(s, d):
    # a file a parameter names (signal.table) is read only from under the served folder
    with open(os.path.join(d, "outside.csv"), "w") as f:
        f.write("t,y\n0,1\n1,2\n")
    with open(os.path.join(d, "served", "inside.csv"), "w") as f:
        f.write("t,y\n0,1\n1,2\n")
    for path, allowed in [(os.path.join(d, "outside.csv"), False), ("../outside.csv", False),
                          ("inside.csv", True)]:
        doc = model_doc(s)
        doc["system"]["items"].append({"name": "tab", "type": "signal.table",
                                       "params": [{"name": "file", "value": path}],
                                       "starts": []})
        st, j, _ = s.request("POST", "/api/check", body=doc)
        denied = any(m["status"] == "HL_ERR_DENIED" for m in j["messages"])
        print(path, "->", st, [m["text"] for m in j["messages"]][:2])
        if allowed:
            expect(not denied, f"a table under the served folder ({path}) is read")
        else:
            expect(not j["ok"] and denied, f"a table outside the served folder ({path}) is refused")


def case_plugins_cli(s, d):
    st, j, _ = s.request("GET", "/api/registry")
    origins = {t["origin"] for t in j["types"]}
    print("origins:", origins)
    expect(any(o != "built-in" for o in origins),
           "a plug-in given with --plugin is in the registry the page gets")


CASES = {"token": case_token, "origin": case_origin, "paths": case_paths, "size": case_size,
         "runs": case_runs, "plugins": case_plugins, "plugins_cli": case_plugins_cli,
         "data_files": case_data_files, "sweep_concurrent": case_sweep_concurrent}


def main():
    case = sys.argv[1]
    d = folder()
    args = ["--plugin", os.environ["HOPLITE_PUMP_LOGIC"]] if case == "plugins_cli" else []
    s = Studio(os.path.join(d, "served"), *args)
    try:
        CASES[case](s, d)
    finally:
        rc = s.stop()
        shutil.rmtree(d)
    err = s.proc.stderr.read().decode()
    if err:
        print("studio stderr:", err)
    if rc != 0:
        raise AssertionError(f"the studio exited with {rc} on SIGTERM")
    print("ok: the studio stopped cleanly on SIGTERM")


main()
