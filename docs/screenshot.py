"""Screenshots of the HTML report as a reader sees it in a laptop's window (1366x768): its
first page, and its Claims page opened from the menu (Playwright on Debian's chromium:
`make test-browser` installs both).

Run: .venv/bin/python docs/screenshot.py [results/report.html] [docs/report.png]
(the Claims page is written beside it, as report_claims.png)
"""

import sys
from pathlib import Path

from playwright.sync_api import sync_playwright

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from tests import browser  # noqa: E402  (the report's browser helpers, shared with its test)


def main(report="results/report.html", out="docs/report.png") -> None:
    report, out = Path(report), Path(out)
    if not report.is_file():
        sys.exit(f"error: {report}: no such file; fix: run make reproduce first")
    with sync_playwright() as playwright:
        chromium, page = browser.open_report(playwright, report)
        page.screenshot(path=str(out))
        browser.open_category(page, "Claims")
        page.screenshot(path=str(out.with_name(f"{out.stem}_claims.png")))
        chromium.close()
    print(f"wrote {out} and {out.with_name(f'{out.stem}_claims.png')}")


if __name__ == "__main__":
    main(*sys.argv[1:])
