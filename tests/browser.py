"""One headless Chromium for the book checks, driven over its DevTools pipe.

Starting Chromium costs ~1.3 s of a 2-core machine, about what it then takes
to render one of the book's pages; the checks read every page twice (a
screenshot, and a measurement of its tables, equations and glued numbers).
:class:`Browser` starts Chromium once with ``--remote-debugging-pipe`` and
opens page after page in it: the DevTools protocol's JSON messages, each
ended by a NUL byte, are written to the browser's file descriptor 3 and read
from its descriptor 4 (no network port, no extra package). Every call waits
at most ``timeout`` seconds and raises with the browser's own error.
"""

from __future__ import annotations

import base64
import fcntl
import json
import os
import select
import subprocess
import tempfile
import time

__all__ = ["Browser"]

#: Chromium's switches for a quiet, offline, headless run (as the book's screenshots were always taken).
SWITCHES = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--hide-scrollbars",
)


def _above_9(fd: int) -> int:
    """``fd`` moved to the lowest free descriptor above 9."""
    moved = fcntl.fcntl(fd, fcntl.F_DUPFD, 10)
    os.close(fd)
    return moved


class Browser:
    """A headless Chromium that opens pages one after another.

    Parameters
    ----------
    executable : str
        The Chromium binary.
    timeout : float
        Seconds any one call (a navigation, a script, a screenshot) may take.
    """

    def __init__(self, executable: str, timeout: float = 120.0):
        self.timeout = timeout
        self._profile = tempfile.TemporaryDirectory()
        self._log = tempfile.TemporaryFile()  # the browser's stderr (a pipe nobody reads could fill and block it)
        to_browser, self._commands = os.pipe()
        self._replies, from_browser = os.pipe()
        # above 9, so that the shell's redirections to 3 and 4 cannot overwrite one end with the other
        to_browser, from_browser = _above_9(to_browser), _above_9(from_browser)
        # the browser reads commands on descriptor 3 and writes replies on 4: bash puts our pipe ends there
        # (dash, Debian's sh, takes no descriptor above 9 in a redirection)
        self._process = subprocess.Popen(
            ["bash", "-c", f'exec "$@" 3<&{to_browser} 4>&{from_browser}', "bash", executable, *SWITCHES,
             f"--user-data-dir={self._profile.name}", "--remote-debugging-pipe", "about:blank"],
            pass_fds=(to_browser, from_browser), stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
            stderr=self._log)
        os.close(to_browser)
        os.close(from_browser)
        self._buffer = b""
        self._last_id = 0
        self._events: list[dict] = []

    # -- the protocol ----------------------------------------------------------------------------

    def _receive(self, deadline: float) -> dict:
        while b"\0" not in self._buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError(f"Chromium did not answer within {self.timeout} s")
            if select.select([self._replies], [], [], left)[0]:
                chunk = os.read(self._replies, 1 << 20)
                if not chunk:
                    self._process.wait(timeout=10)
                    self._log.seek(0)
                    raise RuntimeError(f"Chromium exited ({self._process.returncode}): "
                                       f"{self._log.read().decode(errors='replace')[-2000:]}")
                self._buffer += chunk
        message, _, self._buffer = self._buffer.partition(b"\0")
        return json.loads(message)

    def call(self, method: str, params: dict | None = None, session: str | None = None) -> dict:
        """Send one DevTools command and return its result (events that arrive meanwhile are kept)."""
        self._last_id += 1
        message = {"id": self._last_id, "method": method, "params": params or {}}
        if session is not None:
            message["sessionId"] = session
        data = json.dumps(message).encode() + b"\0"
        while data:
            data = data[os.write(self._commands, data):]
        deadline = time.monotonic() + self.timeout
        while True:
            reply = self._receive(deadline)
            if reply.get("id") == self._last_id:
                if "error" in reply:
                    raise RuntimeError(f"Chromium refused {method}: {reply['error']}")
                return reply.get("result", {})
            self._events.append(reply)

    def _wait_for(self, event: str, session: str) -> dict:
        deadline = time.monotonic() + self.timeout
        while True:
            for k, message in enumerate(self._events):
                if message.get("method") == event and message.get("sessionId") == session:
                    return self._events.pop(k)
            self._events.append(self._receive(deadline))

    # -- pages ---------------------------------------------------------------------------------

    def open(self, url: str, width: int, height: int) -> "Page":
        """A new tab of ``width`` x ``height`` CSS pixels showing ``url``, once its load event has fired.

        One tab at a time: a tab in the background of the browser's window draws no frame to capture.
        """
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        self.call("Page.enable", session=session)
        self.call("Emulation.setDeviceMetricsOverride",
                  {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False}, session)
        self.call("Page.navigate", {"url": url}, session)
        self._wait_for("Page.loadEventFired", session)
        self._events = [e for e in self._events if e.get("sessionId") != session]
        return Page(self, target, session)

    def close(self) -> None:
        """End the browser (and remove its profile)."""
        try:
            if self._process.poll() is None:
                self.call("Browser.close")
                self._process.wait(timeout=30)
        except (OSError, RuntimeError, TimeoutError, subprocess.TimeoutExpired):
            self._process.kill()
            self._process.wait()
        finally:
            os.close(self._commands)
            os.close(self._replies)
            self._log.close()
            self._profile.cleanup()


class Page:
    """One open tab of a :class:`Browser`."""

    def __init__(self, browser: Browser, target: str, session: str):
        self._browser, self._target, self._session = browser, target, session

    def evaluate(self, expression: str):
        """The value of a JavaScript expression (a promise is awaited); a thrown error raises RuntimeError."""
        result = self._browser.call("Runtime.evaluate", {"expression": expression, "awaitPromise": True,
                                                         "returnByValue": True}, self._session)
        if "exceptionDetails" in result:
            raise RuntimeError(f"the page's script failed: {result['exceptionDetails']}")
        return result["result"].get("value")

    def screenshot(self) -> bytes:
        """PNG of the viewport."""
        return base64.b64decode(self._browser.call("Page.captureScreenshot", {"format": "png"}, self._session)["data"])

    def close(self) -> None:
        self._browser.call("Target.closeTarget", {"targetId": self._target})
