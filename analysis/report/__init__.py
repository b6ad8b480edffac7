"""The report: report.md and report.rst put together from the paper's side and the studies."""
