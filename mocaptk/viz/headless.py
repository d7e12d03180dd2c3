"""The Rerun viewer without a screen: open an .rrd in a headless viewer bound to
loopback, wait for it to load, then take a screenshot and read the viewer's state.

Needs a Vulkan driver (a GPU's, or Mesa's software one: Debian ``mesa-vulkan-drivers``).
The real viewer binary is started (not the ``rerun`` Python wrapper, whose death would
leave the viewer running), in its own session, and stopped by its pid.
"""

from __future__ import annotations

import glob
import os
import signal
import socket
import subprocess
import time
from pathlib import Path


def unavailable() -> str | None:
    """Why the headless viewer cannot run here, or None when it can."""
    if not glob.glob("/usr/share/vulkan/icd.d/*.json"):
        return "no Vulkan driver (install mesa-vulkan-drivers for the headless renderer)"
    if not viewer_binary().exists():
        return "the rerun viewer binary is not installed"
    return None


def viewer_binary() -> Path:
    """The viewer executable shipped in rerun-sdk's ``rerun_cli`` package."""
    import rerun_cli

    return Path(rerun_cli.__file__).with_name("rerun")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def screenshot(rrd: str | Path, png: str | Path, *, size=(1600, 900), timeline="frame",
               at: int | None = None, settle: float = 8.0) -> dict:
    """Render ``rrd`` with its blueprint and save ``png``; returns the viewer's state
    summary: views shown and visualiser errors."""
    from rerun.experimental import ViewerClient

    port = _free_port()
    env = dict(os.environ, RERUN_ANALYTICS="0")
    proc = subprocess.Popen([str(viewer_binary()), "--headless", "--bind", "127.0.0.1",
                             "--port", str(port), "--window-size", f"{size[0]}x{size[1]}",
                             str(rrd)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            env=env, start_new_session=True)
    try:
        client = None
        deadline = time.monotonic() + 60
        while client is None:
            try:
                client = ViewerClient(f"rerun+http://127.0.0.1:{port}/proxy")
                client.get_state()
            except Exception:  # noqa: BLE001 - not listening yet
                client = None
                if time.monotonic() > deadline or proc.poll() is not None:
                    raise RuntimeError("the headless viewer did not start: "
                                       + (proc.stderr.read().decode()[-500:] if proc.stderr
                                          else "")) from None
                time.sleep(0.5)
        time.sleep(settle)  # let it load the whole file
        if at is not None:
            client.set_time(timeline, sequence=at, play_state="paused")
            time.sleep(2.0)
        client.save_screenshot(str(png))
        state = client.get_state()
        return {"state": state}
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
