"""The HTML report's section pages: a section of report.md (Markdown) as a page of its own,
its tables as HTML tables (Python-Markdown's tables extension), readable in the report's
viewer at a laptop's window size."""

import html
import re

import markdown

STYLE = """
body { font-family: system-ui, sans-serif; font-size: 14px; line-height: 1.45; color: #1e293b;
       margin: 1.2em 1.6em; max-width: 78em; }
h1 { font-size: 1.5em; } h2 { font-size: 1.25em; margin-top: 1.6em; } h3 { font-size: 1.1em; }
table { border-collapse: collapse; margin: 0.8em 0 1.2em; font-size: 13px; }
th, td { border: 1px solid #cbd5e1; padding: 3px 7px; vertical-align: top; text-align: left; }
thead th { background: #e2e8f0; position: sticky; top: 0; }
tbody tr:nth-child(even) { background: #f8fafc; }
code { background: #f1f5f9; padding: 0 2px; }
p.figure { color: #475569; font-style: italic; }
"""

IMAGE = re.compile(r"!\[([^\]]*)\]\([^)]*\)")


def page(title: str, text: str, figures_at: str) -> str:
    """A standalone HTML page of a Markdown section. Its figures are items of their own in the
    HTML report, so each image becomes a line that says where to find it (figures_at: the
    report's category that holds them)."""
    text = IMAGE.sub(lambda m: f'<p class="figure">Figure "{html.escape(m.group(1))}": '
                               f"in this report's {html.escape(figures_at)} list.</p>", text)
    body = markdown.markdown(text, extensions=["tables"], output_format="html")
    return (f"<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            f"<title>{html.escape(title)}</title>\n<style>{STYLE}</style>\n</head>\n"
            f"<body>\n{body}\n</body>\n</html>\n")
