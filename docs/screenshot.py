"""Screenshot of the HTML report as a reader first sees it: its first page, taken with
headless Chromium (Debian: apt-get install chromium).

The report is one page that draws itself with JavaScript (the virtual-time budget lets it
finish) in a tall window, cropped to its top: in a short window Chromium shows the middle
of the first page's column.

Run: .venv/bin/python docs/screenshot.py [results/report.html] [docs/report.png]
"""

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

WIDTH, TALL, KEPT = 1400, 16000, 2600  # px: the window (taller than the page), the top kept


def main(report="results/report.html", out="docs/report.png") -> None:
    browser = next((b for b in ("chromium", "chromium-browser", "google-chrome")
                    if shutil.which(b)), None)
    if browser is None:
        sys.exit("error: no chromium on PATH; fix: apt-get install chromium")
    report = Path(report).resolve()
    if not report.is_file():
        sys.exit(f"error: {report}: no such file; fix: run make reproduce first")
    with tempfile.TemporaryDirectory() as tmp:
        shot = Path(tmp) / "full.png"
        subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu",
                        "--disable-background-networking", "--disable-dev-shm-usage",
                        "--hide-scrollbars", f"--window-size={WIDTH},{TALL}",
                        "--virtual-time-budget=15000", f"--screenshot={shot}",
                        report.as_uri()], check=True, capture_output=True)
        with Image.open(shot) as image:
            # the first page starts below an empty band the size of the window's excess
            # the first row with text in the page's text column (right of the menu, left of
            # the rule graph), less a margin
            dark = np.asarray(image.convert("L"))[:, 300:700].min(axis=1) < 128
            top = max(int(np.argmax(dark)) - 40, 0)
            image.crop((0, top, WIDTH, top + KEPT)).save(out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:])
