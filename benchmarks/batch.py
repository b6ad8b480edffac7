"""Benchmark: throughput of the batched reference kernel against the single-chain kernel.

On random arrangements of 22 steel + 10 PTFE beads (the double container's striker, drop,
gravity, wall and run), prints chain-steps per second of
- the single-chain kernel in a loop over the chains: reference._integrate with one sample at
  the end (its bare step, no output), and reference.simulate as a run uses it (samples every
  output interval, trajectory not kept);
- the batched kernel (analysis.engines.batch: wall peak, impulse, arrival, end state), on 1
  and (unless NUMBA_NUM_THREADS=1) on 2 threads;
each the best and the median of `repeats` calls (the machine is shared: the best is the least
disturbed), and the ratios of the bests to the single-chain kernel's.
Run: .venv/bin/python benchmarks/batch.py [chains] [repeats]."""

import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numba  # noqa: E402
import numpy as np  # noqa: E402

from analysis import paths  # noqa: E402
from analysis.engines import batch, reference  # noqa: E402
from analysis.model import chain  # noqa: E402
from analysis.setup import scenes  # noqa: E402
from analysis.setup.scenes import Section  # noqa: E402


def arrangements(count: int, steel: int = 22, ptfe: int = 10, seed: int = 12) -> list:
    """count ChainModels: random orders of the beads of the double container's scene."""
    base = scenes.load(paths.scene_file("double_container_solitary"))
    kinds = {s.material.name: s for s in base.chain}
    rng = np.random.default_rng(seed)
    models = []
    for i in range(count):
        order = rng.permutation(["steel316"] * steel + ["ptfe"] * ptfe)
        runs, start = [], 0
        for j in range(1, order.size + 1):  # runs of like beads become sections
            if j == order.size or order[j] != order[start]:
                runs.append(replace(kinds[order[start]], count=j - start))
                start = j
        assert all(isinstance(r, Section) for r in runs)
        models.append(chain.build(replace(base, name=f"random_{i}", chain=tuple(runs))))
    return models


def bare_single(model):
    """The single-chain kernel's arguments for one sample at the end (no output in the loop)."""
    return ((*reference.kernel_arguments(model), np.ones(1)), model.scene.run.steps,
            model.n_bodies)


def single_loop(models) -> float:
    start = time.perf_counter()
    for model in models:
        fixed, steps, n = bare_single(model)
        reference._integrate(model.position.copy(), model.velocity.copy(), np.zeros(n),
                             np.zeros(n + 1), *fixed, 1, 2, steps, np.zeros(3), 1,
                             np.empty((1, n)), np.empty((1, n)), np.empty((1, n - 1)), np.empty(1),
                             np.empty(1))
    return time.perf_counter() - start


def simulate_loop(models) -> float:
    return sum(reference.simulate(m, keep_trajectory=False).wall_clock_s for m in models)


def measure(label, call, chain_steps, repeats, baseline=None):
    call()  # compile or load, warm up
    rates = [chain_steps / call() for _ in range(repeats)]
    best, median = max(rates), statistics.median(rates)
    ratio = f"  x{best / baseline:5.2f} single" if baseline else ""
    print(f"{label:<44} best {best / 1e6:7.2f} M  median {median / 1e6:7.2f} M chain-steps/s{ratio}")
    return best


def main(count: int = 64, repeats: int = 7) -> None:
    models = arrangements(count)
    steps = models[0].scene.run.steps
    chain_steps = count * steps
    print(f"{count} random arrangements of 22 steel + 10 PTFE, {models[0].n_bodies} bodies, "
          f"{steps} steps each; {repeats} calls per variant; {numba.config.NUMBA_NUM_THREADS} "
          f"threads available")
    reference.load_kernel()
    base = measure("single-chain kernel, loop (bare step)", lambda: single_loop(models), chain_steps,
                   repeats)
    measure("reference.simulate, loop (samples, not kept)", lambda: simulate_loop(models),
            chain_steps, repeats, base)
    for threads in range(1, min(2, numba.config.NUMBA_NUM_THREADS) + 1):  # NUMBA_NUM_THREADS=1: one
        measure(f"batch kernel, {threads} thread(s)",
                lambda t=threads: batch.simulate(models, threads=t).wall_clock_s,
                chain_steps, repeats, base)


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:]))
