import os
import sys

from analysis import warm

status = warm.delegate(sys.argv[1:])  # in the pipeline's warm interpreter, if it runs one
if status is not None:
    sys.exit(status)

from analysis.cli import main  # noqa: E402  (only where no warm interpreter runs it)

status = main(prog="python -m analysis")
if status == 130:
    # Interrupted: main has removed the staged output and ended lmp. The interpreter's own
    # teardown (numba's LLVM, pandas, the run's arrays) took 0.2-0.5 s more, so Ctrl-C ends
    # the process without it.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)
sys.exit(status)
