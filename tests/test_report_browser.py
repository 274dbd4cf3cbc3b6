"""The report page and the documentation's index in a real browser: headless Chromium
through chromedriver (selenium).

Report: every image loads (naturalWidth > 0), every local link and anchor resolves, the
console shows no errors, and a screenshot is saved (the page of the synthetic results
folder of ``synthetic_results``).  Docs index (built by Sphinx here): loads without
console errors with name resolution cut off, its maths is typeset by the bundled
MathJax (output elements with glyphs, no LaTeX left as text, every script, style sheet
and image a local file), and its table of contents links every guide page, all of which exist.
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


def chromium(extra_flags: tuple[str, ...] = ()):
    """A headless Chromium driver with a fresh profile (a generator: quits at the end)."""
    if CHROMIUM is None or DRIVER is None:
        pytest.fail("headless Chromium not installed: `bash scripts/test.sh --stage browser` "
                    "installs it (scripts/setup-browser.sh, apt-get as root)")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="chromium-profile-")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in (*FLAGS, *extra_flags):
        options.add_argument(flag)
    options.add_argument(f"--user-data-dir={profile}")
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    try:
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


@pytest.fixture()
def browser():
    yield from chromium()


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


# -- the documentation's index page ---------------------------------------------------------
ROOT = Path(__file__).resolve().parents[1]
#: Chromium resolves no host name: the docs must show everything from their own folder.
OFFLINE = ("--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE localhost",)


@pytest.fixture(scope="module")
def built_docs(tmp_path_factory):
    """The HTML of docs/ (Sphinx, warnings as errors), as scripts/build-docs.sh makes it."""
    import subprocess
    import sys

    out = tmp_path_factory.mktemp("docs") / "html"
    done = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b",
                           "html", str(ROOT / "docs"), str(out)], capture_output=True,
                          text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]
    return out


@pytest.fixture()
def offline_browser():
    """The browser with name resolution cut off."""
    yield from chromium(OFFLINE)


def test_docs_index_renders_its_maths_offline_and_links_every_guide(offline_browser,
                                                                      built_docs):
    from selenium.webdriver.support.ui import WebDriverWait

    driver = offline_browser
    page = built_docs / "index.html"
    driver.get(page.as_uri())
    assert "floquet-breathers" in driver.title
    # MathJax typesets after the page loads: wait until its output elements are there
    WebDriverWait(driver, 120).until(lambda d: d.execute_script(
        "return document.querySelectorAll('mjx-container').length > 0 && "
        "!!(window.MathJax && MathJax.startup && MathJax.startup.promise);"))
    driver.execute_async_script("MathJax.startup.promise.then(arguments[0]);")
    maths = driver.execute_script(
        "return Array.from(document.querySelectorAll('mjx-container')).map("
        "m => [m.getBoundingClientRect().width, m.querySelectorAll('mjx-c').length]);")
    assert maths and all(width > 50 and glyphs > 20 for width, glyphs in maths), maths
    raw = driver.execute_script("return document.body.innerText;")
    assert "\\ddot u_n" not in raw and "\\frac" not in raw  # no LaTeX left as text
    # every script, style sheet and image comes from the build folder
    resources = driver.execute_script(
        "return Array.from(document.querySelectorAll('script[src], link[href], img[src]'))"
        ".map(e => e.src || e.href);")
    assert any("mathjax" in r for r in resources), resources
    assert all(r.startswith("file://") for r in resources), resources
    links = driver.execute_script(
        "return Array.from(document.querySelectorAll('.toctree-wrapper a[href]'))"
        ".map(a => a.href);")
    targets = {Path(unquote(urlparse(h).path)) for h in links}
    guides = sorted(p.stem for p in (built_docs / "guide").glob("*.html"))
    assert guides and {built_docs / "guide" / f"{g}.html" for g in guides} <= targets
    missing = [str(t) for t in targets if not t.exists()]
    assert not missing, f"broken links of the index: {missing}"
    errors = [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, f"console errors: {errors}"
    # a guide page opened from the index loads its own maths too
    driver.get((built_docs / "conventions.html").as_uri())
    WebDriverWait(driver, 120).until(lambda d: d.execute_script(
        "return document.querySelectorAll('mjx-container').length > 0;"))
    assert not [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]
