"""The reference integrator: velocity Verlet on the 1-D chain with zero-tension Hertz contacts.

Independent of LAMMPS, it exists to check it. The state is a few arrays (SI units):
z (m) and v (m/s) of every body, f (N) the force on every body. One step is the
velocity-Verlet update of Swope et al., J. Chem. Phys. 76, 637 (1982), the same scheme
as LAMMPS' fix nve:  v += dt/2 f/m;  z += dt v;  f = F(z);  v += dt/2 f/m; or a symmetric
composition of such substeps (SUBSTEPS: the fourth-order triple jump). The largest wall
force over every step is tracked inside the loop.

Damped contacts (the model's ContactDamping) add gamma sqrt(delta) d(delta)/dt to each touching
contact's Hertz force, the total kept from pulling (LAMMPS' limit_damping). As in LAMMPS'
fix nve, the force of step n+1 is evaluated after the drift, with the half-kicked velocities
v_{n+1/2}: that force moves the bodies, makes the wall force and its running maximum, and its
power (F - F_elastic) d(delta)/dt, times dt, accumulates the dissipated energy. The sampled
contact forces are, like LAMMPS' compute pair/local at a dump, the contact law evaluated at
the sampled state (z_n, v_n); the sampled wall force is the one that acted in the step (LAMMPS'
fix wall/gran stores it as it applies it). Only velocity Verlet takes damping: the triple
jump's order rests on forces of the positions alone.
The time loop runs in a numba-compiled function (cached on disk), in chunks of about CHUNK_S of
wall time: no Python per step.
"""

import time
from collections.abc import Callable
from functools import cache

import numpy as np
from numba import njit

from analysis.engines import cost
from analysis.engines.trajectory import Trajectory
from analysis.model.chain import ChainModel


@njit(cache=True, inline="always")
def hertz_force(k, delta):
    """Zero-tension Hertz law F = k delta^(3/2) for delta > 0, else 0 (N)."""
    d = max(delta, 0.0)  # branch-free, so the contact loop vectorises
    return k * d * np.sqrt(d)


@njit(cache=True, inline="always")
def damped_force(k, gamma, delta, rate):
    """Hertz force plus viscoelastic damping, gamma sqrt(delta) rate (rate = d(delta)/dt),
    kept from pulling (LAMMPS' limit_damping): max(k d^1.5 + gamma d^0.5 rate, 0), d =
    max(delta, 0) (N); and the part of it that is not elastic, F - k d^1.5 (N)."""
    d = max(delta, 0.0)
    root = np.sqrt(d)
    elastic = k * d * root
    total = max(elastic + gamma * root * rate, 0.0)
    return total, total - elastic


@njit(cache=True, inline="always")
def _forces(z, v, contact_length, k, k_wall, bottom_radius, gamma, gamma_wall, g):
    """Fill g with the contact forces and return (the wall force, the power dissipated by
    the damping, W): g[c + 1] is the force of contact c, g[n] the wall force and g[0] = 0, so
    the net contact force on body i is g[i + 1] - g[i] (net_force), for every body alike (one
    loop, no edge cases).

    contact_length[c] = radius[c] + radius[c+1]: delta_c = contact_length[c] - (z[c] - z[c+1]),
    d(delta_c)/dt = v[c+1] - v[c]. Without a wall k_wall and gamma_wall are 0, whose force is
    exactly +0, damped or not. gamma is None without damping: numba compiles one
    version for each case, the damping terms left out of the other (a runtime flag cost a
    third of the step, measured: 48 -> 65 ns on the 33-body chain), so a fresh clone compiles
    two versions, whatever the scenes' effects."""
    n = z.size
    power = 0.0
    if gamma is None:
        for c in range(n - 1):
            g[c + 1] = hertz_force(k[c], contact_length[c] - (z[c] - z[c + 1]))
        wall = hertz_force(k_wall, bottom_radius - z[n - 1])
    else:
        for c in range(n - 1):
            rate = v[c + 1] - v[c]
            force, excess = damped_force(k[c], gamma[c], contact_length[c] - (z[c] - z[c + 1]), rate)
            g[c + 1] = force
            power += excess * rate
        wall, excess = damped_force(k_wall, gamma_wall, bottom_radius - z[n - 1], -v[n - 1])
        power -= excess * v[n - 1]
    g[n] = wall
    return wall, power


@njit(cache=True, inline="always")
def net_force(g, body_force, i):
    """The net force on body i (N) from _forces' g, plus its body force (0 for a body
    without one: g[i + 1] - g[i] is never -0, as the forces in g are +0 or more, so adding
    0 changes no bit). The same arithmetic as summing per body: g[1] - g[0] = g[1] exactly,
    since g[0] = 0."""
    return g[i + 1] - g[i] + body_force[i]


@njit(cache=True, inline="always")
def _record(row, z, v, g, wall, dissipated, contact_length, k, gamma, out_z, out_v, out_fc,
            out_fw, out_d):
    """Write the state into the output arrays' row, element by element: an array slice
    assignment would check its operands for overlap and copy through a temporary, which
    cost a fifth of the step at the paper's output interval. Damped contacts are evaluated
    at the sampled state (the module's docstring)."""
    n = z.size
    for i in range(n):
        out_z[row, i] = z[i]
        out_v[row, i] = v[i]
    if gamma is None:
        for c in range(n - 1):
            out_fc[row, c] = g[c + 1]
    else:
        for c in range(n - 1):
            out_fc[row, c] = damped_force(k[c], gamma[c], contact_length[c] - (z[c] - z[c + 1]),
                                          v[c + 1] - v[c])[0]
    out_fw[row] = wall
    out_d[row] = dissipated


# Substep weights of each integrator, in units of dt: one velocity-Verlet step of w dt per
# weight. The triple jump (Yoshida, Phys. Lett. A 150, 262 (1990); Forest and Ruth, Physica
# D 43, 105 (1990)) composes three of them into a symmetric fourth-order symplectic step.
_CBRT2 = 2.0 ** (1.0 / 3.0)
SUBSTEPS = {"verlet": (1.0,),
            "yoshida4": (1.0 / (2.0 - _CBRT2), -_CBRT2 / (2.0 - _CBRT2), 1.0 / (2.0 - _CBRT2))}


@njit(cache=True, nogil=True)  # without the GIL: runs on several threads go in parallel
def _integrate(z, v, f, g, mass, radius, k, k_wall, body_force, gamma, gamma_wall, dt, weights,
               first, stop, steps_per_sample, peak, offset, out_z, out_v, out_fc, out_fw, out_d):
    """Advance (z, v) in place, with f the net forces of the current state (computed here for
    sample 0, else as the previous call left them) and g (see _forces), recording
    samples first..stop-1 (steps_per_sample steps apart) in rows sample - offset of the
    output arrays; sample 0 is the initial state.

    Each step is one velocity-Verlet substep of w dt per weight. Between two substeps the
    closing half kick of one and the opening half kick of the next are applied in one pass
    with the next drift, as two additions (v += h f; v += h' f), so the arithmetic is that
    of separate substeps (and of LAMMPS' fix nve) to the last bit. peak = [largest wall
    force, the step it came at] over every step so far, updated in place (held in locals
    within the loop: writing the array every step would cost a quarter of the step); peak[2]
    the energy dissipated so far (J; 0 without damping), recorded in out_d. The net
    force on each body is formed in the kick loop itself (one pass over the bodies per
    substep after the contact forces, not two)."""
    n = z.size
    contact_length = radius[:-1] + radius[1:]
    bottom = radius[n - 1]
    nw = weights.size
    kick = np.empty((nw, n))  # half kick of each substep: w dt / (2 m)
    for j in range(nw):
        kick[j] = 0.5 * weights[j] * dt / mass
    drift = weights * dt
    wall = 0.0
    if first == 0:  # the forces of the initial state; a later chunk starts from f as left
        # (recomputing it would take the damping at v_n, not at v_{n-1/2} as LAMMPS does)
        wall, power = _forces(z, v, contact_length, k, k_wall, bottom, gamma, gamma_wall, g)
        for i in range(n):
            f[i] = net_force(g, body_force, i)
        peak[0], peak[1], peak[2] = wall, 0.0, 0.0
        _record(0, z, v, g, wall, 0.0, contact_length, k, gamma, out_z, out_v, out_fc, out_fw,
                out_d)
        first = 1
    largest, at, dissipated = peak[0], peak[1], peak[2]
    step = (first - 1) * steps_per_sample
    for s in range(first, stop):
        h, d = kick[0], drift[0]
        for i in range(n):  # the sample's first opening half kick and drift
            v[i] += h[i] * f[i]
            z[i] += d * v[i]
        for within in range(steps_per_sample):
            for j in range(nw):
                wall, power = _forces(z, v, contact_length, k, k_wall, bottom, gamma, gamma_wall, g)
                if gamma is not None:
                    dissipated += power * drift[j]
                h = kick[j]
                if within == steps_per_sample - 1 and j == nw - 1:
                    for i in range(n):  # the sample's last closing half kick
                        f[i] = net_force(g, body_force, i)
                        v[i] += h[i] * f[i]
                else:
                    following = j + 1 if j + 1 < nw else 0
                    h_next, d = kick[following], drift[following]
                    for i in range(n):
                        fi = net_force(g, body_force, i)
                        f[i] = fi
                        v[i] += h[i] * fi
                        v[i] += h_next[i] * fi
                        z[i] += d * v[i]
            step += 1
            if wall > largest:
                largest, at = wall, step
        _record(s - offset, z, v, g, wall, dissipated, contact_length, k, gamma, out_z, out_v,
                out_fc, out_fw, out_d)
    peak[0], peak[1], peak[2] = largest, at, dissipated


def kernel_arguments(model: ChainModel) -> tuple:
    """_integrate's arguments that hold the model (mass to gamma_wall) and its timestep. An
    absent wall has stiffness 0 (and damping 0) and absent body forces are 0, which change
    no force (_forces, net_force); gamma is None without damping. So every model takes one
    of two compiled versions, undamped or damped (load_kernel)."""
    wall, damping = model.wall, model.damping
    body_force = model.body_force()
    return (model.mass, model.radius, model.contact_stiffness,
            wall.stiffness if wall else 0.0,
            np.zeros(model.n_bodies) if body_force is None else body_force,
            damping.contact if damping else None,
            damping.wall if damping and wall else 0.0, model.scene.run.timestep)


@cache
def load_kernel(damped: bool = False) -> None:
    """Call the kernel's version (undamped or damped) once on a 2-body problem, so numba
    loads (or compiles) it before the timed run: wall_clock_s then measures the integration
    alone."""
    two, one = np.ones(2), np.ones(1)
    _integrate(two.copy(), two.copy(), np.zeros(2), np.zeros(3), two, two, one, 1.0, two,
               one if damped else None, 0.0, 1e-9, np.ones(1), 0, 1, 1, np.zeros(3), 0,
               np.empty((1, 2)), np.empty((1, 2)), np.empty((1, 1)), np.empty(1), np.empty(1))


def compiled_here() -> bool:
    """Whether this process compiled a version of the kernel (numba's cache had none): the
    compiler's memory (50-80 MB here) then stays resident in the process."""
    return bool(_integrate.stats.cache_misses)


# Wall time between returns to Python (Ctrl-C, checks, progress): a fixed number of steps
# took 0.1 s on 33 bodies but seconds on thousands, and Ctrl-C waits for the chunk to end.
CHUNK_S = 0.1
# Without the trajectory kept, a chunk holds at most this many sampled values (z, v and
# contact forces of every body): 64 MB, whatever the chain's length.
CHUNK_VALUES = cost.CHUNK_VALUES


def _samples_per_chunk(per_sample_s: float, most: int) -> int:
    """The samples in a chunk of about CHUNK_S at per_sample_s seconds each: 1 to most (a
    sample's steps run in one call, however long)."""
    return max(1, min(most, int(CHUNK_S / max(per_sample_s, 1e-12))))


def simulate(model: ChainModel, on_chunk: Callable[[Trajectory, int], None] | None = None,
             integrator: str = "verlet", keep_trajectory: bool = True) -> Trajectory:
    """Integrate the model over its scene's run with one of SUBSTEPS' integrators; samples
    every output interval.

    The loop returns to Python about every CHUNK_S of wall time (so Ctrl-C stops it within a
    fraction of a second; a chunk is at least one sample: _samples_per_chunk) and calls
    on_chunk(trajectory, index of its first new sample): a check that raises stops the run
    there. With keep_trajectory the trajectory is every sample so far,
    and so is the one returned. Without it, memory follows the output, not the chain's
    length times the samples: chunks of at most CHUNK_VALUES sampled values, and the
    trajectory given to on_chunk (and returned, for the last chunk) holds the initial state
    then that chunk's samples; on_chunk is where they are used (e.g. reduced to signals)."""
    run = model.scene.run
    n_samples = run.steps // run.steps_per_output + 1
    n = model.n_bodies
    # the most samples a chunk holds: all of them, or CHUNK_VALUES' worth without the trajectory
    most = n_samples if keep_trajectory else max(1, min(n_samples, CHUNK_VALUES // (3 * n)))
    # the first chunk sized by the cost estimate (an upper end: shorter, not longer), the
    # next ones by the speed measured on the last
    per_sample_s = (cost.REFERENCE_NS_PER_BODY_STEP * 1e-9 * n * len(SUBSTEPS[integrator])
                    * run.steps_per_output)
    per_chunk = _samples_per_chunk(per_sample_s, most)
    rows = n_samples if keep_trajectory else most + 1
    out_z, out_v = np.empty((rows, n)), np.empty((rows, n))
    out_fc, out_fw, out_d = np.empty((rows, n - 1)), np.empty(rows), np.empty(rows)
    damping = model.damping
    if integrator != "verlet":
        model.require_elastic(f"the {integrator} integrator", "use --integrator verlet")
    z, v, f, g = model.position.copy(), model.velocity.copy(), np.zeros(n), np.zeros(n + 1)
    fixed = kernel_arguments(model)
    weights = np.array(SUBSTEPS[integrator])
    peak = np.zeros(3)
    steps = np.arange(n_samples) * run.steps_per_output

    def held(samples, used, elapsed):
        """The Trajectory of these samples (global indices), in the first `used` rows."""
        return Trajectory(engine="reference", time_s=steps[samples] * run.timestep,
                          position_m=out_z[:used], velocity_m_s=out_v[:used],
                          contact_force_N=out_fc[:used], wall_force_N=out_fw[:used],
                          timestep_s=run.timestep, steps=int(steps[samples][-1]),
                          wall_clock_s=elapsed, wall_force_max_N=float(peak[0]),
                          wall_force_max_time_s=float(peak[1] * run.timestep),
                          integrator=integrator,
                          dissipated_J=out_d[:used].copy() if damping else None)

    load_kernel(damping is not None)
    elapsed, first, traj = 0.0, 0, None
    while first < n_samples:
        stop = min(n_samples, first + per_chunk)
        # kept: sample s in row s; not kept: row 0 the initial state, the chunk's samples after
        offset = 0 if keep_trajectory or first == 0 else first - 1
        start = time.perf_counter()
        _integrate(z, v, f, g, *fixed, weights, first, stop, run.steps_per_output, peak,
                   offset, out_z, out_v, out_fc, out_fw, out_d)
        took = time.perf_counter() - start
        elapsed += took
        per_chunk = _samples_per_chunk(took / (stop - first), most)
        if keep_trajectory or first == 0:
            traj, new = held(np.arange(stop), stop - offset, elapsed), first
        else:
            traj, new = held(np.r_[0, first:stop], stop - offset, elapsed), 1
        if on_chunk is not None:
            on_chunk(traj, new)
        first = stop
    return traj
