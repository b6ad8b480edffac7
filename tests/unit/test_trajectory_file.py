"""The trajectory file (analysis.engines.trajectory): H5MD 1.1 that reads back bit for bit,
that MDAnalysis opens (by the snippet docs/formats.md gives, run here as written), chunked by
samples, and that refuses a file it did not write in one line."""

import re
from dataclasses import fields, replace

import h5py
import numpy as np
import pytest

from analysis import paths, provenance
from analysis.engines import reference, trajectory
from analysis.engines.trajectory import SAMPLED, Trajectory
from analysis.errors import InputError
from tests.helpers import run_cli, scene_data, write_scene

FORMATS = (paths.REPO / "docs/formats.md").read_text()
SECTION = FORMATS[FORMATS.index("## A trajectory file"):]
SECTION = SECTION[:SECTION.index("\n## ", 1)]
# Where the docs' snippets read the file, relative to the folder they run in.
DOCS_PATH = "results/double_container_solitary/reference/trajectory.h5md"


def damped_run(make_model):
    """A short damped run on a wall under gravity: every field of a Trajectory is filled."""
    model = make_model(wall={"material": "steel316"}, gravity=9.81,
                       dissipation={"law": "viscoelastic", "coefficient": 1.278e8},
                       chain=[{"material": "steel316", "count": 3},
                              {"material": "ptfe", "count": 2}])
    return model, reference.simulate(model)


def same(a: Trajectory, b: Trajectory) -> bool:
    """Every field equal, arrays bit for bit (float64, same shape)."""
    for f in fields(Trajectory):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            if not (isinstance(y, np.ndarray) and x.dtype == y.dtype and x.shape == y.shape
                    and np.array_equal(x.view(np.uint64), y.view(np.uint64))):
                return False
        elif x != y:
            return False
    return True


def test_a_trajectory_reads_back_bit_for_bit(make_model, tmp_path):
    model, traj = damped_run(make_model)
    assert traj.dissipated_J is not None
    traj.save(tmp_path / "damped.h5md", model)
    assert same(Trajectory.load(tmp_path / "damped.h5md"), traj)
    # An engine that gives no dissipated energy (LAMMPS, elastic contacts): absent, None again.
    # The values below have every bit of the mantissa set, which a rounding would lose.
    bits = np.nextafter(traj.position_m, np.inf)
    lammps = replace(traj, engine="lammps", dissipated_J=None, position_m=bits,
                     wall_clock_s=1.0 / 3.0, steps=traj.steps + 1)
    lammps.save(tmp_path / "lammps.h5md", model)
    read = Trajectory.load(tmp_path / "lammps.h5md")
    assert read.dissipated_J is None and same(read, lammps)


def test_the_file_is_h5md_with_units_topology_and_shared_clocks(make_model, tmp_path):
    model, traj = damped_run(make_model)
    traj.save(tmp_path / "t.h5md", model)
    n, bodies = traj.time_s.size, model.n_bodies
    with h5py.File(tmp_path / "t.h5md") as f:
        assert list(f["h5md"].attrs["version"]) == [1, 1]
        assert f["h5md/author"].attrs["name"]
        assert f["h5md/creator"].attrs["name"] == b"granular-containers"
        assert f["h5md/creator"].attrs["version"] == provenance.package_version().encode()
        assert list(f["h5md/modules/units"].attrs["version"]) == [1, 0]
        box = f["particles/chain/box"]
        assert box.attrs["dimension"] == 3 and list(box.attrs["boundary"]) == [b"none"] * 3
        position = f["particles/chain/position/value"]
        assert position.shape == (n, bodies, 3) and position.dtype == np.float64
        assert not position[:, :, :2].any()  # the chain is along z
        for name, (element, unit) in SAMPLED.items():
            value = f[f"{element}/value"]
            assert value.attrs["unit"] == unit, name
            assert value.compression == "gzip" and value.shuffle, name
            # one clock for every element: hard links to the same datasets
            assert f[f"{element}/time"] == f["particles/chain/position/time"], name
            assert f[f"{element}/step"] == f["particles/chain/position/step"], name
        assert f["particles/chain/position/time"].attrs["unit"] == "s"
        np.testing.assert_array_equal(f["particles/chain/position/step"][:],
                                      np.rint(traj.time_s / traj.timestep_s))
        assert f["particles/chain/mass"].attrs["unit"] == "kg"
        np.testing.assert_array_equal(f["particles/chain/mass"][:], model.mass)
        np.testing.assert_array_equal(f["particles/chain/radius"][:], model.radius)
        materials = f["particles/chain/species"].attrs["materials"].astype(str)
        assert [materials[s] for s in f["particles/chain/species"][:]] == list(model.material)
        contacts = f["connectivity/contacts"]
        assert f[contacts.attrs["particles_group"]] == f["particles/chain"]
        np.testing.assert_array_equal(contacts[:], [[c, c + 1] for c in range(bodies - 1)])
        assert f["parameters/scene"].asstr()[()] == model.scene.name
        assert f["parameters/timestep"].attrs["unit"] == "s"
        assert f["parameters/wall_force_max"].attrs["unit"] == "N"


def test_the_formats_page_names_every_object_of_the_file(make_model, tmp_path):
    model, traj = damped_run(make_model)
    traj.save(tmp_path / "t.h5md", model)
    names = []
    with h5py.File(tmp_path / "t.h5md") as f:
        f.visit(names.append)
    # each object by its last part, under its group, as the page's tree shows it
    missing = [n for n in names if not re.search(rf"\b{re.escape(n.split('/')[-1])}\b", SECTION)]
    assert not missing, f"docs/formats.md's trajectory section does not name: {missing}"


def still_run(model, samples: int) -> Trajectory:
    """The model at rest for that many samples (every 0.1 us): only the layout matters."""
    n = model.n_bodies
    return Trajectory(engine="reference", time_s=np.arange(samples) * 1e-7,
                      position_m=np.zeros((samples, n)) + model.position,
                      velocity_m_s=np.zeros((samples, n)), contact_force_N=np.zeros((samples, n - 1)),
                      wall_force_N=np.zeros(samples), timestep_s=1e-8, steps=(samples - 1) * 10,
                      wall_clock_s=0.0, wall_force_max_N=0.0, wall_force_max_time_s=0.0)


@pytest.mark.parametrize("beads", [100, 400])
def test_a_sample_is_read_from_a_few_chunks_and_x_y_take_no_space(make_model, tmp_path, beads):
    model = make_model(chain=[{"material": "steel316", "count": beads}])
    samples, bodies = 20_001, beads + 1
    still_run(model, samples).save(tmp_path / "t.h5md", model)
    with h5py.File(tmp_path / "t.h5md") as f:
        for name in ("position", "velocity"):
            value = f[f"particles/chain/{name}/value"]
            frames, columns, axes = value.chunks
            assert axes == 1 and frames < samples
            if bodies <= trajectory.SERIES_COLUMNS:  # each body's series: a sample is a chunk of each
                assert (frames, columns) == (trajectory.SERIES, 1)
            else:  # whole samples: one chunk holds a sample
                assert columns == bodies and frames * bodies <= trajectory.CHUNK_VALUES
            # only z is written: HDF5 stores no chunk of x or y and reads them as 0
            assert value.id.get_num_chunks() == -(-samples // frames) * (bodies // columns)
            assert not value[samples // 2, :, :2].any()


def test_mdanalysis_opens_the_file_by_the_formats_page_snippets(make_model, tmp_path, monkeypatch,
                                                                 capsys):
    model, traj = damped_run(make_model)
    target = tmp_path / DOCS_PATH
    target.parent.mkdir(parents=True)
    traj.save(target, model)
    monkeypatch.chdir(tmp_path)
    blocks = re.findall(r"```python\n(.*?)```", SECTION, re.S)
    assert len(blocks) == 2, "the section's two snippets: h5py, then MDAnalysis"
    for block in blocks:
        assert DOCS_PATH in block
    exec(compile(blocks[0], "docs/formats.md (h5py)", "exec"), {})
    namespace = {}
    exec(compile(blocks[1], "docs/formats.md (MDAnalysis)", "exec"), namespace)
    assert capsys.readouterr().out  # both print what they read
    u = namespace["u"]
    assert u.atoms.n_atoms == model.n_bodies and u.trajectory.n_frames == traj.time_s.size
    np.testing.assert_array_equal(u.atoms.masses, model.mass)
    assert u.trajectory.units == {"time": "s", "length": "m", "velocity": "m/s", "force": None}
    for ts in u.trajectory[::7]:
        i = ts.frame
        assert ts.time == traj.time_s[i]  # float64, exact
        # MDAnalysis holds positions and velocities as float32: the float64 values rounded
        # to nearest, exactly what numpy's cast gives
        np.testing.assert_array_equal(ts.positions[:, 2], traj.position_m[i].astype(np.float32))
        np.testing.assert_array_equal(ts.velocities[:, 2], traj.velocity_m_s[i].astype(np.float32))
        assert not ts.positions[:, :2].any() and not ts.velocities[:, :2].any()
        # the observables come as the frame's data, float64, exact
        np.testing.assert_array_equal(ts.data["contact_force"], traj.contact_force_N[i])
        assert ts.data["wall_force"] == traj.wall_force_N[i]
        assert ts.data["dissipated_energy"] == traj.dissipated_J[i]


def test_a_file_it_did_not_write_is_refused_in_one_line(make_model, tmp_path):
    model, traj = damped_run(make_model)
    old = tmp_path / "trajectory.npz"  # the format before H5MD
    np.savez(old, time_s=traj.time_s)
    with pytest.raises(InputError, match=r"trajectory\.npz: .*cannot be read as HDF5.*; fix: rerun"):
        Trajectory.load(old)
    other = tmp_path / "other.h5"  # HDF5, not ours
    with h5py.File(other, "w") as f:
        f["x"] = 1.0
    with pytest.raises(InputError, match=r"other\.h5: /h5md/modules/granular_containers: missing"):
        Trajectory.load(other)
    newer = tmp_path / "newer.h5md"
    traj.save(newer, model)
    with h5py.File(newer, "r+") as f:
        f["h5md/modules/granular_containers"].attrs["version"] = np.array([2, 0], np.int32)
    with pytest.raises(InputError, match=r"newer\.h5md: .*layout version 2, this version reads 1"):
        Trajectory.load(newer)
    # on the command line: status 2 and that one line, no traceback
    scene = write_scene(tmp_path, scene_data())
    result = run_cli("signals", scene, old, "--out", tmp_path / "out")
    assert result.returncode == 2, result.stderr
    assert result.stderr.count("\n") == 1 and "trajectory.npz" in result.stderr


def test_the_formats_page_states_the_chunking_the_writer_uses():
    words = " ".join(SECTION.split())
    assert f"up to {trajectory.SERIES_COLUMNS} bodies" in words
    assert f"chunks of {trajectory.SERIES} samples" in words


def test_a_damaged_file_missing_an_object_of_the_layout_is_one_line(make_model, tmp_path):
    model, traj = damped_run(make_model)
    path = tmp_path / "t.h5md"
    traj.save(path, model)
    with h5py.File(path, "a") as f:
        del f["parameters/steps"]
    with pytest.raises(InputError, match=r"t\.h5md: .*missing.*; fix: rerun") as error:
        Trajectory.load(path)
    assert "\n" not in str(error.value)
