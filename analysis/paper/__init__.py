"""The paper's side: its claims as data, the drop-height calibration, figures and report."""
