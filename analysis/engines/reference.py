"""The reference integrator: velocity Verlet on the 1-D chain with zero-tension Hertz contacts.

Independent of LAMMPS, it exists to check it. The state is a few arrays (SI units):
z (m) and v (m/s) of every body, f (N) the force on every body. One step is the
velocity-Verlet update of Swope et al., J. Chem. Phys. 76, 637 (1982), the same scheme
as LAMMPS' fix nve:  v += dt/2 f/m;  z += dt v;  f = F(z);  v += dt/2 f/m.
The whole time loop runs in one numba-compiled function (cached on disk): no Python per step.
"""

import time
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


@njit(cache=True)
def _integrate(z, v, mass, radius, k, has_wall, k_wall, has_body_force, body_force,
               dt, n_samples, steps_per_sample, out_z, out_v, out_fc, out_fw):
    """Advance (z, v) in place; record state and forces every steps_per_sample steps."""
    n = z.size
    f = np.empty(n)
    fc = np.empty(n - 1)
    half_dt_over_m = 0.5 * dt / mass
    contact_length = radius[:-1] + radius[1:]
    bottom = radius[n - 1]
    wall = _forces(z, contact_length, k, has_wall, k_wall, bottom, has_body_force, body_force,
                   f, fc)
    out_z[0], out_v[0], out_fc[0], out_fw[0] = z, v, fc, wall
    for s in range(1, n_samples):
        for _ in range(steps_per_sample):
            for i in range(n):
                v[i] += half_dt_over_m[i] * f[i]
                z[i] += dt * v[i]
            wall = _forces(z, contact_length, k, has_wall, k_wall, bottom, has_body_force,
                           body_force, f, fc)
            for i in range(n):
                v[i] += half_dt_over_m[i] * f[i]
        out_z[s], out_v[s], out_fc[s], out_fw[s] = z, v, fc, wall


@cache
def _load_kernel() -> None:
    """Call the kernel once on a 2-body problem of the same types, so numba loads (or
    compiles) it before the timed run: wall_clock_s then measures the integration alone."""
    two, one = np.ones(2), np.ones(1)
    _integrate(two.copy(), two.copy(), two, two, one, False, 0.0, False, two, 1e-9, 1, 1,
               np.empty((1, 2)), np.empty((1, 2)), np.empty((1, 1)), np.empty(1))


def simulate(model: ChainModel) -> Trajectory:
    """Integrate the model over its scene's run; samples every output interval."""
    run = model.scene.run
    n_samples = run.steps // run.steps_per_output + 1
    n = model.n_bodies
    out_z, out_v = np.empty((n_samples, n)), np.empty((n_samples, n))
    out_fc, out_fw = np.empty((n_samples, n - 1)), np.empty(n_samples)
    wall = model.wall
    body_force = model.body_force()
    args = (model.position.copy(), model.velocity.copy(), model.mass, model.radius,
            model.contact_stiffness, wall is not None, wall.stiffness if wall else 0.0,
            body_force is not None, body_force if body_force is not None else np.zeros(n),
            run.timestep, n_samples, run.steps_per_output, out_z, out_v, out_fc, out_fw)
    _load_kernel()
    start = time.perf_counter()
    _integrate(*args)
    elapsed = time.perf_counter() - start
    steps = np.arange(n_samples) * run.steps_per_output
    return Trajectory(engine="reference", time_s=steps * run.timestep,
                      position_m=out_z, velocity_m_s=out_v, contact_force_N=out_fc,
                      wall_force_N=out_fw, timestep_s=run.timestep,
                      steps=int(steps[-1]), wall_clock_s=elapsed)
