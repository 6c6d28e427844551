"""``report.html``: every run folder gets one, and it loads in a real headless browser
(Debian's chromium driven by playwright) without console errors, showing the table."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from test_cli import PICK, cli

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# The flags a closed network needs: no background connections, no first-run or sync traffic.
CHROMIUM_ARGS = [
    *("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run"),
    *("--disable-background-networking", "--disable-component-update", "--disable-sync"),
]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("report") / "run"
    proc = cli("run", PICK, "--learner", "waypoint-replay", "--trials", "2", "--seed", "4",
               "--out", str(out))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert f"report: {out / 'report.html'}" in proc.stdout
    return out


def test_the_report_holds_the_table_failures_with_links_and_the_figures(run_dir, tmp_path):
    from lfd_bench.harness.report import write_report

    figure = tmp_path / "elsewhere" / "paths.png"
    figure.parent.mkdir()
    figure.write_bytes(b"\x89PNG\r\n\x1a\n")
    page = write_report(run_dir, media=[figure]).read_text()
    records = [json.loads(x) for x in (run_dir / "trials.jsonl").read_text().splitlines()]
    assert "<table id='results'>" in page and PICK in page and "waypoint-replay" in page
    assert "elsewhere/paths.png" in page
    for r in records:
        anchor = f"trial-{PICK.replace('/', '_')}-waypoint-replay-{r['trial']}"
        assert f"id='{anchor}'" in page
        if not r["success"]:
            assert f"href='#{anchor}'" in page and r["failure"].split(":")[0] in page
    assert "http://" not in page and "https://" not in page, "the page must be self-contained"


@pytest.mark.skipif(
    CHROMIUM is None, reason="Debian's chromium is not installed (.ci/run installs it)"
)
def test_the_report_loads_in_a_headless_browser_without_console_errors(run_dir):
    sync_api = pytest.importorskip("playwright.sync_api")
    errors: list[str] = []
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page()
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto((run_dir / "report.html").as_uri())
            table = page.locator("table#results")
            assert table.is_visible()
            assert PICK in table.inner_text()
            assert page.locator("table#trials tr").count() == 3  # header + 2 trials
        finally:
            browser.close()
    assert errors == []
