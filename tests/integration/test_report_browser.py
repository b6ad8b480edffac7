"""The HTML report read in a real Chromium at a laptop's window size (1366x768): its first
page's title and the Claims page's first row can be scrolled to and seen, and every category
of the menu opens an item. Marker browser: `make test-browser` installs Debian's chromium and
runs these (CI does)."""

import shutil

import pytest
import yaml

from analysis.paths import REPO
from analysis.report import HEADLINE
from tests import browser
from tests.helpers import snakemake
from tests.integration.pipeline_run import TINY, workspace

pytestmark = [pytest.mark.browser, pytest.mark.pipeline, pytest.mark.lammps, pytest.mark.slow]

PAPER = "uniform_steel_solitary"  # a paper scene, so that the claims table has a row
BENCHMARK_CHAIN = "double_container_precompressed_solitary"  # benchmarks/scale.py's chain


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """A pipeline run on the tiny scene and one paper scene (the accuracy study on the tiny
    one only), and its HTML report."""
    work = workspace(tmp_path_factory.mktemp("browser"), {"scenes": ["tiny", PAPER],
                                                          "cost_sizes": [32]}, {"tiny": TINY})
    shutil.copy(REPO / f"inputs/scenes/{PAPER}.yaml", work / "inputs/scenes")
    chain = yaml.safe_load((REPO / f"inputs/scenes/{BENCHMARK_CHAIN}.yaml").read_text())
    chain["run"]["duration"] = 2.0e-4  # the benchmark runs it; 0.2 ms is enough for it
    (work / f"inputs/scenes/{BENCHMARK_CHAIN}.yaml").write_text(yaml.safe_dump(chain))
    study = yaml.safe_load((work / "inputs/studies/accuracy.yaml").read_text())
    (work / "inputs/studies/accuracy.yaml").write_text(yaml.safe_dump({**study,
                                                                        "scenes": ["tiny"]}))
    env = {"PYTHONPATH": str(work)}
    run = snakemake("--cores", "2", cwd=work, env=env)
    assert run.returncode == 0, run.stderr[-3000:]
    made = snakemake("--report", "report.html", cwd=work, env=env)
    assert made.returncode == 0, made.stderr[-3000:]
    return work / "report.html", (work / "results/report.rst").read_text().splitlines()[0]


@pytest.fixture
def page(report):
    from playwright.sync_api import sync_playwright
    with sync_playwright() as playwright:
        chromium, opened = browser.open_report(playwright, report[0])
        yield opened
        chromium.close()


def test_the_first_page_title_is_on_screen_at_a_laptops_size(page, report):
    title = page.get_by_text(report[1], exact=True).first
    title.scroll_into_view_if_needed()
    assert browser.on_screen(title.bounding_box()), title.bounding_box()


def test_the_first_page_fits_a_laptops_window_with_the_whole_headline(page, report):
    """This run evaluates fewer of the headline's claims (analysis.report.HEADLINE) than the
    full pipeline: the page must fit with all of them, each missing row as tall as the
    tallest row shown. The app centres a page shorter than the window (this one's title is
    ~125 px down) and a longer one overflows above the window's top, so what must fit is
    the page's height, from the title's top to the end of its last paragraph."""
    title = page.get_by_text(report[1], exact=True).first.bounding_box()
    end = page.get_by_text("is the whole report in one file").first.bounding_box()
    rows = [r.bounding_box() for r in page.locator("table tbody tr").all()]
    assert rows, "no headline rows on the first page"
    added = (len(HEADLINE) - len(rows)) * max(r["height"] for r in rows)
    height = end["y"] + end["height"] - title["y"] + added
    assert height <= browser.LAPTOP["height"], (title, end, added)


def test_the_claims_tables_first_row_is_on_screen_after_scrolling_to_it(page):
    browser.open_category(page, "Claims")
    frame, holder = browser.shown_content(page)
    assert frame is not None and browser.on_screen(holder.bounding_box())
    row = frame.locator("tbody tr").first
    row.scroll_into_view_if_needed()
    assert "Wall force of the uniform steel chain" in row.inner_text()
    assert browser.on_screen(row.bounding_box()), row.bounding_box()


def test_every_category_opens_an_item(page):
    names = browser.categories(page)
    # the tables' pages and the figures: what this run makes
    assert {"Claims", "Cross-code check", "Accuracy", "Provenance", "Scenes"} <= set(names), names
    for name in names:
        browser.go_home(page)
        item = browser.open_category(page, name)
        frame, holder = browser.shown_content(page)
        assert holder is not None, (name, item)
        box = holder.bounding_box()
        assert box and box["width"] > 200 and box["height"] > 100, (name, item, box)
        if frame is not None:  # a section's page: its text is there
            assert len(frame.locator("body").inner_text()) > 50, (name, item)
