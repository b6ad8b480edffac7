"""What a long step tells its user while it runs: a progress bar on a terminal, a line in
the log otherwise.

``bar`` is a tqdm bar on stderr when stderr is a terminal and a silent one otherwise (the
pipeline's rules write stderr to their log files, where a bar's redraws are noise);
``note`` is a line on stderr in both cases (what a rule's log holds: what its step did, how
long it took).
"""

import sys

from tqdm import tqdm


def on_terminal() -> bool:
    return sys.stderr.isatty()


def bar(total: int, desc: str, unit: str = "it") -> tqdm:
    """A progress bar to total (counted in units of unit), silent unless stderr is a
    terminal, cleared when done."""
    return tqdm(total=total, desc=desc, unit=unit, unit_scale=True, disable=not on_terminal(),
                file=sys.stderr, leave=False, dynamic_ncols=True)


def note(text: str) -> None:
    """One line on stderr: in a rule's log, what its step did."""
    print(text, file=sys.stderr, flush=True)
