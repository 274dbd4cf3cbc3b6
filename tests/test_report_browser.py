"""The report page in a real browser: headless Chromium through chromedriver (selenium).

Checks that every image loads (naturalWidth > 0), that every local link and anchor
resolves, that the console shows no errors, and saves a screenshot (the page of the
synthetic results folder of ``synthetic_results``).
Skipped, with the way to install it, when Chromium or chromedriver is missing
(``bash scripts/setup-browser.sh`` as root, or ``apt-get install chromium
chromium-driver``); CI installs it.
"""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--window-size=1280,1600"]


@pytest.fixture()
def browser():
    if CHROMIUM is None or DRIVER is None:
        pytest.fail("headless Chromium not installed: `bash scripts/test.sh --stage browser` "
                    "installs it (scripts/setup-browser.sh, apt-get as root)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="chromium-profile-")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in FLAGS:
        options.add_argument(flag)
    options.add_argument(f"--user-data-dir={profile}")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    try:
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def test_report_page_loads_every_image_and_link(browser, synthetic_results, tmp_path):
    page = synthetic_results / "index.html"
    browser.get(page.as_uri())
    assert "Floquet breathers" in browser.title
    images = browser.execute_script(
        "return Array.from(document.images).map(i => [i.getAttribute('src'), i.complete, "
        "i.naturalWidth]);")
    # every figure with a data file and the claims summary
    assert len(images) == len(list(synthetic_results.glob("*.png")))
    broken = [src for src, complete, width in images if not (complete and width > 0)]
    assert not broken, f"images that did not load: {broken}"
    links = browser.execute_script(
        "return Array.from(document.querySelectorAll('a[href]')).map(a => a.href);")
    ids = set(browser.execute_script(
        "return Array.from(document.querySelectorAll('[id]')).map(e => e.id);"))
    missing = []
    for href in links:
        url = urlparse(href)
        assert url.scheme == "file", f"non-local link {href}"
        target = Path(unquote(url.path))
        if not target.exists():
            missing.append(href)
        if url.fragment and target == page and url.fragment not in ids:
            missing.append(href)
    assert not missing, f"broken local links: {missing}"
    errors = [entry for entry in browser.get_log("browser") if entry["level"] == "SEVERE"]
    assert not errors, f"console errors: {errors}"
    shot = tmp_path / "index.png"
    browser.save_screenshot(str(shot))
    assert shot.stat().st_size > 10_000
