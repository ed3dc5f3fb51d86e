"""Where the browser tests find Chromium, how they start it, and what they say when they cannot.

Looked for in this order: ``WHEELMAINT_CHROMIUM`` (a path, for an unusual install), the usual
system paths (Debian's and Ubuntu's package, Google Chrome), then Playwright's own download
(``python -m playwright install chromium``). Run as root (a container, CI), Chromium refuses to start
without ``--no-sandbox``; it is passed then and only then.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

SYSTEM_PATHS = (
    "/usr/bin/chromium",
    "/usr/bin/chromium-browser",
    "/usr/bin/google-chrome",
    "/usr/bin/google-chrome-stable",
    "/snap/bin/chromium",
)
BASE_ARGS = (
    "--headless",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
)


def _is_root() -> bool:
    return hasattr(os, "geteuid") and os.geteuid() == 0


def launch_args() -> list[str]:
    """Chromium's command-line flags: headless and quiet, plus ``--no-sandbox`` when run as root."""
    return [*BASE_ARGS, *(["--no-sandbox"] if _is_root() else [])]


def playwright_chromium() -> str | None:
    """The Chromium that ``python -m playwright install chromium`` downloaded, if it did."""
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        return None
    try:
        with sync_playwright() as p:
            path = p.chromium.executable_path
    except Exception:  # noqa: BLE001 - no driver, or no browser downloaded: simply not there
        return None
    return path if path and Path(path).is_file() else None


def find_chromium() -> str | None:
    """The first Chromium found (see the module docstring), or None."""
    override = os.environ.get("WHEELMAINT_CHROMIUM")
    if override:
        return override if Path(override).is_file() else None
    for path in SYSTEM_PATHS:
        if Path(path).is_file() and os.access(path, os.X_OK):
            return path
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    return playwright_chromium()


def enable_command() -> str:
    """The one command that makes the browser tests run on this machine."""
    if _is_root() and shutil.which("apt-get"):
        return "apt-get install -y chromium"
    return "python -m playwright install chromium"


def skip_reason() -> str:
    """Why the browser tests are skipped, and the command that enables them."""
    override = os.environ.get("WHEELMAINT_CHROMIUM")
    if override:
        return f"WHEELMAINT_CHROMIUM={override} is not a file; unset it or point it at a Chromium"
    return f"no Chromium at {', '.join(SYSTEM_PATHS[:3])} or Playwright's own; `{enable_command()}` enables these tests"
