"""Headless Chromium driven over the DevTools protocol on a pipe (``--remote-debugging-pipe``:
the browser reads JSON commands, each ended by a NUL byte, from fd 3 and writes replies and
events to fd 4), so tests and benchmarks can set a viewport, load a page, click and read the
layout without a websocket library or a network port. Used by tests/harness/test_browser.py
and tests/benchmarks/bench_report_index.py.
"""
from __future__ import annotations

import fcntl
import json
import os
import select
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run",
         "--disable-default-apps", "--mute-audio"]


def _high(*fds: int) -> tuple[int, ...]:
    """The same pipe ends moved to fds >= 10 (non-inheritable), so that the child's dup2 onto 3
    and 4 never meets an end that already sits there."""
    out = tuple(fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 10) for fd in fds)
    for fd in fds:
        os.close(fd)
    return out


class BrowserError(RuntimeError):
    """Chromium failed to start, died, or answered a command with an error."""


class Chromium:
    """One headless browser and one page (tab) in it: ``with Chromium() as b: b.load(url)``."""

    def __init__(self, width: int = 1366, height: int = 768, timeout: float = 120.0):
        if not Path(CHROMIUM).exists():
            raise BrowserError(f"{CHROMIUM} not found: install Debian's chromium (see .ci/run)")
        self.timeout = timeout
        self.profile = Path(tempfile.mkdtemp(prefix="cdp-profile-"))
        to_browser_r, self._to_browser = _high(*os.pipe())
        self._from_browser, from_browser_w = _high(*os.pipe())

        def fds():  # the child's fd 3 reads commands, fd 4 writes replies (Python's own fds are non-inheritable)
            os.dup2(to_browser_r, 3)
            os.dup2(from_browser_w, 4)

        self.proc = subprocess.Popen(
            [CHROMIUM, *FLAGS, "--remote-debugging-pipe", f"--user-data-dir={self.profile}",
             f"--window-size={width},{height}", "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
            preexec_fn=fds, close_fds=False)     # fds 3 and 4 (dup2'ed) are the only inheritable ones
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._buffer = b""
        self._next_id = 0
        self.events: list[dict] = []
        try:
            target = self.call("Target.createTarget", url="about:blank")["targetId"]
            self.session = self.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
            self.send("Page.enable")
            self.send("Runtime.enable")
            self.viewport(width, height)
        except BaseException:
            self.close()
            raise

    # ------------------------------------------------------------------ protocol
    def _read_message(self, deadline: float) -> dict:
        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self._from_browser], [], [], left)[0]:
                raise BrowserError("no answer from Chromium in time")
            chunk = os.read(self._from_browser, 1 << 20)
            if not chunk:
                err = self.proc.stderr.read().decode(errors="replace")[-2000:] if self.proc.stderr else ""
                raise BrowserError(f"Chromium closed the pipe (exit {self.proc.poll()}): {err}")
            self._buffer += chunk
        raw, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(raw)

    def call(self, method: str, session: str | None = None, **params) -> dict:
        """Send one command and wait for its reply (events seen meanwhile are kept)."""
        self._next_id += 1
        msg = {"id": self._next_id, "method": method, "params": params}
        if session:
            msg["sessionId"] = session
        os.write(self._to_browser, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + self.timeout
        while True:
            reply = self._read_message(deadline)
            if reply.get("id") == self._next_id:
                if "error" in reply:
                    raise BrowserError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            if reply.get("method", "").startswith("Page."):   # the events wait_event may ask for
                self.events.append(reply)

    def send(self, method: str, **params) -> dict:
        """A command to the page's session."""
        return self.call(method, session=self.session, **params)

    def wait_event(self, method: str, timeout: float | None = None) -> dict:
        deadline = time.monotonic() + (timeout or self.timeout)
        for k, ev in enumerate(self.events):
            if ev["method"] == method and ev.get("sessionId") == self.session:
                return self.events.pop(k)
        while True:        # each new message is looked at once (a page may send thousands)
            ev = self._read_message(deadline)
            if ev.get("method") == method and ev.get("sessionId") == self.session:
                return ev
            if ev.get("method", "").startswith("Page."):
                self.events.append(ev)

    # ------------------------------------------------------------------ page
    def viewport(self, width: int, height: int) -> None:
        self.send("Emulation.setDeviceMetricsOverride", width=width, height=height,
                  deviceScaleFactor=1, mobile=False)

    def scripts(self, enabled: bool) -> None:
        """Turn the page's own JavaScript on or off (for the no-JavaScript checks)."""
        self.send("Emulation.setScriptExecutionDisabled", value=not enabled)

    def load(self, url: str) -> float:
        """Navigate and wait for the load event; returns the wall seconds it took."""
        self.events = [e for e in self.events if e["method"] != "Page.loadEventFired"]
        t0 = time.perf_counter()
        nav = self.send("Page.navigate", url=url)
        if nav.get("errorText"):
            raise BrowserError(f"{url}: {nav['errorText']}")
        if not nav.get("loaderId"):
            raise BrowserError(f"{url}: only the fragment changed (no new document is loaded); "
                               f"load another page first")
        self.wait_event("Page.loadEventFired")
        return time.perf_counter() - t0

    def js(self, expression: str):
        """The value of a JavaScript expression in the page (promises are awaited)."""
        res = self.send("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in res:
            raise BrowserError(f"{expression[:80]}: {res['exceptionDetails'].get('exception', res['exceptionDetails'])}")
        return res["result"].get("value")

    def click(self, x: float, y: float) -> None:
        """A real left click at viewport coordinates (what a user's mouse does)."""
        for kind in ("mousePressed", "mouseReleased"):
            self.send("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left", clickCount=1)

    def settle(self, seconds: float = 0.3) -> None:
        """Let the page run (lazy images load, layout settles) for a moment."""
        time.sleep(seconds)
        self.js("document.documentElement.getBoundingClientRect().width")   # forces a layout

    def until(self, expression: str, timeout: float = 30.0):
        """Poll a JavaScript expression until it is truthy (lazy images load at their own
        pace on a busy machine); returns its value, or raises after ``timeout`` seconds."""
        deadline = time.monotonic() + timeout
        while True:
            value = self.js(expression)
            if value or time.monotonic() > deadline:
                if not value:
                    raise BrowserError(f"still false after {timeout} s: {expression[:120]}")
                return value
            time.sleep(0.1)

    def screenshot(self, path: Path) -> None:
        import base64
        data = self.send("Page.captureScreenshot", format="png")["data"]
        Path(path).write_bytes(base64.b64decode(data))

    def close(self) -> None:
        try:
            if self.proc.poll() is None:
                try:
                    self.call("Browser.close")
                except (BrowserError, OSError):
                    pass
                try:
                    self.proc.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
                    self.proc.wait()
        finally:
            for fd in (self._to_browser, self._from_browser):
                try:
                    os.close(fd)
                except OSError:
                    pass
            shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
