"""Start `hoplite studio` on a folder for a test and talk to it (tests/studio/)."""
import http.client
import json
import os
import re
import select
import signal
import subprocess
import time

EXE = os.environ.get("HOPLITE_EXE", "")


class Studio:
    """A studio serving `folder` (its own process, stopped by stop() or at exit)."""

    def __init__(self, folder, *args, env=None):
        self.proc = subprocess.Popen([EXE, "studio", folder, "--port", "0", *args],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     env=env)
        deadline = time.monotonic() + 20
        self.url = None
        out = b""
        fd = self.proc.stdout.fileno()
        while time.monotonic() < deadline and self.url is None:
            r, _, _ = select.select([fd], [], [], 0.5)
            if r:
                k = os.read(fd, 4096)
                if not k:
                    break
                out += k
                m = re.search(rb"(http://127\.0\.0\.1:(\d+)/\?token=([0-9a-f]+))", out)
                if m:
                    self.url = m.group(1).decode()
                    self.port, self.token = int(m.group(2)), m.group(3).decode()
        lines = [out.decode("utf-8", "replace")]
        if self.url is None:
            self.stop()
            raise RuntimeError("the studio printed no URL: " + "".join(lines) +
                               self.proc.stderr.read().decode())
        self.base = f"http://127.0.0.1:{self.port}"

    def request(self, method, path, body=None, headers=None, token=True, host=None):
        """(status, parsed JSON or text, response headers)"""
        c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=60)
        h = {"Host": host or f"127.0.0.1:{self.port}"}
        if token is True:
            h["X-Hoplite-Token"] = self.token
        elif token:
            h["X-Hoplite-Token"] = token
        h.update(headers or {})
        if isinstance(body, (dict, list)):
            body = json.dumps(body)
        c.request(method, path, body=body, headers=h)
        r = c.getresponse()
        data = r.read()
        c.close()
        try:
            data = json.loads(data)
        except ValueError:
            data = data.decode("utf-8", "replace")
        return r.status, data, dict(r.getheaders())

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        return self.proc.returncode
