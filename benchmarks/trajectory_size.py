"""The trajectory file's size: the H5MD file (analysis.engines.trajectory) against the packed
.npz it replaced, on reference runs of real scenes; also its bytes per sampled value (what
analysis.engines.cost's output estimate assumes) and the times to write and read it back.

The packed .npz was Trajectory.save before H5MD: each sampled float64 array's bits XOR the
previous sample's, the bytes grouped by significance, each array a member of a zip deflated
at level 6. It is reproduced here only to measure against (old_npz).

With --layouts, also the sizes of the chunk layout not chosen (analysis.engines.trajectory,
chunk_shape): whole samples in chunks of CHUNK_VALUES values, and of SERIES values (a
series' chunk size), against each body's series in chunks of SERIES samples.

Run: .venv/bin/python benchmarks/trajectory_size.py [SCENE ...] [--layouts] [--all]
     (default: the double container and uniform steel under shock, about 30 s; --all: every
     paper scene and hard case, a few minutes). SCENE: a name in inputs/scenes/ or a path.
"""

import argparse
import sys
import tempfile
import time
import zipfile
from contextlib import contextmanager
from dataclasses import fields
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from analysis import paths  # noqa: E402
from analysis.engines import cost, reference, trajectory  # noqa: E402
from analysis.engines.trajectory import Trajectory  # noqa: E402
from analysis.model import chain  # noqa: E402
from analysis.setup import scenes  # noqa: E402

DEFAULT = ["double_container_solitary", "uniform_steel_shock"]


def old_npz(traj: Trajectory, path: Path) -> None:
    """The packed .npz of the version before H5MD (see the module's docstring)."""
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=6) as zf:
        def put(name, array):
            with zf.open(f"{name}.npy", "w", force_zip64=True) as member:
                np.lib.format.write_array(member, np.asarray(array), allow_pickle=False)
        for f in fields(traj):
            value = getattr(traj, f.name)
            if value is None:
                continue
            if isinstance(value, np.ndarray):
                bits = np.ascontiguousarray(value, dtype=np.float64).view(np.uint64).copy()
                if bits.ndim and bits.shape[0] > 1:
                    bits[1:] ^= bits[:-1].copy()
                put(f"{f.name}.packed", np.ascontiguousarray(bits.reshape(-1).view(np.uint8)
                                                             .reshape(-1, 8).T))
                put(f"{f.name}.shape", np.array(value.shape, dtype=np.int64))
            else:
                put(f.name, value)


def scene_path(name: str) -> Path:
    return Path(name) if name.endswith(".yaml") else paths.scene_file(name)


@contextmanager
def whole_samples(values: int):
    """Trajectory.save storing every chain in chunks of whole samples, about values each."""
    kept = trajectory.SERIES_COLUMNS, trajectory.CHUNK_VALUES
    trajectory.SERIES_COLUMNS, trajectory.CHUNK_VALUES = 0, values
    try:
        yield
    finally:
        trajectory.SERIES_COLUMNS, trajectory.CHUNK_VALUES = kept


def layouts(traj: Trajectory, model, folder: Path) -> dict:
    """Bytes of the file in the layouts not chosen, by the chunk's number of values."""
    sizes = {}
    for values in (trajectory.CHUNK_VALUES, trajectory.SERIES):
        with whole_samples(values):
            traj.save(folder / "layout.h5md", model)
        sizes[values] = (folder / "layout.h5md").stat().st_size
    return sizes


def measure(path: Path, folder: Path, other_layouts: bool) -> dict:
    model = chain.build(scenes.load(path))
    traj = reference.simulate(model)
    old, new = folder / f"{path.stem}.npz", folder / f"{path.stem}.h5md"
    old_npz(traj, old)
    start = time.perf_counter()
    traj.save(new, model)
    written = time.perf_counter() - start
    start = time.perf_counter()
    Trajectory.load(new)
    read = time.perf_counter() - start
    values = cost.sampled_values(model.scene)
    return {"scene": path.stem, "samples": traj.time_s.size, "bodies": model.n_bodies,
            "old": old.stat().st_size, "new": new.stat().st_size,
            "per_value": new.stat().st_size / values, "write_s": written, "read_s": read,
            "layouts": layouts(traj, model, folder) if other_layouts else {}}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenes", nargs="*", help="scene names or files (default: "
                        f"{', '.join(DEFAULT)})")
    parser.add_argument("--all", action="store_true", help="every paper scene and hard case")
    parser.add_argument("--layouts", action="store_true",
                        help="also the sizes with chunks of whole samples")
    args = parser.parse_args()
    names = ([str(p) for p in sorted(paths.SCENES.glob("*.yaml"))]
             + [str(p) for p in sorted((paths.SCENES / "hard").glob("*.yaml"))]
             if args.all else args.scenes or DEFAULT)
    print(f"{'scene':42s} {'samples':>7s} {'bodies':>6s} {'old .npz B':>11s} {'H5MD B':>11s} "
          f"{'H5MD/old':>8s} {'B/value':>7s} {'write s':>7s} {'read s':>6s}")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            r = measure(scene_path(name), Path(tmp), args.layouts)
            rows.append(r)
            print(f"{r['scene']:42s} {r['samples']:7d} {r['bodies']:6d} {r['old']:11d} "
                  f"{r['new']:11d} {r['new'] / r['old']:8.3f} {r['per_value']:7.2f} "
                  f"{r['write_s']:7.3f} {r['read_s']:6.3f}", flush=True)
            for values, size in r["layouts"].items():
                print(f"    whole samples, chunks of {values:6d} values: {size:11d} B "
                      f"({size / r['new']:.3f} x the series layout)", flush=True)
    ratios = [r["new"] / r["old"] for r in rows]
    per_value = [r["per_value"] for r in rows]
    print(f"H5MD/old: {min(ratios):.3f}-{max(ratios):.3f}; H5MD bytes per sampled value: "
          f"{min(per_value):.2f}-{max(per_value):.2f} (analysis.engines.cost assumes "
          f"{cost.TRAJECTORY_BYTES_PER_VALUE})")


if __name__ == "__main__":
    main()
