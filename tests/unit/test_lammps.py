"""The LAMMPS engine without lmp: rendered inputs against golden files, atom types as contact
laws, effect blocks, the thermo's elastic energy, the command line and its errors (the runs
are in tests/integration/test_lammps.py)."""

import os
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from analysis import paths
from analysis.engines.lammps import Series, dumps, render, run
from analysis.errors import EngineError
from analysis.model import chain, hertz
from analysis.paths import REPO
from analysis.setup import scenes

GOLDEN = Path(__file__).parents[1] / "golden"  # tests/golden/
GOLDEN_SCENES = ["double_container_precompressed_solitary", "uniform_steel_shock",
                 "single_container_solitary_damped"]


def _render(model, tmp_path):
    render.render(model, tmp_path)
    return (tmp_path / paths.LAMMPS_INPUT).read_text(), (tmp_path / paths.LAMMPS_DATA).read_text()


@pytest.mark.parametrize("name", GOLDEN_SCENES)
def test_rendered_input_matches_golden_file(name, tmp_path):
    """Pins the rendered text; after an intended change, regenerate with
    UPDATE_GOLDEN=1 pytest tests/unit/test_lammps.py and review the diff."""
    scene = scenes.load(REPO / f"inputs/scenes/{name}.yaml")
    # The relative path the pipeline passes, so the header is machine-independent.
    scene = replace(scene, path=f"inputs/scenes/{name}.yaml")
    text, data = _render(chain.build(scene), tmp_path)
    for suffix, rendered in (("lmp", text), ("data", data)):
        golden = GOLDEN / f"{name}.{suffix}"
        if os.environ.get("UPDATE_GOLDEN"):
            golden.write_text(rendered)
        assert rendered == golden.read_text()


def _each_contact_gets_its_modulus(model):
    """Every contact's type pair carries the modulus that gives that contact the model's k."""
    types, _, pairs = render.atom_types(model)
    for c, (modulus, r_lammps) in enumerate(render.contact_moduli(model)):
        pair = tuple(sorted((types[c], types[c + 1])))
        assert pairs[pair] == modulus  # exact: the same k and R* give the same E
        # 1e-12: 4/3 (E/2) sqrt(R*) inverts modulus_for up to a few roundings.
        assert hertz.stiffness(modulus / 2, r_lammps) == pytest.approx(
            model.contact_stiffness[c], rel=1e-12)
    return types, pairs


def test_atom_types_are_contact_laws_not_bodies():
    """The double container: striker, steel and PTFE types, four touching type pairs; the
    data file declares 3 types, so LAMMPS' per-type-pair tables stay 3 x 3 at any length."""
    model = chain.build(scenes.load(REPO / "inputs/scenes/double_container_solitary.yaml"))
    types, pairs = _each_contact_gets_its_modulus(model)
    assert types == [1] + [2] * 8 + [3] * 5 + [2] * 6 + [3] * 5 + [2] * 8
    assert sorted(pairs) == [(1, 2), (2, 2), (2, 3), (3, 3)]
    data = render.context(model)
    assert len(data["types"]) == 3 and len(data["type_pairs"]) == 4


def _stiffened(model, contact: int, factor: float = 1.5):
    """The model with one contact's stiffness changed: its type pair now needs two moduli."""
    k = model.contact_stiffness.copy()
    k[contact] *= factor
    return replace(model, contact_stiffness=k)


def test_types_split_when_a_type_pair_would_need_two_moduli(make_model):
    model = _stiffened(make_model(chain=[{"material": "steel316", "count": 6}]), contact=3)
    types, pairs = _each_contact_gets_its_modulus(model)
    assert types == [1, 2, 2, 2, 3, 3, 3]  # bead 4 starts a second type of the steel law
    # striker-steel; steel-steel within each steel type; the stiffened contact between them.
    assert sorted(pairs) == [(1, 2), (2, 2), (2, 3), (3, 3)]


EFFECT_COMMANDS = {"gravity": "fix             gravity all gravity",
                   "added_force": "fix             added_force added_force addforce",
                   "wall": "fix             wall bottom_bead wall/gran"}


@pytest.mark.parametrize("effect", list(EFFECT_COMMANDS))
def test_effect_block_appears_only_when_named(make_model, tmp_path, effect):
    keys = {"wall": {"material": "steel316"}, "gravity": 9.81,
            "added_force": {"beads": [1], "force": 2.38}}
    with_it, _ = _render(make_model(**keys), tmp_path / "with")
    without, _ = _render(make_model(**{**keys, effect: None}), tmp_path / "without")
    assert EFFECT_COMMANDS[effect] in with_it
    assert EFFECT_COMMANDS[effect] not in without
    for other, command in EFFECT_COMMANDS.items():
        if other != effect:
            assert command in without
    if effect == "wall":
        assert "f_wall[4]" not in without


def test_thermo_leaves_the_elastic_energy_out_past_its_contact_limit():
    """Past ELASTIC_MAX_CONTACTS the thermo's formula would cost more than the steps between
    its lines: no v_elastic then, and the total says what it sums."""
    from analysis.engines import scaling
    short = render.thermo_context(chain.build(scaling.uniform_chain(10, steps=1000)))
    assert short["elastic"] and short["total"] == "c_kinetic+v_potential+v_elastic"
    assert short["every"] == render.THERMO_MIN_STEPS  # 1000 steps: not every 10
    long = render.thermo_context(chain.build(
        scaling.uniform_chain(render.ELASTIC_MAX_CONTACTS + 1, steps=100_000)))
    assert long["elastic"] == "" and long["elastic_chunks"] == []
    assert long["total"] == "c_kinetic+v_potential"
    assert long["every"] == 100_000 // render.ENERGY_LINES
    assert long["progress_every"] == 100_000 // render.PROGRESS_LINES


def test_timing_runs_leave_out_the_extras_they_are_not_given(make_model, tmp_path):
    """render.EXTRAS one at a time: the wall's running maximum, the thermo's energy rows
    through the run (else at the first and the last step), the progress file."""
    model = make_model(wall={"material": "steel316"}, run={"duration": 1e-4, "timestep": 1e-8,
                                                          "output_interval": 1e-6})
    steps = model.scene.run.steps
    marks = {"wall_max": "fix             wall_peak ",
             "energy": f"thermo          {steps // render.ENERGY_LINES}\n",
             "progress": f"fix             progress all print {steps // render.PROGRESS_LINES} "}
    for extras in [(), *[(e,) for e in render.EXTRAS], render.EXTRAS]:
        render.render(model, tmp_path, dumps=False, extras=extras)
        text = (tmp_path / paths.LAMMPS_INPUT).read_text()
        for extra, mark in marks.items():
            assert (mark in text) == (extra in extras), (extras, extra)
        assert ("wall_max_print" in text) == ("wall_max" in extras)
        assert (f"thermo          {steps}\n" in text) == ("energy" not in extras)
    with pytest.raises(ValueError, match="unknown LAMMPS extras"):
        render.context(model, extras=("dumps",))


def test_progress_file_gives_its_last_complete_step():
    """run.run follows the progress file while lmp writes it: a title, then a step a line;
    a line still being written is not read."""
    assert run.last_step("") is None and run.last_step("# step (of 400)\n") is None
    assert run.last_step("# step (of 400)\n0\n100\n") == 100
    assert run.last_step("# step (of 400)\n0\n100\n20") == 100  # '200' half written


def test_missing_wall_maximum_is_a_clear_error(tmp_path):
    log = tmp_path / paths.LAMMPS_LOG
    log.write_text("wall_force_max_N 2.5 at_step 0 step 0\nLoop time of 1.0 on 1 procs\n")
    with pytest.raises(EngineError, match="printed at the last step"):
        dumps.wall_force_max(log, steps=100)  # only the step-0 line: the run did not finish
    log.write_text("wall_force_max_N 2.5 at_step 0 step 0\nwall_force_max_N 4.5 at_step 7 step 100\n")
    assert dumps.wall_force_max(log, steps=100) == (4.5, 7)


def test_mpi_command_line():
    assert run.command(1)[0].endswith("lmp")
    assert run.command(2)[:3] == [run.mpiexec(), "-n", "2"]
    with pytest.raises(EngineError, match="ranks >= 1"):
        run.command(0)


def test_missing_lmp_is_a_clear_error(monkeypatch, tmp_path):
    monkeypatch.setattr(run.sys, "executable", str(tmp_path / "python"))
    monkeypatch.setenv("PATH", str(tmp_path))
    with pytest.raises(EngineError, match="lmp' not found"):
        run.executable()


# A chain with one soft section (beads 4-5) on a wall, for the slim runs' tests.
SOFT_CHAIN = dict(chain=[{"material": "steel316", "count": 3}, {"material": "ptfe", "count": 2},
                         {"material": "steel316", "count": 3}],
                  wall={"material": "steel316"}, gravity=9.81)


def _soft_run(make_model):
    """SOFT_CHAIN for 200 us in the reference: model, trajectory, the ensembles' series."""
    from analysis.engines import reference
    model = make_model(**SOFT_CHAIN, run={"duration": 2e-4, "timestep": 1e-8,
                                          "output_interval": 1e-6})
    return model, reference.simulate(model), _slim(model)


def _slim(model):
    """The ensembles' series of a model: the wall, the striker's contact, the soft sections."""
    from analysis.studies.ensembles import study
    return study.series(model)


def test_a_slim_run_dumps_only_its_series(make_model, tmp_path):
    """A slim run's input: the group of its atoms (ranges), their id, z, vz and wall force,
    and the forces of the pairs within the group; the full run's dumps are untouched (the
    golden files pin them)."""
    model = make_model(**SOFT_CHAIN)
    series = _slim(model)
    assert series.bodies == (0, 1, 3, 4, 5, 6, 8)  # the soft beads 4-5 and one either side
    assert series.contacts == (0, 3, 4, 5)
    render.render(model, tmp_path, series=series)
    text = (tmp_path / paths.LAMMPS_INPUT).read_text()
    assert "group           written id 1 2 4 5 6 7 9\n" in text
    assert " atoms written custom 100 atoms.dump id z vz f_wall[4]\n" in text
    assert "compute         written_force written pair/local force\n" in text
    assert "c_contact_atoms[1] c_contact_atoms[2] c_written_force\n" in text
    assert "v_z_full" not in text
    with pytest.raises(EngineError, match="not of this model"):
        render.render(model, tmp_path, series=Series((0,), model.n_bodies + 1))


def _dump_frames(traj, model, series) -> tuple[str, str]:
    """The text LAMMPS writes for a slim run of series (dump custom id z vz f_wall[4], sorted
    by id, without frame headers; dump local of the pairs in the group), from a trajectory,
    at %.17g."""
    atoms, contacts = [], []
    box = "ITEM: BOX BOUNDS ff ff mm\n-1 1\n-1 1\n-1 1\n"
    step_of = np.rint(traj.time_s / model.scene.run.timestep).astype(int)
    for i, step in enumerate(step_of):
        for b in series.bodies:
            wall = traj.wall_force_N[i] if b == model.n_bodies - 1 else 0.0
            atoms.append(f"{b + 1} {traj.position_m[i, b]:.17g} {traj.velocity_m_s[i, b]:.17g} "
                         f"{wall:.17g}\n")
        touching = [c for c in series.contacts if traj.contact_force_N[i, c] > 0]
        contacts.append(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ENTRIES\n{len(touching)}\n{box}"
                        "ITEM: ENTRIES c_contact_atoms[1] c_contact_atoms[2] c_written_force\n")
        contacts += [f"{c + 2} {c + 1} {traj.contact_force_N[i, c]:.17g} \n" for c in touching]
    return "".join(atoms), "".join(contacts)


def test_a_slim_run_reads_back_its_series_exactly_and_nan_elsewhere(make_model, tmp_path):
    """The slim dumps, read with pandas, give back the written numbers bit for bit (%.17g
    round-trips a double) and NaN for the series not written: Series.keep of the run."""
    model, traj, series = _soft_run(make_model)
    atoms, contacts = _dump_frames(traj, model, series)
    (tmp_path / paths.ATOMS_DUMP).write_text(atoms)
    (tmp_path / paths.CONTACTS_DUMP).write_text(contacts)
    read = dumps.read(model, tmp_path / paths.ATOMS_DUMP, tmp_path / paths.CONTACTS_DUMP, 1.0,
                      (traj.wall_force_max_N, 0), series)
    want = series.keep(traj)
    for name in ("time_s", "position_m", "velocity_m_s", "contact_force_N", "wall_force_N"):
        np.testing.assert_array_equal(getattr(read, name), getattr(want, name), err_msg=name)
    assert np.isnan(read.position_m[:, 2]).all() and np.isnan(read.contact_force_N[:, 1]).all()
    # a dump cut short (between rows, or inside one), of other atoms, or holding text, is
    # one line naming the file
    frames = traj.time_s.size
    short, other = tmp_path / "short.dump", tmp_path / "other.dump"
    rows = atoms.splitlines(keepends=True)
    short.write_text("".join(rows[:-1]))
    with pytest.raises(EngineError, match=f"short.dump: {len(rows) - 1} rows, not the "
                                          f"{frames} frames of the 7 atoms"):
        dumps.read_written_atoms(short, series, True, frames)
    short.write_text(atoms[: atoms.rindex(" ")])  # the last row's wall force cut off
    with pytest.raises(EngineError, match="short.dump: rows that are not 4 numbers each"):
        dumps.read_written_atoms(short, series, True, frames)
    short.write_text(atoms.replace(" ", " x", 1))
    with pytest.raises(EngineError, match="short.dump: rows that are not 4 numbers each"):
        dumps.read_written_atoms(short, series, True, frames)
    other.write_text(atoms.replace("\n9 ", "\n8 "))  # the bottom bead's rows, of atom 8
    with pytest.raises(EngineError, match="other.dump: its rows are not atoms"):
        dumps.read_written_atoms(other, series, True, frames)


def test_the_contact_dump_reads_its_frames_rows_and_refuses_a_cut_one(tmp_path):
    """dumps.read_contacts: frames of 2, 0 and 1 entries, rows in LAMMPS' own order (unsorted,
    a trailing space), back as (step, atom_1, atom_2, force_N) exactly (%.17g round-trips a
    double); a file cut inside a frame, or its header, is one line naming the file."""
    box = "ITEM: BOX BOUNDS ff ff mm\n-1 1\n-1 1\n-1 1\n"
    frames = [(0, [(3, 2, 0.1), (2, 1, 1 / 3)]), (10, []), (20, [(4, 3, 2.5e-300)])]
    text = "".join(
        f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ENTRIES\n{len(rows)}\n{box}"
        "ITEM: ENTRIES c_contact_atoms[1] c_contact_atoms[2] c_contact_force\n"
        + "".join(f"{a} {b} {f:.17g} \n" for a, b, f in rows) for step, rows in frames)
    path = tmp_path / "contacts.dump"
    path.write_text(text)
    steps, table = dumps.read_contacts(path)
    assert steps.tolist() == [0, 10, 20]
    assert table.values.tolist() == [[0, 3, 2, 0.1], [0, 2, 1, 1 / 3], [20, 4, 3, 2.5e-300]]
    assert table[["step", "atom_1", "atom_2"]].dtypes.map(lambda d: d.kind == "i").all()
    cut = tmp_path / "cut.dump"
    cut.write_text(text[: text.rindex("4 3")])  # the last frame's row missing
    with pytest.raises(EngineError, match="cut.dump: its last frame ends before its 1 entries"):
        dumps.read_contacts(cut)
    cut.write_text(text.replace("\n2 1 ", "\n2 x "))  # a row that is not numbers
    with pytest.raises(EngineError, match="cut.dump: rows that are not 3 numbers each"):
        dumps.read_contacts(cut)
    cut.write_text(text[: text.index("ITEM: BOX")])  # the first frame's header cut
    with pytest.raises(EngineError, match="cut.dump: not the frames of a LAMMPS 'dump local'"):
        dumps.read_contacts(cut)


def test_a_slim_run_is_checked_on_what_it_wrote_and_its_thermo_energy(make_model):
    """health.check_written: the written series finite, and LAMMPS' own total energy (the
    thermo's v_total, every body) within the drift bound; the NaN series are not written,
    not faults."""
    import pandas as pd

    from analysis.errors import RunError
    from analysis.measure import health, observables
    model, traj, series = _soft_run(make_model)
    slim = series.keep(traj)
    energies = observables.energies(model, traj)
    thermo = pd.DataFrame({"time": traj.time_s, "v_elastic": energies["energy_elastic_J"],
                           "v_total": energies["energy_total_J"]})
    health.check_written(model, slim, series, thermo)
    drifted = thermo.assign(v_total=thermo["v_total"] + np.where(
        traj.time_s > 1e-4, 0.02 * health.energy_scale(model), 0.0))  # 2 % over the 1 % bound
    with pytest.raises(RunError, match=r"t = 0\.000101 s .*drifted by 2\.0%"):
        health.check_written(model, slim, series, drifted)
    broken = replace(slim, contact_force_N=slim.contact_force_N.copy())
    broken.contact_force_N[50, series.contacts[-1]] = np.nan
    with pytest.raises(RunError, match=r"t = 5e-05 s .*not finite"):
        health.check_written(model, broken, series, thermo)


def test_the_dump_reader_gives_back_every_printed_double_bit_for_bit(tmp_path):
    """dumps._table on doubles of every magnitude printed at %.17g (LAMMPS' dump format here),
    subnormals, signed zeros and C's non-finite words included: every value back bit for bit.
    A parser that is not correctly rounded misses some: pandas' own before fast_float was off
    by an ulp on ~12 % of long-mantissa values (pandas-dev/pandas#66010)."""
    rng = np.random.default_rng(2006)
    values = np.concatenate([
        rng.uniform(-1.0, 1.0, 30_000) * 10.0 ** rng.integers(-320, 308, 30_000),
        rng.standard_normal(30_000), [0.0, -0.0, 5e-324, -2.2250738585072014e-308,
                                      1.7976931348623157e308, np.nan, np.inf, -np.inf]])
    values = np.concatenate([values, [0.0] * (-values.size % 3)]).reshape(-1, 3)
    path = tmp_path / "numbers.dump"
    path.write_text("".join(" ".join(f"{x:.17g}" for x in row) + " \n" for row in values))
    read = dumps._table(path, path, 3)
    finite = np.isfinite(values)
    assert (read[finite].view(np.int64) == values[finite].view(np.int64)).all()
    np.testing.assert_array_equal(read[~finite], values[~finite])  # nan, inf, -inf
