"""Benchmark: candidates of the design search simulated per second, on one core.

Random arrangements of the default study's inventory (inputs/studies/design.yaml: 22 steel +
10 PTFE, the solitary loading: the double container's striker, drop, gravity and wall, the
10 ms window at 50 ns) evaluated as the search evaluates them (analysis.studies.design.search
.Evaluator: each candidate's model built, the batched kernel, its measures), handed over
- all at once (an exhaustive batch, a polish's neighbourhood),
- in calls of 8 (one sweep of the default study's 8 tempering replicas),
- one at a time (a single-chain annealing proposal: a block of the kernel's lanes holding
  one chain and copies),
beside the single-chain kernel (reference.simulate, trajectory not kept) on the same
candidates. Prints candidates per second of the evaluation and of the kernel alone, each the
best of `repeats` (the machine is shared: the best is the least disturbed), the ratios to the
single-chain kernel's, and the load average (`uptime`) beside the absolute figures.
Run: NUMBA_NUM_THREADS=1 .venv/bin/python benchmarks/design.py [candidates] [repeats]."""

import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from analysis import paths  # noqa: E402
from analysis.engines import reference  # noqa: E402
from analysis.studies.design import search  # noqa: E402
from analysis.studies.design import space as design  # noqa: E402

LOADING = "solitary"


def evaluator_rate(config, orders, per_call: int, repeats: int) -> tuple[float, float]:
    """The best (candidates per s of evaluation, per s of kernel) over repeats, calls of
    per_call candidates, one thread."""
    best = (0.0, 0.0)
    for _ in range(repeats):
        evaluate = search.Evaluator(config, LOADING, threads=1)
        for first in range(0, len(orders), per_call):
            evaluate(orders[first:first + per_call])
        best = max(best, (evaluate.simulated / evaluate.evaluate_s,
                          evaluate.simulated / evaluate.kernel_s))
    return best


def single_chain_rate(config, orders, repeats: int) -> tuple[float, float]:
    """The best (candidates per s, models built and run; per s of the kernel alone) of the
    single-chain kernel over repeats."""
    best = (0.0, 0.0)
    for _ in range(repeats):
        began, kernel = time.perf_counter(), 0.0
        for order in orders:
            model = design.models(config, LOADING, design.scene_of(config, LOADING, order))[0]
            kernel += reference.simulate(model, keep_trajectory=False).wall_clock_s
        best = max(best, (len(orders) / (time.perf_counter() - began), len(orders) / kernel))
    return best


def main(count: int = 64, repeats: int = 3) -> None:
    config = design.load_config(paths.DESIGN_STUDY)
    rng = np.random.default_rng(7)
    orders = list(dict.fromkeys(search.random_order(rng, config["stiff"].count,
                                                    config["soft"].count, True)
                                for _ in range(count)))
    print(f"{len(orders)} random arrangements, the {LOADING} loading "
          f"({config['loadings'][LOADING]['base'].run.steps} steps each), one thread, best of "
          f"{repeats}; load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    evaluator_rate(config, orders[:8], 8, 1)  # compile or load, warm up
    single_chain_rate(config, orders[:1], 1)
    base = single_chain_rate(config, orders, repeats)
    print(f"{'single-chain kernel, one at a time':<40} {base[0]:7.1f} candidates/s "
          f"({base[1]:7.1f} in the kernel alone)")
    for label, per_call in (("batched, all at once", len(orders)), ("batched, calls of 8", 8),
                            ("batched, one at a time", 1)):
        rate = evaluator_rate(config, orders, per_call, repeats)
        print(f"{label:<40} {rate[0]:7.1f} candidates/s ({rate[1]:7.1f} in the kernel alone)"
              f"  x{rate[0] / base[0]:5.2f} / x{rate[1] / base[1]:5.2f} single-chain")


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:]))
