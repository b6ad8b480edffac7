"""Benchmark: cost and scale of both engines, measured (analysis.engines.scaling).

Prints, in one run:
1. the 33-body paper chain (double container, magnet; its own 2 ms run): reference and
   LAMMPS time per step and their ratio, with and without output (LAMMPS' dumps every 50
   steps; the reference's samples), the dumps' share of LAMMPS' loop, and the share of
   LAMMPS' own extras (render.EXTRAS: the wall force's running maximum, the thermo's energy
   rows, the progress file) in its step without dumps, by LAMMPS' timing breakdown;
2. cost against chain length, N = 32 ... 100 000 beads of the uniform steel chain, in the
   reference and in LAMMPS on 1 and 2 MPI ranks, without output (but LAMMPS' own extras):
   time per step and per body-step, set-up time, peak memory;
3. what dumping costs per output interval in LAMMPS: loop time and bytes per dump frame,
   and the time to read a frame back into a Trajectory.
Step counts shrink as N grows (each run's loop is about half a second; the 2-rank runs take at
most TWO_RANK_STEPS, the dump runs fewer frames past 30 000 beads: dump_frames); the whole
benchmark takes under a minute. Timings on a shared 2-core machine are noisy (another job may
hold a core): each figure is the smallest of --repeats runs.

LAMMPS is always the lammps wheel's (its MPICH runs the 2-rank column): a command of the
user's (GRANULAR_CONTAINERS_LMP) is set aside here, with a line saying so, since its launcher,
not this benchmark, sets its ranks.
Run: .venv/bin/python benchmarks/scale.py [--out scale.csv] [--repeats 3] [--sizes 32 1000]
"""

import argparse
import csv
import os
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from analysis import paths  # noqa: E402
from analysis.engines import scaling  # noqa: E402
from analysis.engines.lammps import render  # noqa: E402
from analysis.files import atomic_write  # noqa: E402
from analysis.setup import scenes  # noqa: E402

SIZES = (32, 100, 1000, 10_000, 100_000)
PAPER_SCENE = "double_container_precompressed_solitary"
MEMORY_LIMIT = 2 * 2**30  # a 100 000-bead chain must run in LAMMPS within this


def lammps_steps(n_beads: int) -> int:
    """About 5e6 body-steps (~0.5 s of LAMMPS' loop), at least 50 and at most 1e5 steps."""
    return max(50, min(100_000, round(5e6 / n_beads / 50) * 50))


# A step on 2 MPI ranks costs at least ~40 us on this machine (MPICH's exchange between the
# ranks, whatever the chain's length): the 2-rank runs take at most this many steps, about a
# second of their loop, where the 1-rank count would take several.
TWO_RANK_STEPS = 20_000


def dump_frames(n_beads: int) -> int:
    """Dump frames in section 3's loop: 10, fewer past 30 000 beads (at most 3e5 body-frames,
    at least 3: reading a frame back costs ~14 us a body, so 10 frames of 100 000 beads would
    take 14 s to read for the same per-frame figure)."""
    return max(3, min(10, 300_000 // n_beads))


def reference_steps(n_beads: int) -> int:
    """About 1e8 body-steps (~0.4 s of the reference's loop), between 1000 and 1e6 steps."""
    return max(1000, min(1_000_000, round(1e8 / n_beads / 1000) * 1000))


def best(measure, repeats: int):
    """The run with the shortest loop among repeats (noise only ever adds time)."""
    return min((measure() for _ in range(repeats)), key=lambda c: c.loop_s)


def lammps(scene, repeats: int, **kw):
    return best(lambda: _lammps_once(scene, **kw), repeats)


def _lammps_once(scene, **kw):
    with tempfile.TemporaryDirectory() as workdir:
        return scaling.measure_lammps(scene, workdir, **kw)


PARTS = ("pair_s", "modify_s", "output_s", "comm_s")  # LAMMPS' timing breakdown in a Cost


def interleaved(scene, repeats: int, variants: list[dict]) -> list:
    """Each variant's (measure_lammps keywords) fastest of repeats LAMMPS runs, the variants
    taking turns so that a busy spell of the machine falls on all of them; each part of the
    loop (PARTS) is its fastest over the runs too (noise only ever adds time, and it may
    fall on another part in each run)."""
    runs = [[_lammps_once(scene, **kw) for kw in variants] for _ in range(repeats)]
    return [replace(min(column, key=lambda c: c.loop_s),
                    **{part: min(getattr(c, part) for c in column) for part in PARTS})
            for column in zip(*runs, strict=True)]


def paper_chain(reference, repeats: int, rows: list) -> None:
    scene = scenes.load(paths.scene_file(PAPER_SCENE))
    every = scene.run.steps_per_output
    bare = scenes.Run(duration=scene.run.duration, timestep=scene.run.timestep,
                      output_interval=scene.run.duration)
    quiet = replace(scene, run=bare)  # samples at the first and the last step only
    ref = best(lambda: reference.measure(scene), repeats)
    ref_bare = best(lambda: reference.measure(quiet), repeats)
    lmp = lammps(scene, repeats)
    lmp_bare, plain = interleaved(scene, repeats, [{"dumps": False},
                                                   {"dumps": False, "extras": ()}])
    for cost in (ref, ref_bare, lmp, lmp_bare, plain):
        rows.append({"section": "paper", **cost.row()})
    print(f"1. Paper chain ({PAPER_SCENE}, {ref.n_bodies} bodies, {ref.steps} steps)")
    print(f"   {'':34s}{'reference':>12s}{'LAMMPS':>12s}{'ratio':>8s}")
    for label, r, m in ((f"output every {every} steps", ref, lmp),
                        ("no dumps (first/last samples)", ref_bare, lmp_bare)):
        print(f"   {label:34s}{r.s_per_step * 1e9:9.1f} ns{m.s_per_step * 1e6:9.2f} us"
              f"{m.s_per_step / r.s_per_step:7.0f}x")
    share = (lmp.loop_s - lmp_bare.loop_s) / lmp.loop_s
    print(f"   LAMMPS dumps: {lmp.output_s / lmp.loop_s:.0%} of the loop by its own 'Output' "
          f"time, {share:.0%} by the difference of the two loops; LAMMPS set-up "
          f"{lmp.setup_s:.2f} s (+ {lmp.render_s:.2f} s rendering), reference "
          f"{ref.setup_s * 1e3:.1f} ms")
    print(f"   LAMMPS loop with dumps: Pair {lmp.pair_s / lmp.loop_s:.0%}, Modify (fixes) "
          f"{lmp.modify_s / lmp.loop_s:.0%}, Output {lmp.output_s / lmp.loop_s:.0%}")
    print_extras(lmp_bare, plain, ref_bare, repeats)


def print_extras(full, plain, ref, repeats: int) -> None:
    """LAMMPS' step without dumps, with and without its own extras, part by part (its timing
    breakdown), beside the reference's step on the same chain."""
    us = 1e6 / full.steps
    print(f"   LAMMPS' own extras ({', '.join(render.EXTRAS)}; no dumps), us per step, each "
          f"part the fastest of {repeats} runs taking turns:")
    print(f"   {'':22s}{'loop':>7s}{'Pair':>7s}{'Modify':>7s}{'Output':>7s}{'other':>7s}"
          f"   (reference {ref.s_per_step * 1e9:.1f} ns per step)")
    for label, c in (("without them", plain), ("with them", full)):
        rest = c.loop_s - c.pair_s - c.modify_s - c.output_s
        print(f"   {label:22s}" + "".join(f"{t * us:7.2f}" for t in (
            c.loop_s, c.pair_s, c.modify_s, c.output_s, rest)))
    extra = full.loop_s - plain.loop_s
    print(f"   the extras: {extra * us:+.2f} us per step, {extra / full.loop_s:.0%} of the step "
          f"with them (Modify: the running maximum and the progress file, "
          f"{(full.modify_s - plain.modify_s) * us:+.2f} us; Output: the energy rows, "
          f"{(full.output_s - plain.output_s) * us:+.2f} us)")


def against_size(reference, sizes, repeats: int, rows: list) -> dict:
    print("\n2. Cost against chain length (uniform steel chain, no output but LAMMPS' extras; "
          "peak = resident memory)")
    print(f"   {'N':>7s} | {'reference':^33s} | {'LAMMPS, 1 rank':^40s} | "
          f"{'LAMMPS, 2 ranks':^26s}")
    print(f"   {'beads':>7s} | {'ns/step':>9s}{'ns/body':>8s}{'set-up':>8s}{'peak':>8s} | "
          f"{'us/step':>9s}{'ns/body':>8s}{'set-up':>8s}{'peak':>8s}{'own':>7s} | "
          f"{'us/step':>9s}{'speed-up':>9s}{'peak':>8s}")
    bare = {}
    for n in sizes:
        ref = best(lambda n=n: reference.measure(
            scaling.uniform_chain(n, reference_steps(n))), repeats)
        scene = scaling.uniform_chain(n, lammps_steps(n))
        one = lammps(scene, repeats, dumps=False)
        two = lammps(scaling.uniform_chain(n, min(lammps_steps(n), TWO_RANK_STEPS)), repeats,
                     dumps=False, ranks=2)
        bare[n] = one
        for cost in (ref, one, two):
            rows.append({"section": "size", **cost.row()})
        mib = 2.0**20
        print(f"   {n:7d} | {ref.s_per_step * 1e9:9.1f}{ref.s_per_step / ref.n_bodies * 1e9:8.2f}"
              f"{ref.setup_s:7.2f}s{ref.peak_rss / mib:7.0f}M | "
              f"{one.s_per_step * 1e6:9.2f}{one.s_per_step / one.n_bodies * 1e9:8.1f}"
              f"{one.setup_s + one.render_s:7.2f}s{one.peak_rss / mib:7.0f}M"
              f"{one.lammps_bytes / mib:6.0f}M | {two.s_per_step * 1e6:9.2f}"
              f"{one.s_per_step / two.s_per_step:8.2f}x{two.peak_rss / mib:7.0f}M")
    print("   (reference: loop in a process of its own, set-up = build + allocate, peak "
          f"includes its {ref.base_rss / mib:.0f} MiB before the run (interpreter, numba); "
          "LAMMPS: set-up = render + start + read + neighbour lists + finish, own = its "
          "'Per MPI rank memory allocation')")
    if max(sizes) >= 100_000:
        big = bare[max(sizes)]
        print(f"   {max(sizes)} beads in LAMMPS: peak {big.peak_rss / 2**30:.2f} GiB "
              f"({'under' if big.peak_rss < MEMORY_LIMIT else 'OVER'} the 2 GiB limit)")
    return bare


def dump_cost(sizes, repeats: int, bare: dict, rows: list) -> None:
    print("\n3. What a dump costs per output interval (LAMMPS, 1 rank, 10 frames in the loop, "
          "fewer past 30 000 beads: dump_frames)")
    print(f"   {'N':>7s} {'every':>7s} {'write/frame':>12s} {'per body':>9s} {'of loop':>8s} "
          f"{'bytes/frame':>12s} {'per body':>9s} {'read/frame':>11s} {'per body':>9s}")
    for n in sizes:
        in_loop = dump_frames(n)
        every = bare[n].steps // in_loop
        # without the thermo's energy rows, which LAMMPS also counts as Output
        cost = lammps(scaling.uniform_chain(n, every * in_loop, output_every=every),
                      repeats, parse=True,
                      extras=[e for e in render.EXTRAS if e != "energy"])
        rows.append({"section": "dumps", **cost.row()})
        frames = cost.outputs   # step 0 (written in the set-up) included
        write = cost.output_s / (frames - 1)  # LAMMPS' own Output time, frames in the loop
        size, read = cost.dump_bytes / frames, cost.parse_s / frames
        print(f"   {n:7d} {every:7d} {write * 1e3:10.3f}ms {write / cost.n_bodies * 1e6:7.2f}us "
              f"{cost.output_s / cost.loop_s:7.0%} {size:12.3g} {size / cost.n_bodies:8.0f}B "
              f"{read * 1e3:9.2f}ms {read / cost.n_bodies * 1e6:7.2f}us")
    print("   (write: LAMMPS' own 'Output' time per frame (both dumps, the per-contact compute "
          "included; run without the energy rows of the thermo, also Output); of loop: at this "
          "interval; read: dumps.parse, MDAnalysis and pandas)")


def positive(text: str) -> int:
    """A whole number of at least 1 (argparse type: a bad one is a one-line usage error)."""
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number of at least 1")
    return value


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="write every measurement as CSV here")
    parser.add_argument("--repeats", type=positive, default=1,
                        help="runs per figure, the fastest kept (default 1; 3 on the paper chain)")
    parser.add_argument("--sizes", type=positive, nargs="+", default=list(SIZES),
                        help=f"chain lengths in beads (default {' '.join(map(str, SIZES))})")
    args = parser.parse_args(argv)
    if os.environ.pop(paths.LMP_VARIABLE, None):
        print(f"{paths.LMP_VARIABLE} set aside: this benchmark times the lammps wheel's LAMMPS")
    rows: list[dict] = []
    with scaling.ReferenceWorker() as reference:  # one process for the reference's runs
        paper_chain(reference, max(3, args.repeats), rows)
        bare = against_size(reference, args.sizes, args.repeats, rows)
    dump_cost(args.sizes, args.repeats, bare, rows)
    if args.out:
        def write(path):
            with open(path, "w", newline="") as fh:
                writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
                writer.writeheader()
                writer.writerows(rows)
        atomic_write(args.out, write)  # a complete file or none (it is a pipeline output)
        print(f"\nwrote {len(rows)} measurements to {args.out}")


if __name__ == "__main__":
    try:
        main()
    except KeyboardInterrupt:  # the worker and LAMMPS, in this process group, end with it
        sys.exit("interrupted")
