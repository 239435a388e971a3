"""`make report` on the session's smoke build, driven in a real browser: headless Chromium
(Debian's chromium and chromium-driver, through selenium) opens the Snakemake report, goes to
every category, subcategory and result, and checks there that each table's rows and each
figure's image are rendered - not merely present in the HTML - saving a screenshot per page."""

from __future__ import annotations

import csv
import shutil
import time
from pathlib import Path

import pytest
from conftest import Workflow

from arcbench.report.sections import PAGES

webdriver = pytest.importorskip("selenium.webdriver")
from selenium.webdriver.chrome.service import Service  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402

CHROMIUM, DRIVER = shutil.which("chromium"), shutil.which("chromedriver")
FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--window-size=1400,1000")  # fmt: skip


@pytest.fixture
def browser(tmp_path: Path):
    if not (CHROMIUM and DRIVER):
        pytest.fail("chromium and chromedriver are needed (make test installs them: sysdeps-test)")
    options = webdriver.ChromeOptions()
    for flag in (*FLAGS, f"--user-data-dir={tmp_path / 'profile'}"):
        options.add_argument(flag)
    options.binary_location = CHROMIUM
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    yield driver
    driver.quit()


def _open(driver, report: Path, *links: str) -> None:
    """The report from its start page, then each named menu link in turn."""
    driver.get(report.as_uri())
    for text in links:
        WebDriverWait(driver, 20).until(lambda d, t=text: d.find_elements(By.LINK_TEXT, t))
        driver.find_element(By.LINK_TEXT, text).click()


def _rendered(driver, kind: str, source: Path) -> None:
    """Inside the result's frame: the table's rows (as many as the CSV) or the figure's pixels."""
    frame = WebDriverWait(driver, 20).until(lambda d: d.find_element(By.TAG_NAME, "iframe"))
    driver.switch_to.frame(frame)
    try:
        WebDriverWait(driver, 20).until(lambda d: d.find_elements(By.ID, "lineage"))
        assert "<- rule" in driver.find_element(By.CSS_SELECTOR, "pre.lineage").text
        if kind == "table":
            rows = driver.find_elements(By.CSS_SELECTOR, "table.arc tbody tr")
            with source.open() as f:
                assert len(rows) == sum(1 for _ in csv.reader(f)) - 1 > 0
            assert rows[0].is_displayed() and rows[0].size["height"] > 0
        elif kind == "text":  # the summary: one table per paper item, every data row shown
            lines = source.read_text().splitlines()
            tables = sum(a.startswith("|---") for a in lines)
            rows = driver.find_elements(By.CSS_SELECTOR, "div.summary table.arc tbody tr")
            assert len(driver.find_elements(By.CSS_SELECTOR, "div.summary table.arc")) == tables > 0
            assert len(rows) == sum(a.startswith("|") for a in lines) - 2 * tables
            assert rows[0].is_displayed() and rows[0].size["height"] > 0
        else:
            img = driver.find_element(By.CSS_SELECTOR, "img.figure")
            assert img.get_property("naturalWidth") > 0 and img.size["width"] > 0
    finally:
        driver.switch_to.default_content()


def test_every_result_of_the_report_renders_in_a_browser(smoke: Workflow, browser) -> None:
    report = smoke.workdir / "results" / "report.html"
    smoke.snakemake("report_pages")
    smoke.snakemake("--report", str(report), "report_pages")
    shots = smoke.workdir / "report_screenshots"
    shots.mkdir(exist_ok=True)
    built = {p for p in PAGES if (smoke.workdir / f"results/report/pages/{p.page}.html").is_file()}
    seen = set()
    for section in sorted({p.section for p in built}):
        for subsection in sorted({p.subsection for p in built if p.section == section}):
            expected = sorted((p for p in built if p.subsection == subsection and p.section == section),
                              key=lambda p: p.title)  # fmt: skip
            _open(browser, report, section, subsection)
            listed = [r.text for r in browser.find_elements(By.CSS_SELECTOR, "tbody tr")]
            assert listed == [p.title for p in expected], (subsection, listed)
            for i, page in enumerate(expected):
                _open(browser, report, section, subsection)
                browser.find_elements(By.CSS_SELECTOR, 'a[iconname="eye"]')[i].click()
                time.sleep(0.3)
                source = (
                    smoke.workdir
                    / {
                        "table": f"results/tables/{page.name}.csv",
                        "figure": f"results/figures/{page.name}.png",
                        "text": "results/summary.md",
                    }[page.kind]
                )
                _rendered(browser, page.kind, source)
                browser.save_screenshot(str(shots / f"{page.page}.png"))
                seen.add(page)
    assert seen == built and len(built) >= 20
    print(f"screenshots: {shots}")
