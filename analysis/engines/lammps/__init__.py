"""The LAMMPS engine in three steps, one module each: render (ChainModel -> input and data
files), run (lmp in the work folder), dumps (dumps and log -> Trajectory); installation says
which LAMMPS runs and which syntax its version takes (render and run ask it). This file
imports none of them, so each pipeline step depends on its own module only; it holds the
names the rendered input and the dump reader share."""

WALL_FIX = "wall"                 # ID of the fix wall/gran in the rendered input
WALL_COLUMN = f"f_{WALL_FIX}[4]"  # its per-atom contacts array, column 4: fz on the bead
# First word of the log line with the wall force's running maximum over every step
# (templates/effects/wall.lmp.j2): "<tag> <force N> at_step <step> step <step printed>".
WALL_MAX_TAG = "wall_force_max_N"


def thermo_rows(log_text: str) -> tuple[list[str], list[list[float]]]:
    """(column names, rows) of the thermo output in a log (templates/chain.lmp.j2's
    thermo_style: step, time, energies, the largest contact force), also of a log still
    being written (its last complete lines)."""
    names, rows, table = [], [], []
    for line in log_text.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            table = [w.lower() for w in words]
        elif words[:2] == ["Loop", "time"]:
            table = []
        elif table and len(words) == len(table):
            try:  # other lines (fix print's) come between the rows
                rows.append([float(w) for w in words])
                names = table
            except ValueError:
                pass
    return names, rows


def last_step(progress_text: str) -> int | None:
    """The last step in the progress file (templates/chain.lmp.j2: a title, then the step a
    line) of a run still being written, from its complete lines; None before the first."""
    for line in reversed(progress_text[:progress_text.rfind("\n") + 1].splitlines()):
        if line.strip().isdigit():
            return int(line)
    return None
