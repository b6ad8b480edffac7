"""The batched reference kernel: many chains of the same length integrated in one call.

For a search over arrangements (issue 12): every chain has its own masses and contact
stiffnesses, all share the number of bodies, the timestep and the run. Each chain follows
exactly the arithmetic of the single-chain kernel (analysis.engines.reference, velocity
Verlet with the same force functions hertz_force and net_force), so its numbers are those of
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

Memory layout (the measured choice, benchmarks/batch.py): the state of a block of LANES
chains is an array (n_bodies, LANES) with the chain index innermost, so every loop of a step
runs over contiguous chains and vectorises whatever the chain's own structure; numba's prange
spreads the blocks over the cores. A last, partly filled block is padded with copies of its
last chain, whose results are dropped.
"""

import time
from dataclasses import dataclass

import numba
import numpy as np
from numba import njit, prange

from analysis.engines.reference import hertz_force
from analysis.engines.trajectory import Trajectory
from analysis.model.chain import ChainModel

LANES = 8  # chains per block: one AVX-512 register of float64 (benchmarks/batch.py measures 1-16)
ARRIVAL_LEVEL_N = 0.1  # N, default level of the dynamic wall force that marks the arrival
CHUNK_STEPS = 200_000  # steps per block between returns to Python (Ctrl-C; ~0.1-0.3 s)


@njit(cache=True, inline="always")
def _forces(z, g, contact_length, k, k_wall, bottom):
    """Fill g (n_bodies + 1, lanes) as reference._forces does for each lane: g[c + 1] the force
    of contact c, g[n] the wall force, g[0] = 0 (never written). A chain without a wall has
    k_wall 0, whose hertz_force is exactly 0 at any overlap."""
    n, lanes = z.shape
    for c in range(n - 1):
        for lane in range(lanes):
            g[c + 1, lane] = hertz_force(k[c, lane], contact_length[c, lane]
                                         - (z[c, lane] - z[c + 1, lane]))
    for lane in range(lanes):
        g[n, lane] = hertz_force(k_wall[lane], bottom[lane] - z[n - 1, lane])


@njit(cache=True, inline="always")
def _net_force(g, body_force, i, lane):
    """reference.net_force of one lane: g[i + 1] - g[i] + body_force[i]. A chain without body
    forces has body_force 0, and adding 0.0 changes no nonzero force."""
    return g[i + 1, lane] - g[i, lane] + body_force[i, lane]


@njit(cache=True)
def _advance_block(z, v, g, kick, dt, contact_length, k, k_wall, bottom, body_force, first, stop,
                   level, wall0, largest, at, area, previous, arrival_step, arrival_low,
                   arrival_high):
    """Advance one block from step `first` to step `stop`, (z, v) in place, starting and ending
    after a full step (closing half kick applied), as reference._integrate does between two
    samples: the forces of the current state, the opening half kick and drift, then per step
    the forces and the closing and next opening half kicks fused (two additions, so the bits
    are those of separate kicks) with the drift, the last step's closing half kick alone. The
    tracked quantities (per lane, see the module's docstring) are updated after every step."""
    n, lanes = z.shape
    _forces(z, g, contact_length, k, k_wall, bottom)
    for i in range(n):
        for lane in range(lanes):
            v[i, lane] += kick[i, lane] * _net_force(g, body_force, i, lane)
            z[i, lane] += dt * v[i, lane]
    for s in range(first + 1, stop + 1):
        _forces(z, g, contact_length, k, k_wall, bottom)
        if s == stop:
            for i in range(n):
                for lane in range(lanes):
                    v[i, lane] += kick[i, lane] * _net_force(g, body_force, i, lane)
        else:
            for i in range(n):
                for lane in range(lanes):
                    fi = _net_force(g, body_force, i, lane)
                    v[i, lane] += kick[i, lane] * fi
                    v[i, lane] += kick[i, lane] * fi
                    z[i, lane] += dt * v[i, lane]
        for lane in range(lanes):
            wall = g[n, lane]
            if wall > largest[lane]:
                largest[lane], at[lane] = wall, s
            x = wall - wall0[lane]
            area[lane] += previous[lane] + x
            if arrival_step[lane] < 0 and x >= level:
                arrival_step[lane] = s
                arrival_low[lane], arrival_high[lane] = previous[lane], x
            previous[lane] = x


@njit(cache=True, parallel=True)
def _advance(z, v, g, kick, dt, contact_length, k, k_wall, bottom, body_force, first, stop,
             level, wall0, largest, at, area, previous, arrival_step, arrival_low, arrival_high):
    """_advance_block on every block (first axis of every array), the blocks over the cores."""
    for b in prange(z.shape[0]):
        _advance_block(z[b], v[b], g[b], kick[b], dt, contact_length[b], k[b], k_wall[b],
                       bottom[b], body_force[b], first, stop, level, wall0[b], largest[b], at[b],
                       area[b], previous[b], arrival_step[b], arrival_low[b], arrival_high[b])


@njit(cache=True)
def _initial_forces(z, g, contact_length, k, k_wall, bottom):
    for b in range(z.shape[0]):
        _forces(z[b], g[b], contact_length[b], k[b], k_wall[b], bottom[b])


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
        for what, mine, theirs in (
                ("n_bodies", model.n_bodies, first.n_bodies),
                ("timestep", model.scene.run.timestep, first.scene.run.timestep),
                ("duration", model.scene.run.duration, first.scene.run.duration)):
            if mine != theirs:
                raise ValueError(
                    f"batch.simulate: chain {i} ({model.scene.name}) differs from chain 0 "
                    f"({first.scene.name}) in {what}: {mine} != {theirs}; one call integrates "
                    "chains of the same length, timestep and duration: split the batch")


def _blocks(values: list[np.ndarray], lanes: int) -> np.ndarray:
    """Per-chain arrays (each of the same shape) as (blocks, *shape, lanes), chain innermost,
    the last block padded with copies of the last chain."""
    padded = values + [values[-1]] * (-len(values) % lanes)
    stacked = np.stack(padded, axis=-1)  # (*shape, chains)
    shape = stacked.shape[:-1]
    blocks = stacked.reshape(*shape, -1, lanes)
    return np.ascontiguousarray(np.moveaxis(blocks, -2, 0))


def _chains(blocked: np.ndarray, count: int) -> np.ndarray:
    """Inverse of _blocks: (chains, *shape), the padding dropped."""
    moved = np.moveaxis(blocked, 0, -2)
    return np.moveaxis(moved.reshape(*moved.shape[:-2], -1), -1, 0)[:count]


def simulate(models: list[ChainModel], stop_time_s: float | None = None,
             arrival_level_N: float = ARRIVAL_LEVEL_N, lanes: int = LANES,
             threads: int | None = None) -> BatchRun:
    """Integrate every chain (velocity Verlet at the shared timestep) from its rest state with
    the striker at impact, over the scenes' duration or until stop_time_s (any positive time,
    e.g. 10 ms, the window of the first impact: with gravity the 0.47 g striker strikes again
    after about 16 ms), rounded to whole steps; threads (default: numba's) cores share the
    blocks of `lanes` chains."""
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
    z = _blocks([m.position.copy() for m in models], lanes)
    v = _blocks([m.velocity.copy() for m in models], lanes)
    kick = _blocks([0.5 * 1.0 * dt / m.mass for m in models], lanes)  # as reference: 0.5 w dt / m
    contact_length = _blocks([m.radius[:-1] + m.radius[1:] for m in models], lanes)
    k = _blocks([m.contact_stiffness for m in models], lanes)
    bottom = _blocks([np.array(m.radius[n - 1]) for m in models], lanes)
    k_wall = _blocks([np.array(0.0 if m.wall is None else m.wall.stiffness) for m in models],
                     lanes)
    body_force = _blocks([np.zeros(n) if m.body_force() is None else m.body_force()
                          for m in models], lanes)
    g = np.zeros((z.shape[0], n + 1, lanes))
    _initial_forces(z, g, contact_length, k, k_wall, bottom)
    start_forces = g.copy()
    wall0 = g[:, n, :].copy()
    largest, at = wall0.copy(), np.zeros(wall0.shape, dtype=np.int64)
    area, previous = np.zeros(wall0.shape), np.zeros(wall0.shape)
    arrival_step = np.full(wall0.shape, -1, dtype=np.int64)
    arrival_low, arrival_high = np.zeros(wall0.shape), np.zeros(wall0.shape)

    before = numba.get_num_threads()
    if threads is not None:
        numba.set_num_threads(threads)
    try:
        elapsed, first = 0.0, 0
        while first < steps:
            stop = min(steps, first + CHUNK_STEPS)
            began = time.perf_counter()
            _advance(z, v, g, kick, dt, contact_length, k, k_wall, bottom, body_force, first,
                     stop, arrival_level_N, wall0, largest, at, area, previous, arrival_step,
                     arrival_low, arrival_high)
            elapsed += time.perf_counter() - began
            first = stop
    finally:
        numba.set_num_threads(before)

    wall0_c, largest_c, at_c = (_chains(a, count) for a in (wall0, largest, at))
    step_c, low_c, high_c = (_chains(a, count) for a in (arrival_step, arrival_low, arrival_high))
    arrival = np.full(count, np.nan)
    for i in np.flatnonzero(step_c >= 0):  # metrics._crossing's interpolation, on steps
        t_before, t_at = (step_c[i] - 1) * dt, step_c[i] * dt
        arrival[i] = t_before + (arrival_level_N - low_c[i]) / (high_c[i] - low_c[i]) * (t_at - t_before)
    ends = _end_trajectories(models, _chains(z, count), _chains(v, count),
                             _chains(start_forces, count), _chains(g, count), steps, dt,
                             largest_c, at_c, elapsed)
    return BatchRun(wall_peak_N=largest_c - wall0_c, wall_peak_time_s=at_c * dt,
                    impulse_N_s=0.5 * dt * _chains(area, count), arrival_time_s=arrival,
                    arrival_level_N=arrival_level_N, end_time_s=steps * dt, steps=steps,
                    timestep_s=dt, wall_clock_s=elapsed, end=ends)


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

