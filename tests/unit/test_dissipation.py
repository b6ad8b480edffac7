"""Dissipation (the scene's dissipation key, ContactDamping) in the reference: the energy
balance, opt-in rendering, per-pair coefficients, the report rows, and the integrators that
refuse it (both engines against a converged ODE solution and against each other, and the
calibration command: tests/integration/test_dissipation.py)."""


import numpy as np
import pytest

from analysis.engines import adaptive, batch, reference
from analysis.errors import InputError
from analysis.measure import observables
from analysis.model import chain
from analysis.paths import REPO
from analysis.setup import scenes

ETA = 1.278e8  # 1/(m s): the damped scenes' calibrated coefficient
DAMPED_SCENES = ["uniform_steel_solitary_damped", "single_container_solitary_damped",
                 "double_container_solitary_damped"]


def test_energy_balance_closes_to_the_integrators_error():
    scene = scenes.load(REPO / "inputs/scenes/single_container_solitary_damped.yaml")
    residuals = []
    for dt in (1e-7, 5e-8):
        model = chain.build(scene.with_run(timestep=dt))
        traj = reference.simulate(model)
        table = observables.signals(model, traj)
        balance = table["energy_balance_J"].to_numpy()  # kinetic + elastic + potential + dissipated
        residuals.append(np.abs(balance - balance[0]).max() / model.striker_energy())
        # Most of the striker's energy is dissipated within the run (0.70 measured).
        assert table["energy_dissipated_J"].iloc[-1] > 0.5 * model.striker_energy()
        assert np.all(np.diff(traj.dissipated_J) >= 0.0)  # dissipation never gives energy back
    # 3e-4 of the striker's energy at 1e-7 s (2.6e-4 measured), and first order: halving dt
    # halves it (ratio 1.9 measured), as the damping term's half-step velocity lag predicts.
    assert residuals[0] < 3e-4
    assert residuals[0] / residuals[1] == pytest.approx(2.0, rel=0.2)


def test_damping_is_opt_in_in_the_rendered_input(tmp_path):
    from analysis.engines.lammps import render
    damped = chain.build(scenes.load(REPO / "inputs/scenes/single_container_solitary_damped.yaml"))
    elastic = chain.build(scenes.load(REPO / "inputs/scenes/single_container_solitary.yaml"))
    text = render.render(damped, tmp_path / "damped").read_text()
    plain = render.render(elastic, tmp_path / "elastic").read_text()
    assert "damping" not in plain.replace("no damping", "") and "limit_damping" not in plain
    pair_lines = [line for line in text.splitlines() if line.startswith("pair_coeff") and "* *" not in line]
    assert pair_lines and all("damping viscoelastic" in line and line.endswith("limit_damping")
                              for line in pair_lines)
    wall_line = next(line for line in text.splitlines() if "wall/gran" in line)
    # At the wall LAMMPS' m* and R* are the model's (bead mass, bead radius): eta itself.
    assert f"hertz/material {render.templating.full(render.hertz.modulus_for(damped.wall.stiffness, damped.wall.reduced_radius))} {render.templating.full(ETA)} 0.0 damping viscoelastic limit_damping" in wall_line  # noqa: E501


@pytest.mark.parametrize("refuse", [
    lambda m: reference.simulate(m, integrator="yoshida4"),
    lambda m: adaptive.simulate(m),
    lambda m: batch.simulate([m]),
])
def test_integrators_without_a_damping_term_refuse_damped_models(make_model, refuse):
    model = make_model(dissipation={"law": "viscoelastic", "coefficient": ETA})
    with pytest.raises(InputError, match=r"\.yaml: dissipation: .* has no damping term; fix: "):
        refuse(model)


def test_report_rows_damped_column_and_paragraph():
    from analysis.measure.runs import MemoryRuns
    from analysis.paper import claims
    from analysis.studies.dissipation import report as dissipation_report
    runs = MemoryRuns()
    names = [s.removesuffix("_damped") for s in DAMPED_SCENES] + DAMPED_SCENES
    for name in names:
        model = chain.build(scenes.load(REPO / f"inputs/scenes/{name}.yaml"))
        traj = reference.simulate(model)
        runs.add(model, traj, "reference")
        runs.add(model, traj, "lammps")  # the engines agree to round-off (integration tier)
    rows = dissipation_report.rows(runs, set(names))
    with_experiment = [c.key for c in claims.CLAIMS if c.paper_experimental]
    assert [r["key"] for r in rows] == with_experiment
    calibrated = next(r for r in rows if r["calibrated"])
    # The calibration's own claim returns its target (bisection to 1e-4 in eta).
    assert calibrated["values"]["lammps"][0] == pytest.approx(5.0, rel=1e-3)
    assert "calibrated" in calibrated["verdict"]
    table = dissipation_report.with_damped([{"key": c.key} for c in claims.CLAIMS], rows)
    assert {r["key"] for r in table if r["damped"] != "-"} == set(with_experiment)
    text = dissipation_report.paragraph(rows, {"single_container_solitary_damped": 0.7})
    assert "357 m/s" in text and "70% of the striker's energy" in text


def test_material_pairs_get_their_own_coefficient(make_model, tmp_path):
    from analysis.engines.lammps import render
    chain_ = [{"material": "steel316", "count": 2}, {"material": "ptfe", "count": 2}]
    model = make_model(chain=chain_, wall={"material": "steel316"},
                       dissipation={"law": "viscoelastic", "coefficient": ETA,
                                    "pairs": {"ptfe-steel316": 0.0, "wall-ptfe": 2 * ETA}})
    damping, m, r = model.damping, model.mass, model.radius
    m_star = m[:-1] * m[1:] / (m[:-1] + m[1:])
    r_star = r[:-1] * r[1:] / (r[:-1] + r[1:])
    r_star[0] = r[1]  # the striker's flat end
    eta = np.array([ETA, ETA, 0.0, ETA])  # striker-steel, steel-steel, steel-ptfe, ptfe-ptfe
    # The same products in another order: a rounding or two (1e-15).
    np.testing.assert_allclose(damping.contact, eta * m_star * np.sqrt(r_star), rtol=1e-14)
    assert damping.wall == pytest.approx(2 * ETA * m[-1] * np.sqrt(r[-1]), rel=1e-14)
    text = render.render(model, tmp_path).read_text()
    wall_line = next(line for line in text.splitlines() if "wall/gran" in line)
    assert f" {render.templating.full(2 * ETA)} 0.0 damping viscoelastic limit_damping" in wall_line
    assert sum(" 0.0 0.0 damping viscoelastic" in line for line in text.splitlines()
               if line.startswith("pair_coeff")) == 1  # the steel-PTFE pair, undamped


def test_a_pair_of_unknown_material_is_one_line_naming_the_key(make_scene):
    with pytest.raises(InputError, match=r"\.yaml: dissipation\.pairs\.steel-ptfe: unknown material "
                                         r"'steel'; fix: name two of "):
        make_scene(dissipation={"law": "viscoelastic", "coefficient": ETA,
                                "pairs": {"steel-ptfe": 1.0}})


def test_chunks_continue_the_damped_run_exactly(monkeypatch):
    """The loop returns to Python between chunks; the next chunk must go on from the forces
    the last step made (damping at v_{n-1/2}), not recompute them at v_n."""
    model = chain.build(scenes.load(REPO / "inputs/scenes/single_container_solitary_damped.yaml")
                        .with_run(duration=2e-4))
    whole = reference.simulate(model)
    monkeypatch.setattr(reference, "CHUNK_S", 1e-9)  # one sample per chunk
    chunked = reference.simulate(model)
    np.testing.assert_array_equal(chunked.position_m, whole.position_m)  # bit for bit
    np.testing.assert_array_equal(chunked.dissipated_J, whole.dissipated_J)
