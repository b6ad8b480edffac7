"""The batched reference kernel: many chains of the same length integrated in one call.

For a search over arrangements (issue 12): every chain has its own masses and contact
stiffnesses, all share the number of bodies, the timestep and the run. Each chain follows
exactly the arithmetic of the single-chain kernel (analysis.engines.reference, velocity
Verlet with the same contact force hertz_force and the same net force, g[i+1] - g[i] + body
force, in the same order), so its numbers are those of
reference.simulate to the last bit; no trajectory is stored. Per chain the kernel returns
(indices as in analysis.model.chain; forces in N, times in s):

- the wall peak: the largest wall force over every step minus its value at t = 0, as
  observables.step_wall_peak gives it from a reference trajectory, and the step it came at;
- the impulse: the trapezoid rule over every step (not over output samples) of the dynamic
  wall force, wall force minus its value at t = 0: dt sum_s (x_{s-1} + x_s)/2, the integral
  metrics.impulse takes over the samples (N s);
- the arrival time: the first time the dynamic wall force reaches a fixed level (N, the same
  for every chain, so arrivals compare across arrangements; metrics.arrival_time's 10 % of
  the first pulse's own peak would need a second pass), linearly interpolated between the
  step before and the step at which it is reached, as metrics._crossing does on samples;
  NaN if never reached;
- the end state: a two-sample Trajectory per chain (t = 0 and the last step), from which the
  energy left in the soft beads is measured by observables (analysis.measure.batch_outcomes).

Layout (measured, benchmarks/batch.py): the chains go in blocks of LANES, each block's state
a structure of arrays with the chain index innermost, so that every loop of a step is one
flat loop over bodies x chains that LLVM vectorises across the chains; numba's prange spreads
the blocks over the cores. (An earlier layout, blocks with a nested lane loop of runtime
length, was slower per core than one chain per loop: LLVM left the short inner loops scalar;
one chain per loop, the previous kernel, ran at 1.02x the single-chain kernel.) This one ran
at 1.5-1.75x the single-chain kernel's bare chain-steps per second on one core and 1.65x the
previous batched kernel's (benchmarks/batch.py 64 3: one process, 64 chains; 1.75x on a quiet
machine, 1.9-2.2x under a load of 5-7, where the single-chain loop suffered more), and at
2.6x (all 64 at once) to 3.5x (calls of 8) the design search's candidates per second of the
single-chain kernel with its samples (benchmarks/design.py 64 3, one thread). The last
block is filled with copies of the last chain, whose results are dropped.
"""

import time
from dataclasses import dataclass

import numba
import numpy as np
from numba import njit, prange

from analysis.engines import reference
from analysis.engines.trajectory import Trajectory
from analysis.model.chain import ChainModel

ARRIVAL_LEVEL_N = 0.1  # N, default level of the dynamic wall force that marks the arrival
CHUNK_STEPS = 200_000  # steps per chain between returns to Python (Ctrl-C; ~0.1-0.3 s)
LANES = 4  # chains per block, the chain index innermost: one AVX2 vector of doubles per row
# (8 and 16 measured no faster, and pad a small call with more copies: benchmarks/batch.py)


@njit(cache=True)
def _advance_block(z, v, kick, dt, contact_length, k, body_force, first, stop, level, wall0, g,
                   tracked, arrival_step):
    """Advance the LANES chains of one block from step `first` to step `stop`, in place.

    Layout (structure of arrays): every per-body array is flat, body-major, chain innermost,
    element i * LANES + lane. z has n + 1 rows, the last a fixed zero (the wall's face), so
    that the wall is contact n - 1 of n: contact_length and k have n rows, the last the bottom
    bead's radius and the wall's stiffness (0 without a wall), and the wall's overlap is
    contact_length - (z[n-1] - 0), the same number as reference's bottom - z[n-1]. v, kick,
    body_force have n rows; g has n + 1 rows as reference._forces fills it (row 0 zero, row
    c + 1 contact c, row n the wall). Each loop of a step is one flat loop over rows x lanes
    reading each array at offsets that are multiples of LANES (a constant), so LLVM sees
    every access to one array as one pointer and vectorises the loop across the chains with
    few enough runtime overlap checks (views of one array at other offsets count as other
    pointers: too many checks, and the loop stays scalar).

    Per chain the arithmetic is that of reference._integrate between two samples, operation
    for operation: hertz_force of the same overlaps, net force g[i+1] - g[i] + body force,
    the closing and next opening half kicks as two additions, the drift; the forces of the
    current state, the opening half kick and drift first, the last step's closing half kick
    alone. tracked[q * LANES + lane], q = 0..5: the largest wall force, its step, the
    trapezoid sum, the previous dynamic wall force, the dynamic wall force before and at the
    arrival; arrival_step[lane] the arrival's step (-1: not yet)."""
    bodies = v.size  # n bodies x LANES
    wall = bodies  # row n of g: the wall force of each lane
    for s in range(first, stop + 1):
        # One pass per step over rows x lanes: row i's contact (with the row below, or the wall)
        # from positions not yet drifted, then body i kicked by it and by row i - 1's, which
        # the previous row computed before drifting; so every force is of the step's
        # positions, as in separate passes (a dependence at distance LANES, which LLVM sees).
        if s == first:  # the forces of the current state: opening half kick and drift
            for j in range(bodies):
                g[j + LANES] = reference.hertz_force(k[j], contact_length[j] - (z[j] - z[j + LANES]))
                v[j] += kick[j] * (g[j + LANES] - g[j] + body_force[j])
                z[j] += dt * v[j]
            continue
        if s == stop:  # the closing half kick alone
            for j in range(bodies):
                g[j + LANES] = reference.hertz_force(k[j], contact_length[j] - (z[j] - z[j + LANES]))
                v[j] += kick[j] * (g[j + LANES] - g[j] + body_force[j])
        else:
            for j in range(bodies):
                g[j + LANES] = reference.hertz_force(k[j], contact_length[j] - (z[j] - z[j + LANES]))
                fj = g[j + LANES] - g[j] + body_force[j]
                v[j] += kick[j] * fj
                v[j] += kick[j] * fj
                z[j] += dt * v[j]
        for lane in range(LANES):  # selects, not branches: the lanes vectorise too
            w = g[wall + lane]
            larger = w > tracked[lane]
            tracked[lane] = w if larger else tracked[lane]
            tracked[LANES + lane] = s if larger else tracked[LANES + lane]
            previous = tracked[3 * LANES + lane]
            x = w - wall0[lane]
            tracked[2 * LANES + lane] += previous + x
            arrives = (arrival_step[lane] < 0.0) & (x >= level)
            arrival_step[lane] = s if arrives else arrival_step[lane]
            tracked[4 * LANES + lane] = previous if arrives else tracked[4 * LANES + lane]
            tracked[5 * LANES + lane] = x if arrives else tracked[5 * LANES + lane]
            tracked[3 * LANES + lane] = x


@njit(cache=True, parallel=True)
def _advance(z, v, kick, dt, contact_length, k, body_force, first, stop, level, wall0, g,
             tracked, arrival_step):
    """_advance_block on every block (first axis of every array), the blocks over the cores."""
    for b in prange(z.shape[0]):
        _advance_block(z[b], v[b], kick[b], dt, contact_length[b], k[b], body_force[b], first,
                       stop, level, wall0[b], g[b], tracked[b], arrival_step[b])


@njit(cache=True)
def _initial_forces(z, v, g, contact_length, k, k_wall, bottom, wall0):
    """The forces of every chain's initial state (one row per chain), g as reference._forces
    fills it, and each chain's wall force at t = 0."""
    for c in range(z.shape[0]):
        wall0[c] = reference._forces(z[c], v[c], contact_length[c], k[c], k_wall[c], bottom[c],
                                     None, 0.0, g[c])[0]


@dataclass(frozen=True, eq=False)
class BatchRun:
    """What the batched kernel returns, one entry per chain in the order given (see the
    module's docstring for each definition)."""

    wall_peak_N: np.ndarray       # largest wall force over every step minus its value at t = 0
    wall_peak_time_s: np.ndarray
    impulse_N_s: np.ndarray       # trapezoid over every step of the dynamic wall force
    arrival_time_s: np.ndarray    # dynamic wall force first reaches arrival_level_N; NaN if never
    arrival_level_N: float
    end_time_s: float             # the last step's time: the run's duration or the stop time
    steps: int
    timestep_s: float
    wall_clock_s: float           # s in the compiled loop
    end: tuple[Trajectory, ...]   # per chain: samples at t = 0 and at end_time_s

    @property
    def chain_steps_per_s(self) -> float:
        return len(self.end) * self.steps / self.wall_clock_s


def _check(models) -> None:
    """The chains must share what one call integrates together."""
    if not models:
        raise ValueError("batch.simulate needs at least one chain model")
    first = models[0]
    for i, model in enumerate(models):
        model.require_elastic("the batched kernel (analysis.engines.batch)",
                              "leave dissipation out of the design search's scenes")
        for what, mine, theirs in (
                ("n_bodies", model.n_bodies, first.n_bodies),
                ("timestep", model.scene.run.timestep, first.scene.run.timestep),
                ("duration", model.scene.run.duration, first.scene.run.duration)):
            if mine != theirs:
                raise ValueError(
                    f"batch.simulate: chain {i} ({model.scene.name}) differs from chain 0 "
                    f"({first.scene.name}) in {what}: {mine} != {theirs}; one call integrates "
                    "chains of the same length, timestep and duration: split the batch")


def simulate(models: list[ChainModel], stop_time_s: float | None = None,
             arrival_level_N: float = ARRIVAL_LEVEL_N, threads: int | None = None) -> BatchRun:
    """Integrate every chain (velocity Verlet at the shared timestep) from its rest state with
    the striker at impact, over the scenes' duration or until stop_time_s (any positive time,
    e.g. 10 ms, the window of the first impact: with gravity the 0.47 g striker strikes again
    after about 16 ms), rounded to whole steps; `threads` cores (default: numba's) share the
    chains."""
    models = list(models)
    _check(models)
    if arrival_level_N <= 0.0:
        raise ValueError(f"arrival_level_N must be positive (N), got {arrival_level_N}")
    run = models[0].scene.run
    dt = run.timestep
    steps = run.steps if stop_time_s is None else round(stop_time_s / dt)
    if steps < 1:
        raise ValueError(f"stop_time_s {stop_time_s} is shorter than one timestep ({dt} s)")
    n, count = models[0].n_bodies, len(models)
    blocks = -(-count // LANES)
    padded = models + [models[-1]] * (blocks * LANES - count)  # the last block filled with
    # copies of the last chain, integrated and discarded
    stack = lambda per_chain: np.ascontiguousarray([per_chain(m) for m in padded])  # noqa: E731
    z, v = stack(lambda m: m.position), stack(lambda m: m.velocity)  # copies: advanced in place
    kick = stack(lambda m: 0.5 * 1.0 * dt / m.mass)  # as reference: 0.5 w dt / m, w = 1
    contact_length = stack(lambda m: m.radius[:-1] + m.radius[1:])
    k = stack(lambda m: m.contact_stiffness)
    bottom = stack(lambda m: m.radius[n - 1])
    # No wall: stiffness 0, whose hertz_force is exactly 0; no body forces: 0, whose addition
    # changes no nonzero force. So one compiled version serves every mix of effects.
    k_wall = stack(lambda m: 0.0 if m.wall is None else m.wall.stiffness)
    body_force = stack(lambda m: np.zeros(n) if m.body_force() is None else m.body_force())
    g = np.zeros((blocks * LANES, n + 1))
    wall0 = np.zeros(blocks * LANES)
    _initial_forces(z, v, g, contact_length, k, k_wall, bottom, wall0)
    start_forces = g  # the kernel advances _lanes' copy of it (g is rebound after it)
    tracked = np.zeros((blocks * LANES, 6))
    tracked[:, 0] = wall0  # the peak starts at the wall force at t = 0, as reference's does
    arrival_step = np.full(blocks * LANES, -1.0)  # a step number (exact in a float), -1: none
    # the kernel's layout: the wall as the last contact, against a fixed zero row of z
    zero = np.zeros((blocks * LANES, 1))
    z_b, v_b, kick_b, length_b, k_b, force_b, wall0_b, g_b, tracked_b, arrival_b = (
        _lanes(x, blocks) for x in (np.hstack([z, zero]), v, kick,
                                    np.hstack([contact_length, bottom[:, None]]),
                                    np.hstack([k, k_wall[:, None]]), body_force, wall0, g,
                                    tracked, arrival_step))

    before = numba.get_num_threads()
    if threads is not None:
        numba.set_num_threads(threads)
    try:
        elapsed, first = 0.0, 0
        while first < steps:
            stop = min(steps, first + CHUNK_STEPS)
            began = time.perf_counter()
            _advance(z_b, v_b, kick_b, dt, length_b, k_b, force_b, first, stop, arrival_level_N,
                     wall0_b, g_b, tracked_b, arrival_b)
            elapsed += time.perf_counter() - began
            first = stop
    finally:
        numba.set_num_threads(before)

    z, v = _chains(z_b, blocks, count, n + 1)[:, :n], _chains(v_b, blocks, count, n)
    g, tracked = _chains(g_b, blocks, count, n + 1), _chains(tracked_b, blocks, count, 6)
    arrival_step, wall0 = arrival_b.reshape(-1)[:count], wall0[:count]
    largest, at = tracked[:, 0], tracked[:, 1].astype(np.int64)
    arrival = np.full(count, np.nan)
    for i in np.flatnonzero(arrival_step >= 0.0):  # metrics._crossing's interpolation, on steps
        s, (low, high) = int(arrival_step[i]), tracked[i, 4:6]
        t_before, t_at = (s - 1) * dt, s * dt
        arrival[i] = t_before + (arrival_level_N - low) / (high - low) * (t_at - t_before)
    ends = _end_trajectories(models, z, v, start_forces, g, steps, dt, largest, at, elapsed)
    return BatchRun(wall_peak_N=largest - wall0, wall_peak_time_s=at * dt,
                    impulse_N_s=0.5 * dt * tracked[:, 2], arrival_time_s=arrival,
                    arrival_level_N=arrival_level_N, end_time_s=steps * dt, steps=steps,
                    timestep_s=dt, wall_clock_s=elapsed, end=ends)


def _lanes(per_chain: np.ndarray, blocks: int) -> np.ndarray:
    """Chains x values (or chains) to the kernel's layout: per block a flat row, value-major,
    chain innermost (element i * LANES + lane)."""
    rows = per_chain.reshape(blocks, LANES, -1)
    return np.ascontiguousarray(rows.transpose(0, 2, 1).reshape(blocks, -1))


def _chains(per_block: np.ndarray, blocks: int, count: int, values: int) -> np.ndarray:
    """_lanes undone: the first `count` chains x `values`."""
    return per_block.reshape(blocks, values, LANES).transpose(0, 2, 1).reshape(-1, values)[:count]


def _end_trajectories(models, z, v, start_forces, end_forces, steps, dt, largest, at, elapsed):
    """Per chain the Trajectory of two samples, t = 0 and the last step (the engine contract of
    analysis.engines.trajectory), for the observables of the end state."""
    ends = []
    for i, model in enumerate(models):
        ends.append(Trajectory(
            engine="reference", time_s=np.array([0.0, steps * dt]),
            position_m=np.stack([model.position, z[i]]),
            velocity_m_s=np.stack([model.velocity, v[i]]),
            contact_force_N=np.stack([start_forces[i, 1:-1], end_forces[i, 1:-1]]),
            wall_force_N=np.array([start_forces[i, -1], end_forces[i, -1]]),
            timestep_s=dt, steps=steps, wall_clock_s=elapsed, wall_force_max_N=float(largest[i]),
            wall_force_max_time_s=float(at[i] * dt)))
    return tuple(ends)

