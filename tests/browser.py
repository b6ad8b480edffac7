"""The HTML report read in a real Chromium at a laptop's window size (Debian's chromium,
driven by Playwright): the pieces tests/integration/test_report_browser.py puts together."""

import shutil
from pathlib import Path

LAPTOP = {"width": 1366, "height": 768}
# Chromium as root in a sandbox without a network: no sandbox, no GPU, no calls home.
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]
SETTLE_MS = 800  # the report's app redraws after a click: the checks wait this long
GENERAL = ("Workflow", "Statistics", "About")  # the menu's own entries, above the results


def chromium() -> str:
    found = shutil.which("chromium") or "/usr/bin/chromium"
    if not Path(found).exists():
        raise FileNotFoundError("no chromium: make test-browser installs Debian's chromium")
    return found


def on_screen(box: dict | None, viewport: dict = LAPTOP) -> bool:
    """Whether a bounding box (main-frame page coordinates) lies wholly in the window."""
    return (box is not None and box["width"] > 0 and box["height"] > 0 and box["x"] >= 0
            and box["y"] >= 0 and box["x"] + box["width"] <= viewport["width"]
            and box["y"] + box["height"] <= viewport["height"])


def open_report(playwright, report: Path):
    """A laptop-sized window on the report: (browser, page)."""
    browser = playwright.chromium.launch(executable_path=chromium(), args=ARGS)
    page = browser.new_page(viewport=LAPTOP)
    page.goto(Path(report).absolute().as_uri())
    page.locator(RESULTS).first.wait_for()
    page.wait_for_timeout(SETTLE_MS)
    return browser, page


# The menu's entries under its RESULTS heading (Snakemake 9's report: an li per entry).
RESULTS = "xpath=//li[normalize-space()='Results']/following-sibling::li//span"


def go_home(page) -> None:
    """Back to the first page (a fresh load: the app keeps no state between loads)."""
    page.goto(page.url.split("#")[0])
    page.locator(RESULTS).first.wait_for()
    page.wait_for_timeout(SETTLE_MS)


def categories(page) -> list[str]:
    """The result categories the report's menu lists."""
    return [t.strip() for t in page.locator(RESULTS).all_inner_texts()]


def open_category(page, name: str) -> str:
    """Open a category and show its first item (in its first subcategory, if it has them);
    return the item's name."""
    page.locator(RESULTS).filter(has_text=name).first.click()
    page.wait_for_timeout(SETTLE_MS)
    eyes = page.locator("a[iconname=eye]")
    if eyes.count() == 0:  # subcategories (a scene each): open the first
        page.locator("xpath=//li[a]//span").first.click()
        page.wait_for_timeout(SETTLE_MS)
        eyes = page.locator("a[iconname=eye]")
    item = eyes.first.locator("xpath=ancestor::tr[1]").inner_text().strip()
    eyes.first.click()
    page.wait_for_timeout(SETTLE_MS)
    return item


def shown_content(page):
    """The item the report shows: (the frame of an HTML page, or None for an image; the
    element that holds it)."""
    for frame in page.frames[1:]:
        element = frame.frame_element()
        if element.is_visible():
            return frame, element
    images = page.locator("#app img").filter(visible=True).all()  # the largest: not an icon
    areas = [(box["width"] * box["height"], i) for i, image in enumerate(images)
             if (box := image.bounding_box())]
    return None, (images[max(areas)[1]] if areas else None)
