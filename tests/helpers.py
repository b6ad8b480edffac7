"""Shared test helpers: small scenes written as real YAML files and read by the real loader,
closed-form two-sphere collisions, the command line and Snakemake as subprocesses, and a tiny
design study."""

import copy
import math
import os
import subprocess
import sys
from pathlib import Path

import yaml

from analysis.paths import REPO

BEAD_D = 4.76e-3
BIN = Path(sys.executable).parent

BASE = {
    "name": "test_chain",
    "description": "small test chain",
    "bead_diameter": BEAD_D,
    "chain": [{"material": "steel316", "count": 3}],
    "striker": {"material": "al2o3", "mass": 0.47e-3, "velocity": 0.3},
    "sensors": {"top": 1},
    "run": {"duration": 1.0e-4, "timestep": 1.0e-8, "output_interval": 1.0e-6},
}

# The paper's values, written here independently of inputs/materials.yaml and analysis.model,
# so a wrongly mixed cross modulus fails the collision tests.
E = {"steel316": (193e9, 0.30), "ptfe": (1.46e9, 0.46)}
MASS = {"steel316": 0.45e-3, "ptfe": 0.123e-3}
SPEED = 0.5  # m/s relative impact speed


def scene_data(**changes) -> dict:
    """BASE with top-level keys changed (None removes a key)."""
    data = copy.deepcopy(BASE)
    for key, value in changes.items():
        if value is None:
            data.pop(key, None)
        else:
            data[key] = value
    return data


def write_scene(folder: Path, data: dict) -> Path:
    path = Path(folder) / f"{data['name']}.yaml"  # the file stem must be the scene's name
    path.write_text(yaml.safe_dump(data))
    return path


def analytic(mat1, mat2):
    """Peak overlap (m), peak force (N) and contact time (s) of two like-sized spheres at
    SPEED (Johnson, Contact Mechanics, eqs. 11.23-11.24)."""
    (e1, n1), (e2, n2) = E[mat1], E[mat2]
    e_star = 1.0 / ((1 - n1**2) / e1 + (1 - n2**2) / e2)
    r_star = (BEAD_D / 2) / 2
    m_star = MASS[mat1] * MASS[mat2] / (MASS[mat1] + MASS[mat2])
    delta = (15 * m_star * SPEED**2 / (16 * e_star * math.sqrt(r_star))) ** 0.4
    force = 4 / 3 * e_star * math.sqrt(r_star) * delta**1.5
    t_c = 2.868 * (m_star**2 / (r_star * e_star**2 * SPEED)) ** 0.2
    return delta, force, t_c


def two_sphere_collision(make_model, mat1, mat2, timestep, duration, output_interval=None):
    """The striker (of mat1, with a tip of the bead's radius) hitting one free bead of mat2."""
    return make_model(
        chain=[{"material": mat2, "count": 1, "mass": MASS[mat2]}],
        striker={"material": mat1, "mass": MASS[mat1], "velocity": SPEED,
                 "tip_radius": BEAD_D / 2},
        run={"duration": duration, "timestep": timestep,
             "output_interval": output_interval or timestep},
    )


def run_cli(*args, cwd=REPO):
    return subprocess.run([sys.executable, "-m", "analysis", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True)


def snakemake(*args, cwd=REPO, env=None, timeout=None):
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}",
           "PYTHONPATH": str(REPO), **(env or {})}
    return subprocess.run([str(BIN / "snakemake"), *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


# A tiny study: 6 steel + 3 PTFE, a 1 ms window (the wave reaches the wall of 9 beads in
# ~0.2 ms), few annealing steps, a 4-realisation shock: seconds, not minutes.
TINY_DESIGN = {
    "inventory": [{"material": "steel316", "count": 6}, {"material": "ptfe", "count": 3}],
    "objective": "wall_peak", "steel_on_the_wall": True, "best": 5,
    "timestep_tolerance": 1.0e-6,
    "yardsticks": {"double_container": "double_container_solitary",
                   "uniform_steel": "uniform_steel_solitary"},
    "loadings": {
        "solitary": {"base_scene": "double_container_solitary",
                     "window": {"stop_time": 1.0e-3},
                     "exhaustive": {"max_blocks": 4, "batch": 7},
                     "annealing": {"starts": 3, "replicas": 2, "sweeps": 4, "seed": 5,
                                   "temperature": {"initial": 0.2, "final": 0.01},
                                   "polish": True}},
        "shock": {"base_scene": "double_container_shock", "window": {"stop_time": 5.0e-4},
                  "ensemble": {"realisations": 4, "lammps_realisations": 2,
                               "statistic": "median"},
                  "exhaustive": {"max_blocks": 3, "batch": 4},
                  "annealing": {"starts": 2, "replicas": 2, "sweeps": 2, "seed": 5,
                                "temperature": {"initial": 0.2, "final": 0.01},
                                "polish": False}}}}


def write_study(tmp_path, data=TINY_DESIGN, name="design.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def runs_lammps_input(process, lmp: str = "lmp") -> bool:
    """Whether a process is the LAMMPS executable lmp (a path or a name) running an input:
    a run's, not the `lmp -h` that runs before it, which may be a zombie about to be reaped
    when asked (psutil then raises)."""
    import psutil
    try:
        return process.name() == Path(lmp).name and "-in" in process.cmdline()
    except psutil.Error:
        return False
