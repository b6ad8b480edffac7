"""The reference integrator: velocity Verlet on the 1-D chain with zero-tension Hertz contacts.

Independent of LAMMPS, it exists to check it. The state is a few arrays (SI units):
z (m) and v (m/s) of every body, f (N) the force on every body. One step is the
velocity-Verlet update of Swope et al., J. Chem. Phys. 76, 637 (1982), the same scheme
as LAMMPS' fix nve:  v += dt/2 f/m;  z += dt v;  f = F(z);  v += dt/2 f/m; or a symmetric
composition of such substeps (SUBSTEPS: the fourth-order triple jump). The largest wall
force over every step is tracked inside the loop.
The time loop runs in a numba-compiled function (cached on disk), in chunks of
CHUNK_STEPS steps: no Python per step.
"""

import time
from collections.abc import Callable
from functools import cache

import numpy as np
from numba import njit

from analysis.engines.trajectory import Trajectory
from analysis.model.chain import ChainModel


@njit(cache=True, inline="always")
def hertz_force(k, delta):
    """Zero-tension Hertz law F = k delta^(3/2) for delta > 0, else 0 (N)."""
    d = max(delta, 0.0)  # branch-free, so the contact loop vectorises
    return k * d * np.sqrt(d)


@njit(cache=True)
def _forces(z, contact_length, k, has_wall, k_wall, bottom_radius, has_body_force, body_force,
            f, contact_force):
    """Fill contact_force (per contact) and f (net force on each body); return the wall force.

    contact_length[c] = radius[c] + radius[c+1]: delta_c = contact_length[c] - (z[c] - z[c+1])."""
    n = z.size
    for c in range(n - 1):
        contact_force[c] = hertz_force(k[c], contact_length[c] - (z[c] - z[c + 1]))
    wall = hertz_force(k_wall, bottom_radius - z[n - 1]) if has_wall else 0.0
    f[0] = contact_force[0]
    for i in range(1, n - 1):
        f[i] = contact_force[i] - contact_force[i - 1]
    f[n - 1] = wall - contact_force[n - 2]
    if has_body_force:
        for i in range(n):
            f[i] += body_force[i]
    return wall


# Substep weights of each integrator, in units of dt: one velocity-Verlet step of w dt per
# weight. The triple jump (Yoshida, Phys. Lett. A 150, 262 (1990); Forest and Ruth, Physica
# D 43, 105 (1990)) composes three of them into a symmetric fourth-order symplectic step.
_CBRT2 = 2.0 ** (1.0 / 3.0)
SUBSTEPS = {"verlet": (1.0,),
            "yoshida4": (1.0 / (2.0 - _CBRT2), -_CBRT2 / (2.0 - _CBRT2), 1.0 / (2.0 - _CBRT2))}


@njit(cache=True)
def _integrate(z, v, f, fc, mass, radius, k, has_wall, k_wall, has_body_force, body_force,
               dt, weights, first, stop, steps_per_sample, peak, out_z, out_v, out_fc, out_fw):
    """Advance (z, v) in place, with f and fc the forces of the current state, recording
    samples first..stop-1 (steps_per_sample steps apart); sample 0 is the initial state.

    Each step is one velocity-Verlet substep of w dt per weight. peak = [largest wall force,
    the step it came at] over every step so far, updated in place (held in locals within the
    loop: writing the array every step would cost a quarter of the step)."""
    n = z.size
    contact_length = radius[:-1] + radius[1:]
    bottom = radius[n - 1]
    kick = np.empty((weights.size, n))  # half kick of each substep: w dt / (2 m)
    for j in range(weights.size):
        kick[j] = 0.5 * weights[j] * dt / mass
    drift = weights * dt
    wall = _forces(z, contact_length, k, has_wall, k_wall, bottom, has_body_force, body_force,
                   f, fc)
    if first == 0:
        out_z[0], out_v[0], out_fc[0], out_fw[0] = z, v, fc, wall
        peak[0], peak[1] = wall, 0.0
        first = 1
    largest, at = peak[0], peak[1]
    step = (first - 1) * steps_per_sample
    for s in range(first, stop):
        for _ in range(steps_per_sample):
            for j in range(weights.size):
                d = drift[j]
                for i in range(n):
                    v[i] += kick[j, i] * f[i]
                    z[i] += d * v[i]
                wall = _forces(z, contact_length, k, has_wall, k_wall, bottom, has_body_force,
                               body_force, f, fc)
                for i in range(n):
                    v[i] += kick[j, i] * f[i]
            step += 1
            if wall > largest:
                largest, at = wall, step
        out_z[s], out_v[s], out_fc[s], out_fw[s] = z, v, fc, wall
    peak[0], peak[1] = largest, at


@cache
def _load_kernel() -> None:
    """Call the kernel once on a 2-body problem of the same types, so numba loads (or
    compiles) it before the timed run: wall_clock_s then measures the integration alone."""
    two, one = np.ones(2), np.ones(1)
    _integrate(two.copy(), two.copy(), np.zeros(2), np.zeros(1), two, two, one, False, 0.0, False,
               two, 1e-9, np.ones(1), 0, 1, 1, np.zeros(2), np.empty((1, 2)), np.empty((1, 2)),
               np.empty((1, 1)), np.empty(1))


CHUNK_STEPS = 2_000_000  # steps between returns to Python (~0.15 s): Ctrl-C, checks, progress


def simulate(model: ChainModel, on_chunk: Callable[[Trajectory, int], None] | None = None,
             integrator: str = "verlet") -> Trajectory:
    """Integrate the model over its scene's run with one of SUBSTEPS' integrators; samples
    every output interval.

    The loop returns to Python every CHUNK_STEPS steps (so Ctrl-C stops it within a fraction
    of a second) and calls on_chunk(trajectory so far, index of its first new sample): a
    check that raises stops the run there."""
    run = model.scene.run
    n_samples = run.steps // run.steps_per_output + 1
    n = model.n_bodies
    out_z, out_v = np.empty((n_samples, n)), np.empty((n_samples, n))
    out_fc, out_fw = np.empty((n_samples, n - 1)), np.empty(n_samples)
    wall = model.wall
    body_force = model.body_force()
    z, v, f, fc = model.position.copy(), model.velocity.copy(), np.zeros(n), np.zeros(n - 1)
    fixed = (model.mass, model.radius, model.contact_stiffness, wall is not None,
             wall.stiffness if wall else 0.0, body_force is not None,
             body_force if body_force is not None else np.zeros(n), run.timestep)
    weights = np.array(SUBSTEPS[integrator])
    peak = np.zeros(2)
    steps = np.arange(n_samples) * run.steps_per_output
    per_chunk = max(1, CHUNK_STEPS // run.steps_per_output)

    def so_far(stop, elapsed):
        return Trajectory(engine="reference", time_s=steps[:stop] * run.timestep,
                          position_m=out_z[:stop], velocity_m_s=out_v[:stop],
                          contact_force_N=out_fc[:stop], wall_force_N=out_fw[:stop],
                          timestep_s=run.timestep, steps=int(steps[stop - 1]),
                          wall_clock_s=elapsed, wall_force_max_N=float(peak[0]),
                          wall_force_max_time_s=float(peak[1] * run.timestep),
                          integrator=integrator)

    _load_kernel()
    elapsed, first = 0.0, 0
    while first < n_samples:
        stop = min(n_samples, first + per_chunk)
        start = time.perf_counter()
        _integrate(z, v, f, fc, *fixed, weights, first, stop, run.steps_per_output, peak,
                   out_z, out_v, out_fc, out_fw)
        elapsed += time.perf_counter() - start
        if on_chunk is not None:
            on_chunk(so_far(stop, elapsed), first)
        first = stop
    return so_far(n_samples, elapsed)
