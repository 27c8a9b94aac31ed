"""A meshcat server bound to 127.0.0.1 only, started and stopped by the viewer.

meshcat 0.3.2's server binds its ZeroMQ socket to 127.0.0.1 but its web port to every
interface (tornado's ``listen(port)`` without an address: 0.0.0.0 and [::]). This module
runs the same server with the web port on the loopback interface, as a child process
(``python -m planner.view.meshcat_server``), and :class:`LocalServer` owns that process: it is
terminated on exit, Ctrl-C included (meshcat's own ``close()`` raises in 0.3.2).
"""

from __future__ import annotations

import re
import subprocess
import sys
import time

LOOPBACK = "127.0.0.1"
_URL = re.compile(r"(zmq_url|web_url)=(\S+)")


def main() -> None:  # pragma: no cover - runs in the child process
    try:
        import tornado.web
        from meshcat.servers import zmqserver
    except ImportError as exc:
        raise SystemExit(f"the viewer needs meshcat: pip install meshcat ({exc})") from None
    listen = tornado.web.Application.listen

    def loopback_listen(self, port, address=LOOPBACK, **kwargs):
        return listen(self, port, address=LOOPBACK, **kwargs)

    tornado.web.Application.listen = loopback_listen
    bridge = zmqserver.ZMQWebSocketBridge(host=LOOPBACK)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass


class LocalServer:
    """``with LocalServer() as server:`` a running server; ``server.visualizer()`` connects.

    Attributes: ``zmq_url``, ``web_url`` (both on 127.0.0.1), ``process``.
    """

    def __init__(self, timeout: float = 20.0) -> None:
        self.timeout = timeout
        self.process: subprocess.Popen | None = None
        self.zmq_url = self.web_url = ""

    def __enter__(self) -> LocalServer:
        self.process = subprocess.Popen(
            [sys.executable, "-u", "-m", "planner.view.meshcat_server"],
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            start_new_session=True,  # Ctrl-C in the terminal reaches us, not the server
        )
        urls: dict[str, str] = {}
        deadline = time.monotonic() + self.timeout
        while len(urls) < 2:
            line = self.process.stdout.readline().decode()
            if not line:
                self.close()
                raise RuntimeError("the meshcat server exited before printing its URLs")
            match = _URL.search(line)
            if match:
                urls[match.group(1)] = match.group(2)
            if time.monotonic() > deadline:
                self.close()
                raise RuntimeError("the meshcat server did not start in time")
        self.zmq_url, self.web_url = urls["zmq_url"], urls["web_url"]
        return self

    def visualizer(self, quiet: bool = False):
        """A ``meshcat.Visualizer`` on this server (``quiet``: without meshcat's URL banner)."""
        import contextlib
        import io

        import meshcat

        with contextlib.redirect_stdout(io.StringIO()) if quiet else contextlib.nullcontext():
            return meshcat.Visualizer(zmq_url=self.zmq_url)

    def close(self) -> None:
        if self.process is not None and self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        if self.process is not None and self.process.stdout:
            self.process.stdout.close()

    def __exit__(self, *exc) -> None:
        self.close()


if __name__ == "__main__":  # pragma: no cover
    main()
