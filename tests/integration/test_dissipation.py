"""Dissipation in both engines (the scene's dissipation key, ContactDamping): against a
converged ODE solution, and against each other on the damped paper scenes; the calibration
command (the energy balance, opt-in rendering and the integrators that refuse it are in
tests/unit/test_dissipation.py).

The collision ODE here is written from LAMMPS' viscoelastic damping with limit_damping
(src/GRANULAR/gran_sub_mod_damping.cpp: F_damp = -eta m* a v_n, a = sqrt(R* delta); and
granular_model.cpp: the total normal force is set to 0 when negative), with E and nu from
tests.helpers, independently of analysis.model."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from analysis.engines import reference
from analysis.measure import observables
from analysis.model import chain
from analysis.paper.calibration import restitution
from analysis.paths import REPO
from analysis.runner import run_engine
from analysis.setup import scenes
from tests.helpers import BEAD_D, MASS, E, run_cli
from tests.unit.test_dissipation import DAMPED_SCENES, ETA

SPEEDS = (0.1, 0.3, 1.0)  # m/s, spanning the chains' relative speeds


def _collision(mat1, mat2, speed, limit=True):
    """(restitution from DOP853 at rtol 1e-12, contact time estimate t_c) of a sphere of mat1
    (tip of the bead's radius) striking a free bead of mat2 at speed; limit=False lets the
    contact pull (no limit_damping)."""
    (e1, n1), (e2, n2) = E[mat1], E[mat2]
    e_star = 1.0 / ((1 - n1**2) / e1 + (1 - n2**2) / e2)
    r_star = BEAD_D / 4
    m_star = MASS[mat1] * MASS[mat2] / (MASS[mat1] + MASS[mat2])
    k = 4 / 3 * e_star * math.sqrt(r_star)
    gamma = ETA * m_star * math.sqrt(r_star)

    def rhs(t, y):
        d = max(y[0], 0.0)
        force = k * d**1.5 + gamma * math.sqrt(d) * y[1]
        return [y[1], -(max(force, 0.0) if limit else force) / m_star]

    def opened(t, y):
        return y[0]
    opened.terminal, opened.direction = True, -1
    t_c = 2.868 * (m_star**2 / (r_star * e_star**2 * speed)) ** 0.2
    sol = solve_ivp(rhs, (0.0, 3 * t_c), [0.0, speed], method="DOP853", rtol=1e-12,
                    atol=[1e-20, 1e-14], events=opened, first_step=1e-6 * t_c)
    assert sol.status == 1  # the contact opened
    return -sol.y[1, -1] / speed, t_c


def _two_body_model(make_model, mat1, mat2, speed, t_c):
    dt = t_c / 20000
    samples = round(1.5 * t_c / (100 * dt))
    return make_model(chain=[{"material": mat2, "count": 1, "mass": MASS[mat2]}],
                      striker={"material": mat1, "mass": MASS[mat1], "velocity": speed,
                               "tip_radius": BEAD_D / 2},
                      dissipation={"law": "viscoelastic", "coefficient": ETA},
                      run={"duration": samples * 100 * dt, "timestep": dt,
                           "output_interval": 100 * dt})


@pytest.mark.lammps
@pytest.mark.parametrize("mat1,mat2", [("steel316", "steel316"), ("ptfe", "ptfe"),
                                       ("steel316", "ptfe")])
def test_restitution_against_converged_ode(make_model, mat1, mat2, tmp_path):
    for speed in SPEEDS:
        expected, t_c = _collision(mat1, mat2, speed)
        model = _two_body_model(make_model, mat1, mat2, speed, t_c)
        ref = reference.simulate(model)
        assert ref.contact_force_N[-1, 0] == 0.0  # the bodies have separated
        lmp = run_engine(model, "lammps", tmp_path / f"{mat1}_{mat2}_{speed}")
        # 1e-5: velocity Verlet with the damping evaluated at the half-kicked velocity (as
        # LAMMPS' fix nve) is first order in the damping term: 0.5e-6 to 1.2e-6 measured at
        # 2e4 steps per contact; the DOP853 solution is good to ~1e-11.
        assert restitution(ref) == pytest.approx(expected, abs=1e-5)
        assert restitution(lmp) == pytest.approx(expected, abs=1e-5)
        # The two engines take the same steps with the same law: round-off only (3e-16
        # measured; 1e-12 leaves room for the ~1e5 steps' accumulated rounding).
        assert restitution(lmp) == pytest.approx(restitution(ref), abs=1e-12)
        # limit_damping matters beyond that tolerance (3e-5 for steel to 1e-2 for PTFE):
        # the installed LAMMPS does clip the pulling force.
        assert abs(_collision(mat1, mat2, speed, limit=False)[0] - expected) > 3e-5
    assert expected < 0.99  # the damping is not negligible at these speeds


@pytest.mark.lammps
@pytest.mark.parametrize("name", DAMPED_SCENES)
def test_damped_paper_scenes_agree_across_codes(name, tmp_path):
    model = chain.build(scenes.load(REPO / f"inputs/scenes/{name}.yaml"))
    ref, lmp = reference.simulate(model), run_engine(model, "lammps", tmp_path)
    peak = observables.step_wall_peak(ref)[0]
    # The bound, 1e-6 of the wall peak; the solitary scenes are not chaotic (their
    # predictability horizon is beyond the run), and 4e-16 was measured.
    assert observables.step_wall_peak(lmp)[0] == pytest.approx(peak, rel=1e-6)
    assert np.abs(lmp.wall_force_N - ref.wall_force_N).max() <= 1e-6 * peak
    forces = ref.contact_force_N
    assert np.abs(lmp.contact_force_N - forces).max() <= 1e-6 * forces.max()
    # The wall force of the damped chain is below the elastic one's (same scene without it).
    elastic = chain.build(scenes.load(REPO / f"inputs/scenes/{name.removesuffix('_damped')}.yaml"))
    assert peak < observables.step_wall_peak(reference.simulate(elastic))[0]


@pytest.mark.slow
def test_calibrate_dissipation_prints_the_scenes_coefficient():
    result = run_cli("calibrate-dissipation")
    assert result.returncode == 0, result.stderr
    printed = float(result.stdout.split()[1])
    for name in DAMPED_SCENES:
        # The scenes hold the printed value to its 4 digits.
        coefficient = scenes.load(REPO / f"inputs/scenes/{name}.yaml").dissipation.coefficient
        assert coefficient == pytest.approx(printed, rel=1e-4)
    assert "steel316-steel316  at 0.28 m/s" in result.stdout
