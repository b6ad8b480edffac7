"""benchmarks/fresh_clone.py: a bad commit is one line before any run; the machine's LAMMPS
step is read from the cost study's log of old and new code alike."""

import subprocess
import sys

from analysis import paths

SCRIPT = paths.REPO / "benchmarks" / "fresh_clone.py"


def test_a_commit_that_is_not_one_is_refused_before_any_run():
    done = subprocess.run([sys.executable, str(SCRIPT), "HEAD", "no-such-commit"],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 1 and done.stdout == ""  # no table started, nothing cloned
    assert done.stderr.strip().splitlines() == [
        f"error: no-such-commit: not a commit of {paths.REPO}; fix: give a commit, branch or "
        "tag of this repository"]


def test_the_lammps_step_is_read_from_either_form_of_the_cost_log(tmp_path):
    sys.path.insert(0, str(SCRIPT.parent))
    try:
        import fresh_clone
    finally:
        sys.path.remove(str(SCRIPT.parent))
    logs = tmp_path / "logs"
    logs.mkdir()
    for line, step in (("   no dumps (first/last samples)          43.9 ns     3.27 us     75x", "3.27 us"),
                       ("   no output (first/last only)            43.8 ns     3.61 us     83x", "3.61 us")):
        (logs / "cost_scaling.log").write_text("   output every 40 steps   55.7 ns   5.48 us   98x\n"
                                                f"{line}\n")
        assert fresh_clone.lammps_step(tmp_path) == step
    (logs / "cost_scaling.log").unlink()
    assert fresh_clone.lammps_step(tmp_path) == "-"
