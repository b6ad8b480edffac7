"""The adaptive reference integrator: DOP853 at tight tolerances, every contact onset and
separation located as an event, so the answer does not depend on any fixed timestep.

The equations are exactly those of analysis.engines.reference (its ``_forces`` and
``net_force``, the same ``hertz_force``): contact c between body c and c+1 with overlap delta_c = radius[c] +
radius[c+1] - (z[c] - z[c+1]) and force k_c max(delta_c, 0)^1.5, the bottom body's wall
contact with delta = radius[-1] - z[-1] and the wall's stiffness, plus model.body_force().
What differs is the time integration: the explicit Runge-Kutta pair of order 8(5,3) of
Dormand and Prince (Hairer, Norsett and Wanner, Solving ODEs I, section II.10), the
``scipy.integrate.DOP853`` class that ``solve_ivp(method="DOP853")`` steps, with its
7th-order dense output.

State. The integrated state is y = (u, v): the displacements u = z - z(0) of the bodies from
their initial positions, and their velocities. Mathematically the same equations (delta_c =
delta_c(0) - (u_c - u_{c+1}), delta_c(0) computed once from the initial positions exactly as
the reference's first force evaluation does), but the overlaps (~1e-7 m) are no longer the
difference of two 0.1 m coordinates, so a relative tolerance on u is a relative tolerance on
the motion, and the round-off of the coordinates (1e-17 m, 1e-10 of an overlap) stays out of
the forces. Positions are returned as z(0) + u. The absolute tolerance is atol * X on
displacements and atol * V on velocities (``scales``): X the striker's Hertz peak overlap
(or the largest static overlap), V its impact speed; atol defaults to rtol.

Contact states and events. Each contact (and the wall) is either *closed*: its force is the
full law k max(delta, 0)^1.5, or *open*: its force is held at 0. Within a piece (between two
events) the set of closed contacts is fixed, and every closed contact has delta > 0, every
open one delta < 0, so the right-hand side is a smooth (analytic) function of the state: the
delta^1.5 kink (whose second derivative is infinite at delta = 0) is never inside a step.
A contact's state switches where its switching function changes sign:

    closed: s_c = max(delta_c, tau ddelta_c/dt)  ->  opens where s_c becomes < 0
    open:   s_c = min(delta_c, tau ddelta_c/dt)  ->  closes where s_c becomes > 0

(tau = X / V only balances the units). For a clean separation or onset (ddelta/dt != 0)
this is exactly delta_c = 0; the rate term makes the switch also correct when a contact is
re-entered a hair from its kink (an event located 1e-20 m early or late, a grazing touch):
an open contact closes only once it overlaps *and* is closing, a closed one opens only once
it has a gap *and* is opening. After a switch the new state's function starts on its right
side, so switching cannot chatter at one instant.

Detection on the dense output, not per-contact event functions. solve_ivp would call one
Python event function per contact at every step (33 here) and see only sign changes between
step ends. Instead this module runs solve_ivp's loop itself on the same DOP853 solver: after
every accepted step the step's dense output is evaluated at SAMPLES_PER_STEP + 1 equally
spaced points (one vectorised call), the switching functions of all contacts are computed
there in one compiled call (``_suspects``), and the first sample on the wrong side brackets
the earliest switch; brentq on the dense output (to 4 ulp of t) locates it. A touch (or a
brief separation) wholly between two samples is caught too: where delta turns between two
samples on the right side, the tangents at the two samples bound it (delta is concave near
a maximum, convex near a minimum); if the bound passes delta = 0, the turning point is
located (brentq on d delta/dt) and, if delta there has crossed, the switch before it.

The step that contains a switch is discarded: the integrator is restarted from the start of
that step with the step size that ends exactly on the located time (a "retake", still in the
old contact states, itself checked for earlier switches of the other contacts), the contact
is switched, and a new DOP853 is started there (a terminal event and a restart: the piece
after the event never sees the stages of a step that crossed it). At the located time the
switched contact's overlap is ~1e-19 m (median; at most ~1e-15 m on the paper scenes, where
k delta^1.5 < 1e-12 N): ``Stats.event_overlap_m``.

Outputs. Samples at exactly the reference integrator's times (t = k steps_per_output
timestep) are evaluated from the dense output of the step containing them; the contact and
wall forces are computed from those positions with the same force law (the full law: a
just-opened contact overlapping by 1e-20 m would carry its 1e-20 N). The wall peak is found
on the continuous solution: the wall force k delta_w^1.5 is largest where delta_w = R - z_N
is, i.e. where the bottom bead's velocity crosses zero from below while it touches the wall;
every such crossing in every step that could beat the current largest (from the sampled
values, within 1e-3) is located by brentq on the dense output. The largest value over these,
t = 0 and every step's samples is ``wall_force_max_N``, at ``wall_force_max_time_s``.

``timestep_s`` is the mean accepted step (duration / steps), ``steps`` the accepted steps
that make up the solution (retakes included, discarded event-crossing steps not), and
``wall_clock_s`` the time in the integration loop (events and samples included, compiling
excluded). ``integrate`` also returns the run's statistics and event log; ``convergence``
reports how far the answer moves when the tolerance is loosened 100x.

Cost (measured on the 2-core development machine, rtol 1e-12): the 33-body double container
over 2 ms in 0.8 s (3791 steps, 432 switches, 9.1e4 right-hand sides); under the 63 g striker
over 2.5 ms in 1.5 s (8275 steps, 671 switches); every paper scene over its full run in under
10 s. About 200 us per step, nearly all of it scipy's Python stepping around the compiled
right-hand side. The dense output is evaluated by compiled code (``_Dense``: scipy's
interpolant, the same bits), which its Python evaluator made ~20 % of the integration,
most of it in the root searches' calls at one point each.
"""

import math
import time
from dataclasses import dataclass
from functools import cache

import numpy as np
from numba import njit
from scipy.integrate import DOP853
from scipy.optimize import brentq

from analysis.engines.reference import hertz_force
from analysis.engines.trajectory import Trajectory
from analysis.errors import EngineError
from analysis.model import hertz
from analysis.model.chain import ChainModel

SAMPLES_PER_STEP = 16  # dense-output evaluations per step to bracket switches and wall peaks
RESTART_FACTOR = 0.25  # first step after an event, relative to the step that crossed it
WALL_PEAK_MARGIN = 1e-3  # locate a wall maximum only if its samples are within this of the best
_ROOT_RTOL = 4.0 * np.finfo(float).eps  # brentq: to 4 ulp of t (its smallest allowed)
_ROOT_XTOL = 1e-300


# Parameter rows of the compiled functions (one (4, n) array: one argument to unbox).
# Entry c < n - 1 is contact c (body c on body c+1); entry n - 1 is the wall.
_DELTA0, _K, _MASS, _BODY_FORCE = range(4)


@njit(cache=True)
def _rhs(y, closed, par):
    """dy/dt for y = (u, v): the reference's _forces with open contacts held at zero force.

    closed[c] is 1.0 for a closed contact (force k max(delta, 0)^1.5), 0.0 for an open one;
    closed[n - 1] the wall (0.0 without a wall, whose k is then 0 too)."""
    n = y.size // 2
    delta0, k, mass, body_force = par[_DELTA0], par[_K], par[_MASS], par[_BODY_FORCE]
    dy = np.empty(2 * n)
    above = 0.0  # force of the contact above the current body (none above the striker)
    for c in range(n - 1):
        fc = closed[c] * hertz_force(k[c], delta0[c] - (y[c] - y[c + 1]))
        dy[n + c] = (fc - above + body_force[c]) / mass[c]
        above = fc
    wall = closed[n - 1] * hertz_force(k[n - 1], delta0[n - 1] - y[n - 1])
    dy[2 * n - 1] = (wall - above + body_force[n - 1]) / mass[n - 1]
    for i in range(n):
        dy[i] = y[n + i]
    return dy


@njit(cache=True)
def _overlap_rate(y, c, delta0):
    """delta of contact c (the wall for c = n - 1) at the state y, and d delta / dt."""
    n = y.size // 2
    if c < n - 1:
        return delta0[c] - (y[c] - y[c + 1]), -(y[n + c] - y[n + c + 1])
    return delta0[c] - y[c], -y[2 * n - 1]


@njit(cache=True)
def _switch(y, c, closed, delta0, tau):
    """The switching function of contact c at the state y (module docstring)."""
    delta, rate = _overlap_rate(y, c, delta0)
    return max(delta, tau * rate) if closed[c] > 0.0 else min(delta, tau * rate)


@njit(cache=True)
def _suspects(Y, ts, closed, delta0, tau, has_wall, ignore):
    """Where a step may contain a switch: rows (interval i, contact c, kind), interval i
    being [ts[i], ts[i+1]] of the states Y (columns) along the step.

    kind 0: the switching function is on the wrong side (< 0 closed, > 0 open) at sample
    i + 1 and not before: a sign change in interval i (i = -1: wrong at the step's start).
    kind 1: a hidden excursion, both samples on the right side but delta turning within the
    interval (an open contact's gap closing then opening, a closed one's overlap the reverse)
    and the tangents at the two samples meeting beyond delta = 0: the bound a concave (convex)
    delta cannot exceed. Each contact is scanned up to its first kind-0 row; contact
    ``ignore`` (-1: none) is skipped, the wall too without a wall."""
    n = Y.shape[0] // 2
    m = Y.shape[1]
    out = np.empty((n * m, 3), dtype=np.int64)
    count = 0
    for c in range(n):
        if c == ignore or (c == n - 1 and not has_wall):
            continue
        is_closed = closed[c] > 0.0
        d_prev, r_prev = 0.0, 0.0
        for j in range(m):
            d, r = _overlap_rate(Y[:, j], c, delta0)
            s = max(d, tau * r) if is_closed else min(d, tau * r)
            if (s < 0.0) if is_closed else (s > 0.0):
                out[count, 0], out[count, 1], out[count, 2] = j - 1, c, 0
                count += 1
                break
            if j > 0:
                if is_closed:
                    turns = r_prev < 0.0 < r and d_prev > 0.0 and d > 0.0
                else:
                    turns = r_prev > 0.0 > r and d_prev <= 0.0 and d <= 0.0
                if turns:
                    h = ts[j] - ts[j - 1]
                    bound = d_prev + r_prev * (d - d_prev - r * h) / (r_prev - r)
                    if (bound < 0.0) if is_closed else (bound > 0.0):
                        out[count, 0], out[count, 1], out[count, 2] = j - 1, c, 1
                        count += 1
            d_prev, r_prev = d, r
    return out[:count]


@njit(cache=True)
def _wall_turns(Y, delta0_wall):
    """Sample intervals j (between columns j and j+1 of Y) where the bottom bead's velocity
    crosses zero from below while it overlaps the wall: a maximum of the wall force."""
    n = Y.shape[0] // 2
    m = Y.shape[1]
    out = np.empty(m, dtype=np.int64)
    count = 0
    for j in range(m - 1):
        if Y[2 * n - 1, j] < 0.0 <= Y[2 * n - 1, j + 1] and (
                delta0_wall - Y[n - 1, j] > 0.0 or delta0_wall - Y[n - 1, j + 1] > 0.0):
            out[count] = j
            count += 1
    return out[:count]


def _root(f, lo, hi) -> float:
    """A sign change of f in [lo, hi] to 4 ulp (brentq). The samples bracketed one; if a
    scalar evaluation disagrees at an end (round-off, |f| ~ 1e-20), that end is the root."""
    f_lo, f_hi = f(lo), f(hi)
    if f_lo == 0.0 or f_lo * f_hi > 0.0:
        return lo if f_lo == 0.0 or abs(f_lo) <= abs(f_hi) else hi
    if f_hi == 0.0:
        return hi
    return brentq(f, lo, hi, xtol=_ROOT_XTOL, rtol=_ROOT_RTOL)


@njit(cache=True)
def _dense_at(F, y_old, x):
    """scipy's Dop853DenseOutput._call_impl at one point, x = (t - t_old) / h, operation for
    operation (elementwise, so the same bits): the interpolant's rows F, last first, each
    added then multiplied by x or 1 - x in turn, then y_old added."""
    y = np.zeros(y_old.size)
    for r in range(F.shape[0]):
        f = F[F.shape[0] - 1 - r]
        scale = x if r % 2 == 0 else 1.0 - x
        for i in range(y.size):
            y[i] = (y[i] + f[i]) * scale
    for i in range(y.size):
        y[i] += y_old[i]
    return y


@njit(cache=True)
def _dense_points(F, y_old, t_old, h, ts):
    """_dense_at at every time of ts, as scipy returns it: the states as columns (a
    transposed view of one row per time)."""
    out = np.empty((ts.size, y_old.size))
    for j in range(ts.size):
        out[j] = _dense_at(F, y_old, (ts[j] - t_old) / h)
    return out.T


class _Dense:
    """A step's dense output (scipy's DOP853 interpolant, its coefficients F from
    solver.dense_output()), evaluated in compiled code: the same polynomial and bits as
    scipy's evaluator (``_dense_at``), without its Python overhead per call (~15 us, most
    of a point's cost in the root searches)."""

    def __init__(self, sol):
        self.F, self.y_old, self.t_old, self.h = sol.F, sol.y_old, sol.t_old, sol.h

    def __call__(self, t):
        if np.ndim(t) == 0:
            return _dense_at(self.F, self.y_old, (t - self.t_old) / self.h)
        return _dense_points(self.F, self.y_old, self.t_old, self.h, np.asarray(t, dtype=float))


@cache
def _load_kernels() -> None:
    """Call every compiled function once, so numba loads (or compiles) them before the timed
    run: wall_clock_s then measures the integration alone."""
    y, closed, par = np.zeros(4), np.ones(2), np.ones((4, 2))
    _rhs(y, closed, par)
    F = np.zeros((7, 4))
    _dense_at(F, y, 0.5)
    samples = _dense_points(F, y, 0.0, 1.0, np.linspace(0.0, 1.0, 3))  # a transposed view
    _suspects(samples, np.linspace(0.0, 1.0, 4), closed, par[0], 1.0, True, -1)
    _wall_turns(samples, 1.0)
    _switch(y, 0, closed, par[0], 1.0)


def scales(model: ChainModel) -> tuple[float, float]:
    """(X, V): the length (m) and speed (m/s) the absolute tolerance is relative to.

    X is the striker's Hertz peak overlap on bead 1 at its impact speed, or the largest
    static overlap (contacts, wall) if larger; V the impact speed. Fallbacks for a striker at
    rest or an unloaded chain keep both positive."""
    v0 = abs(float(model.velocity[0] - model.velocity[1]))
    k = model.contact_stiffness
    lengths = [hertz.overlap(model.static_contact_force, k).max(initial=0.0)]
    if v0 > 0.0:
        lengths.append(hertz.peak_overlap(hertz.reduced_mass(model.mass[0], model.mass[1]),
                                          k[0], v0))
    if model.wall is not None and model.static_wall_force > 0.0:
        lengths.append(hertz.overlap(model.static_wall_force, model.wall.stiffness))
    x = max(lengths)
    if not x > 0.0:
        x = 1e-6 * float(model.radius[-1])
    if v0 > 0.0:
        return x, v0
    body_force = model.body_force()
    accel = 0.0 if body_force is None else float(np.abs(body_force / model.mass).max())
    return x, (math.sqrt(accel * x) if accel > 0.0 else x / 1e-6)


@dataclass(frozen=True)
class Stats:
    """How an adaptive run went."""

    rtol: float
    atol: float                  # in units of the scales (X, V)
    length_scale_m: float        # X
    speed_scale_m_s: float       # V
    steps: int                   # accepted steps of the solution (Trajectory.steps)
    discarded_steps: int         # accepted steps that contained a switch, retaken
    function_evaluations: int
    event_time_s: np.ndarray     # every switch, in order
    event_contact: np.ndarray    # its contact (n_bodies - 1: the wall)
    event_closes: np.ndarray     # True: an onset (the contact closed), False: a separation
    event_overlap_m: np.ndarray  # delta of the contact where it was switched (0 if exact)
    wall_maxima_located: int     # wall-force maxima found by root finding
    hidden_switches: int         # switches found between two samples of a step (kind 1)

    @property
    def events(self) -> int:
        return int(self.event_time_s.size)

    @property
    def largest_event_overlap(self) -> float:
        """max |delta| at a switch, in units of X: how well the switches were located."""
        return float(np.abs(self.event_overlap_m).max(initial=0.0) / self.length_scale_m)


class _Run:
    """One integration: the state held between pieces, the samples and the statistics."""

    def __init__(self, model: ChainModel, rtol: float, atol: float | None):
        run = model.scene.run
        n = model.n_bodies
        self.n = n
        self.model = model
        steps = np.arange(run.steps // run.steps_per_output + 1) * run.steps_per_output
        self.time_s = steps * run.timestep  # exactly the reference integrator's sample times
        self.end = float(self.time_s[-1])
        z0, r = model.position, model.radius
        wall = model.wall
        self.has_wall = wall is not None
        body_force = model.body_force()
        par = np.zeros((4, n))
        par[_DELTA0, :-1] = r[:-1] + r[1:] - (z0[:-1] - z0[1:])  # as the reference at t = 0
        par[_DELTA0, -1] = r[-1] - z0[-1] if self.has_wall else -1.0
        par[_K, :-1] = model.contact_stiffness
        par[_K, -1] = wall.stiffness if self.has_wall else 0.0
        par[_MASS] = model.mass
        par[_BODY_FORCE] = body_force if body_force is not None else 0.0
        self.par = par
        self.delta0 = par[_DELTA0].copy()
        x, v = scales(model)
        self.x, self.v, self.tau = x, v, x / v
        self.rtol = rtol
        self.atol_scaled = rtol if atol is None else atol
        self.atol = np.concatenate([np.full(n, self.atol_scaled * x),
                                    np.full(n, self.atol_scaled * v)])
        self.y0 = np.concatenate([np.zeros(n), model.velocity])
        # Closed at t = 0: overlapping, or touching to within the round-off of the placement
        # (64 ulp of the positions) and closing, as the striker on bead 1 is. (A contact one
        # ulp open would otherwise close at t ~ 1e-19 s: the same, at a cost.)
        rate = np.zeros(n)
        rate[:-1] = -(model.velocity[:-1] - model.velocity[1:])
        rate[-1] = -model.velocity[-1]
        touching = self.delta0 > -64.0 * np.finfo(float).eps * np.abs(z0).max()
        self.closed = ((self.delta0 > 0.0) | (touching & (rate > 0.0))).astype(float)
        if not self.has_wall:
            self.closed[-1] = 0.0
        self.out_y = np.empty((self.time_s.size, 2 * n))
        self.out_y[0] = self.y0
        self.next_sample = 1
        self.steps = self.discarded = self.nfev = self.located = self.hidden = 0
        self.events: list[tuple[float, int, bool, float]] = []
        self.best = (self._wall_force(self.y0), 0.0)

    # -- the pieces ------------------------------------------------------------------------

    def fun(self, t, y):
        return _rhs(y, self.closed, self.par)

    def _wall_force(self, y) -> float:
        if not self.has_wall:
            return 0.0
        d = max(self.delta0[-1] - y[self.n - 1], 0.0)
        return float(self.par[_K, -1] * d * math.sqrt(d))

    def _piece(self, t, y, t_end, first_step, ignore):
        """Integrate in the current contact states from (t, y) towards t_end, keeping every
        step without a switch. Returns (None, t_end, y(t_end), last step) when t_end is
        reached, or ((t_switch, contact, dense output), t_old, y_old, step) for the first step
        with a switch (discarded: the caller retakes it from t_old)."""
        solver = DOP853(self.fun, t, y, t_end, rtol=self.rtol, atol=self.atol,
                        first_step=first_step)
        h = first_step
        try:
            while solver.status == "running":
                t_old, y_old = solver.t, solver.y
                solver.step()
                if solver.status == "failed":
                    raise EngineError(f"adaptive (DOP853): {solver.message} at t = {t_old:.9g} s")
                h = solver.t - t_old
                sol = _Dense(solver.dense_output())
                ts = np.linspace(t_old, solver.t, SAMPLES_PER_STEP + 1)
                ts[-1] = solver.t
                Y = sol(ts)
                if not np.isfinite(Y).all():
                    raise EngineError(f"adaptive (DOP853): non-finite state at t = {t_old:.9g} s")
                suspects = _suspects(Y, ts, self.closed, self.delta0, self.tau, self.has_wall,
                                     ignore)
                event = self._locate(sol, ts, suspects) if suspects.size else None
                if event is not None:
                    self.discarded += 1
                    return event, t_old, y_old, h
                self._keep(sol, ts, Y)
            return None, solver.t, solver.y, h
        finally:
            self.nfev += solver.nfev

    def _locate(self, sol, ts, suspects):
        """The earliest switch in a step, (time, contact, dense output); None if every
        suspect was a false alarm (a hidden excursion that stayed on the right side)."""
        closed, delta0, tau = self.closed, self.delta0, self.tau
        best_t, best_c, best_i = math.inf, -1, None
        for i, c, kind in suspects[np.lexsort((suspects[:, 1], suspects[:, 0]))]:
            i, c = int(i), int(c)
            if best_i is not None and i > best_i:
                break  # switches in later intervals come later
            if i < 0:  # wrong at the step's start: switch there (after a switch of another)
                return float(ts[0]), c, sol
            lo, hi = float(ts[i]), float(ts[i + 1])
            if kind == 0:
                t = _root(lambda t, c=c: _switch(sol(t), c, closed, delta0, tau), lo, hi)
            else:
                turn = _root(lambda t, c=c: _overlap_rate(sol(t), c, delta0)[1], lo, hi)
                delta = _overlap_rate(sol(turn), c, delta0)[0]
                if (delta >= 0.0) if closed[c] > 0.0 else (delta <= 0.0):
                    continue  # it turned on the right side of delta = 0
                t = _root(lambda t, c=c: _overlap_rate(sol(t), c, delta0)[0], lo, turn)
                self.hidden += 1
            if t < best_t:
                best_t, best_c, best_i = t, c, i
        return None if best_c < 0 else (best_t, best_c, sol)

    def _keep(self, sol, ts, Y):
        """A step of the solution: its samples, its wall maxima."""
        self.steps += 1
        t1 = ts[-1]
        stop = int(np.searchsorted(self.time_s, t1, side="right"))
        if stop > self.next_sample:
            self.out_y[self.next_sample:stop] = sol(self.time_s[self.next_sample:stop]).T
            self.next_sample = stop
        if not self.has_wall:
            return
        n, k_w, d0 = self.n, self.par[_K, -1], self.delta0[-1]
        d = np.maximum(d0 - Y[n - 1], 0.0)
        force = k_w * d * np.sqrt(d)
        j = int(np.argmax(force))
        if force[j] > self.best[0]:
            self.best = (float(force[j]), float(ts[j]))
        for j in _wall_turns(Y, d0):
            if max(force[j], force[j + 1]) < (1.0 - WALL_PEAK_MARGIN) * self.best[0]:
                continue
            t_max = _root(lambda t: sol(t)[2 * n - 1], float(ts[j]), float(ts[j + 1]))
            self.located += 1
            f_max = self._wall_force(sol(t_max))
            if f_max > self.best[0]:
                self.best = (f_max, t_max)

    def _samples_up_to(self, sol, t):
        """Samples in (last kept step, t] from a discarded step's dense output (a switch within
        a few ulp of the step's start, where no retake is possible)."""
        stop = int(np.searchsorted(self.time_s, t, side="right"))
        if stop > self.next_sample:
            self.out_y[self.next_sample:stop] = sol(self.time_s[self.next_sample:stop]).T
            self.next_sample = stop

    def integrate(self) -> float:
        """Run to the end; returns the seconds spent."""
        start = time.perf_counter()
        t, y, h = 0.0, self.y0, None
        while t < self.end:
            event, t_a, y_a, h_step = self._piece(t, y, self.end, h, -1)
            if event is None:
                t, y = self.end, y_a
                break
            while True:  # retake towards the switch; an earlier one of another contact wins
                t_s, c, sol = event
                if t_s - t_a > 4.0 * np.spacing(t_a):
                    event2, t_b, y_b, _ = self._piece(t_a, y_a, t_s, t_s - t_a, c)
                else:
                    event2, y_b = None, sol(t_s)
                    self._samples_up_to(sol, t_s)
                if event2 is None:
                    break
                event, t_a, y_a = event2, t_b, y_b
            self._switch_contact(c, t_s, y_b)
            t, y = t_s, y_b
            if t < self.end:
                h = min(RESTART_FACTOR * h_step, self.end - t)
        if self.next_sample != self.time_s.size:  # cannot happen: the last step ends on end
            raise EngineError("adaptive: samples missing at the end of the run")
        return time.perf_counter() - start

    def _switch_contact(self, c, t, y):
        n = self.n
        delta = self.delta0[c] - ((y[c] - y[c + 1]) if c < n - 1 else y[c])
        closes = self.closed[c] == 0.0
        self.closed[c] = 1.0 if closes else 0.0
        self.events.append((t, c, closes, delta))
        if len(self.events) > 10_000_000:
            raise EngineError(f"adaptive: more than 1e7 contact switches by t = {t:.9g} s "
                              f"(contact {c} chattering?)")

    # -- the result ------------------------------------------------------------------------

    def trajectory(self, elapsed: float) -> Trajectory:
        n, model = self.n, self.model
        u, v = self.out_y[:, :n], self.out_y[:, n:]
        delta = self.delta0[:-1] - (u[:, :-1] - u[:, 1:])
        d = np.maximum(delta, 0.0)
        contact = self.par[_K, :-1] * d * np.sqrt(d)
        if self.has_wall:
            dw = np.maximum(self.delta0[-1] - u[:, -1], 0.0)
            wall = self.par[_K, -1] * dw * np.sqrt(dw)
            peak, when = self.best
        else:
            wall, peak, when = np.zeros(self.time_s.size), 0.0, 0.0
        return Trajectory(engine="reference", time_s=self.time_s,
                          position_m=model.position + u, velocity_m_s=v.copy(),
                          contact_force_N=contact, wall_force_N=wall,
                          timestep_s=self.end / max(self.steps, 1), steps=self.steps,
                          wall_clock_s=elapsed, wall_force_max_N=float(peak),
                          wall_force_max_time_s=float(when), integrator="adaptive")

    def stats(self) -> Stats:
        ev = self.events
        return Stats(rtol=self.rtol, atol=self.atol_scaled, length_scale_m=self.x,
                     speed_scale_m_s=self.v, steps=self.steps, discarded_steps=self.discarded,
                     function_evaluations=self.nfev,
                     event_time_s=np.array([e[0] for e in ev], dtype=float),
                     event_contact=np.array([e[1] for e in ev], dtype=int),
                     event_closes=np.array([e[2] for e in ev], dtype=bool),
                     event_overlap_m=np.array([e[3] for e in ev], dtype=float),
                     wall_maxima_located=self.located, hidden_switches=self.hidden)


def integrate(model: ChainModel, rtol: float = 1e-12, atol: float | None = None
              ) -> tuple[Trajectory, Stats]:
    """simulate(), and the run's statistics (steps, events, function evaluations)."""
    model.require_elastic("the adaptive integrator", "use --integrator verlet")
    _load_kernels()
    run = _Run(model, rtol, atol)
    elapsed = run.integrate()
    return run.trajectory(elapsed), run.stats()


def simulate(model: ChainModel, rtol: float = 1e-12, atol: float | None = None) -> Trajectory:
    """Integrate the model over its scene's run with DOP853 at relative tolerance rtol and
    absolute tolerance atol (in units of ``scales(model)``; default rtol), every contact onset
    and separation located as an event; samples at the reference integrator's times.

    Raises EngineError if the integrator fails (step size underflow, non-finite state)."""
    return integrate(model, rtol, atol)[0]


@dataclass(frozen=True)
class Convergence:
    """How far the answer at rtol moves when the tolerance is loosened by ``factor``."""

    rtol: float
    factor: float
    wall_peak_N: float            # rise of the wall force above t = 0 at rtol
    loose_wall_peak_N: float      # the same at rtol * factor
    wall_peak_rel_diff: float     # |difference| / wall_peak_N (0 without a wall)
    wall_peak_time_diff_s: float
    contact_force_rel_diff: float  # max over samples and contacts of |dF|, / max |F|
    wall_force_rel_diff: float    # max over samples of |dF_wall|, / max F_wall (0 without)
    position_diff_m: float        # max over samples and bodies of |dz|
    wall_clock_s: float           # of the run at rtol
    loose_wall_clock_s: float


def convergence(model: ChainModel, rtol: float = 1e-12, factor: float = 100.0) -> Convergence:
    """Run at rtol and at rtol * factor; the relative differences of the wall peak and of
    the sampled forces. They estimate the error of the loose run, and bound that of the run at
    rtol: the error shrinks about in proportion to the tolerance (measured on the paper
    scenes: ~10x per decade of rtol), so the run at rtol is ~factor times closer."""
    tight = simulate(model, rtol)
    loose = simulate(model, rtol * factor)
    rise = tight.wall_force_max_N - float(tight.wall_force_N[0])
    loose_rise = loose.wall_force_max_N - float(loose.wall_force_N[0])

    def rel(a, b):
        scale = np.abs(a).max(initial=0.0)
        return float(np.abs(a - b).max(initial=0.0) / scale) if scale > 0 else 0.0

    return Convergence(
        rtol=rtol, factor=factor, wall_peak_N=rise, loose_wall_peak_N=loose_rise,
        wall_peak_rel_diff=abs(loose_rise - rise) / rise if rise > 0 else 0.0,
        wall_peak_time_diff_s=abs(loose.wall_force_max_time_s - tight.wall_force_max_time_s),
        contact_force_rel_diff=rel(tight.contact_force_N, loose.contact_force_N),
        wall_force_rel_diff=rel(tight.wall_force_N, loose.wall_force_N),
        position_diff_m=float(np.abs(tight.position_m - loose.position_m).max()),
        wall_clock_s=tight.wall_clock_s, loose_wall_clock_s=loose.wall_clock_s)
