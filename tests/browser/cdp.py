"""A tiny Chrome DevTools Protocol client over --remote-debugging-pipe.

Chromium reads commands from its fd 3 and writes replies and events to its
fd 4, one JSON message per NUL-terminated chunk: no WebSocket, no npm package,
only the standard library. Used by tests/browser/view_browser.py.
"""
import base64
import json
import os
import select
import shutil
import subprocess
import tempfile
import time

# The flags a closed network needs (without them Chromium stalls on its background services).
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-dev-shm-usage", "--hide-scrollbars", "--mute-audio", "--remote-debugging-pipe"]


class CdpError(RuntimeError):
    pass


class Browser:
    """Chromium started headless with a fresh profile; close() ends it and removes the profile."""

    def __init__(self, executable="/usr/bin/chromium", timeout=30.0):
        self.timeout = timeout
        self.profile = tempfile.mkdtemp(prefix="biped-view-chromium-")
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()

        def fds():  # in the child: its fd 3 reads our commands, its fd 4 writes its messages
            a, b = os.dup(to_child_r), os.dup(from_child_w)  # neither is 3 or 4 now
            os.dup2(a, 3)  # inheritable (dup2 clears close-on-exec)
            os.dup2(b, 4)

        self.proc = subprocess.Popen([executable, *FLAGS, f"--user-data-dir={self.profile}", "about:blank"],
                                     stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                     preexec_fn=fds, close_fds=False)
        os.close(to_child_r)
        os.close(from_child_w)
        self._buf = b""
        self._next_id = 0
        self.events = []  # every event received: (sessionId, method, params)

    def close(self):
        try:
            self.send("Browser.close", timeout=5)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        for fd in (self._to_child, self._from_child):
            try:
                os.close(fd)
            except OSError:
                pass
        shutil.rmtree(self.profile, ignore_errors=True)

    def _read_message(self, deadline):
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise CdpError("no reply from Chromium in time")
            ready, _, _ = select.select([self._from_child], [], [], left)
            if not ready:
                continue
            chunk = os.read(self._from_child, 1 << 20)
            if not chunk:
                err = self.proc.stderr.read().decode(errors="replace") if self.proc.poll() is not None else ""
                raise CdpError("Chromium closed its pipe" + (": " + err[-2000:] if err else ""))
            self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def send(self, method, params=None, session=None, timeout=None):
        """Sends one command and returns its result (events met on the way are kept in self.events)."""
        self._next_id += 1
        mid = self._next_id
        msg = {"id": mid, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._to_child, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + (timeout or self.timeout)
        while True:
            m = self._read_message(deadline)
            if m.get("id") == mid:
                if "error" in m:
                    raise CdpError(f"{method}: {m['error']}")
                return m.get("result", {})
            if "method" in m:
                self.events.append((m.get("sessionId"), m["method"], m.get("params", {})))

    def wait_event(self, method, session=None, timeout=None):
        """The first event `method` (already received or the next ones)."""
        deadline = time.monotonic() + (timeout or self.timeout)
        while True:
            for i, (s, name, params) in enumerate(self.events):
                if name == method and (session is None or s == session):
                    del self.events[i]
                    return params
            m = self._read_message(deadline)
            if "method" in m:
                self.events.append((m.get("sessionId"), m["method"], m.get("params", {})))

    def drain(self, seconds):
        """Receives events for a while (console messages arrive asynchronously)."""
        deadline = time.monotonic() + seconds
        try:
            while True:
                m = self._read_message(deadline)
                if "method" in m:
                    self.events.append((m.get("sessionId"), m["method"], m.get("params", {})))
        except CdpError:
            pass

    def new_page(self, width=1280, height=900):
        target = self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            self.send(f"{domain}.enable", session=session)
        self.send("Emulation.setDeviceMetricsOverride",
                  {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False}, session=session)
        return Page(self, session)


class Page:
    def __init__(self, browser, session):
        self.b = browser
        self.session = session

    def navigate(self, url, timeout=30):
        self.b.send("Page.navigate", {"url": url}, session=self.session)
        self.b.wait_event("Page.loadEventFired", session=self.session, timeout=timeout)

    def eval(self, expression, timeout=None):
        """The value of a JavaScript expression (awaited when it is a promise)."""
        r = self.b.send("Runtime.evaluate", {"expression": expression, "returnByValue": True, "awaitPromise": True},
                        session=self.session, timeout=timeout)
        if "exceptionDetails" in r:
            raise CdpError(f"{expression[:120]}: {r['exceptionDetails'].get('exception', {}).get('description', r['exceptionDetails'])}")
        return r["result"].get("value")

    def screenshot(self, full_page=True):
        """PNG bytes of the page (its whole height with full_page)."""
        params = {"format": "png"}
        if full_page:
            m = self.b.send("Page.getLayoutMetrics", session=self.session)
            size = m.get("cssContentSize") or m["contentSize"]
            params["clip"] = {"x": 0, "y": 0, "width": size["width"], "height": min(size["height"], 6000), "scale": 1}
            params["captureBeyondViewport"] = True
        return base64.b64decode(self.b.send("Page.captureScreenshot", params, session=self.session)["data"])

    def console_errors(self):
        """Console errors, uncaught exceptions and error log entries of this page so far."""
        self.b.drain(0.2)
        out = []
        for s, name, p in self.b.events:
            if s != self.session:
                continue
            if name == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console." + p["type"] + ": " + " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", [])))
            elif name == "Runtime.exceptionThrown":
                d = p.get("exceptionDetails", {})
                out.append("exception: " + str(d.get("exception", {}).get("description", d.get("text"))))
            elif name == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                out.append("log: " + p["entry"].get("text", ""))
        return out


# Counts the pixels of a PNG that differ from its top-left pixel, in the page itself
# (an <img> from a data: URL drawn on a canvas: no PNG decoder needed here).
_COUNT_JS = """(async () => {
  const img = new Image();
  img.src = "data:image/png;base64,%s";
  await img.decode();
  const c = document.createElement("canvas");
  c.width = img.naturalWidth; c.height = img.naturalHeight;
  const ctx = c.getContext("2d");
  ctx.drawImage(img, 0, 0);
  const d = ctx.getImageData(0, 0, c.width, c.height).data;
  let differ = 0;
  for (let i = 0; i < d.length; i += 4)
    if (Math.abs(d[i] - d[0]) + Math.abs(d[i + 1] - d[1]) + Math.abs(d[i + 2] - d[2]) > 24) differ++;
  return [c.width, c.height, differ / (d.length / 4)];
})()"""


def non_background(page, png):
    """(width, height, fraction of its pixels that are not the background colour) of a screenshot."""
    return page.eval(_COUNT_JS % base64.b64encode(png).decode())
