"""A real server and a real browser for the explorer's tests: start, drive, read, stop.

The server is ``rollerracer explore --port 0 --no-browser`` in a subprocess (the command a
user runs), the browser Debian's headless Chromium driven by Playwright with a new empty
profile. Both are stopped by the fixtures whatever the test does.
"""

from __future__ import annotations

import os
import queue
import re
import subprocess
import sys
import threading
from contextlib import contextmanager
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
]  # fmt: skip
SRC = str(Path(__file__).resolve().parents[2] / "src")
URL_LINE = re.compile(r"serving (http://127\.0\.0\.1:\d+/)")
#: the one traceback that is not a server error: tornado reporting a message still being
#: written when the browser closed its websocket at the end of a test (seen once in a CI run)
CLIENT_GONE = re.compile(
    r"Task exception was never retrieved\nfuture: <Task finished name='[^']*' "
    r"coro=<WebSocketProtocol13\.write_message\b.*?\ntornado\.websocket\.WebSocketClosedError\n",
    re.DOTALL)


def cli_env() -> dict[str, str]:
    """The environment of a CLI subprocess: this checkout's sources first on the path."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (SRC, env.get("PYTHONPATH")) if p)
    return env


@contextmanager
def explorer_server(*args: str, timeout: float = 60.0):
    """Run ``rollerracer explore --port 0 --no-browser ARGS``; yield (process, url); stop it."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "rollerracer", "explore", "--port", "0", "--no-browser", *args],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=cli_env(),
    )  # fmt: skip
    lines: queue.Queue[str] = queue.Queue()
    log: list[str] = []

    def read() -> None:
        for line in proc.stdout:  # type: ignore[union-attr]
            log.append(line)
            lines.put(line)

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        while True:
            try:
                line = lines.get(timeout=timeout)
            except queue.Empty:
                raise AssertionError(f"no URL after {timeout} s: {''.join(log)}") from None
            match = URL_LINE.search(line)
            if match:
                break
        yield proc, match.group(1)
        assert proc.poll() is None, f"the server died: {''.join(log)}"
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=10)
        reader.join(timeout=5)
    assert "Traceback" not in CLIENT_GONE.sub("", "".join(log)), "".join(log)


@contextmanager
def chromium(profile: Path):
    """A headless Chromium (Debian's) with an empty profile in ``profile``; yield a page."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            str(profile), executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS,
            accept_downloads=True, viewport={"width": 1500, "height": 1300},
        )  # fmt: skip
        try:
            page = context.new_page()
            page.set_default_timeout(30_000)
            yield page
        finally:
            context.close()


# ----------------------------------------------------------------------------- reading
READ_SOURCE = """(name) => {
    const model = Bokeh.documents[0].get_model_by_name(name);
    const out = {};
    for (const [key, value] of Object.entries(model.data)) out[key] = Array.from(value);
    return out;
}"""


def source(page, name: str) -> dict[str, list]:
    """The data of the Bokeh ColumnDataSource called ``name`` as the browser holds it."""
    return page.evaluate(READ_SOURCE, name)


def open_page(page, url: str) -> None:
    """Load the explorer and wait until the first run is plotted."""
    page.goto(url)
    page.wait_for_function(
        """() => window.Bokeh && Bokeh.documents.length > 0
                 && Bokeh.documents[0].get_model_by_name('trajectory') !== null
                 && Bokeh.documents[0].get_model_by_name('trajectory').data.t.length > 0
                 && Bokeh.documents[0].get_model_by_name('summary').data.key.length > 0"""
    )


def wait_for_new_run(page, before: dict[str, list], column: str = "v1") -> dict[str, list]:
    """Wait until the plotted ``column`` differs from ``before``; return the new data."""
    page.wait_for_function(
        """([column, old]) => {
            const data = Bokeh.documents[0].get_model_by_name('trajectory').data[column];
            if (data === undefined || data.length !== old.length) return data !== undefined;
            for (let i = 0; i < data.length; i++) if (data[i] !== old[i]) return true;
            return false;
        }""",
        arg=[column, before[column]],
    )
    return source(page, "trajectory")


def wait_for_new_summary(page, before: dict[str, list]) -> dict[str, list]:
    """Wait until the summary table's values differ from ``before``; return the new rows.

    The summary follows the run in its own thread: right after a new run is plotted the
    table may still show the previous problem's summary.
    """
    page.wait_for_function(
        """(old) => {
            const data = Bokeh.documents[0].get_model_by_name('summary').data.value;
            return JSON.stringify(Array.from(data)) !== JSON.stringify(old);
        }""",
        arg=before["value"],
    )
    return source(page, "summary")


def table_rows(page) -> list[list[str]]:
    """The rows the summary table shows on screen, as the texts of their cells."""
    rows = page.locator(".slick-row")
    return [row.locator(".slick-cell").all_text_contents() for row in rows.all()]


def text(page, css: str) -> str:
    """The text of a Panel component (its content lives in a shadow root)."""
    return page.locator(css).first.evaluate(
        "el => (el.shadowRoot ? el.shadowRoot.textContent : el.textContent)"
    )


def type_value(page, name: str, value: str) -> None:
    """Type ``value`` into the number box of the input called ``name`` and commit it."""
    box = page.locator(f".rr-{name} input").first
    box.fill(value)
    box.press("Enter")
