"""Whether a trajectory can be trusted: the same checks for both engines.

A run is stopped (RunError) at the first sample with a non-finite number, a body that has
passed its neighbour (or the wall), an overlap beyond the smaller radius of the two bodies,
or a total energy that has drifted from its initial value by more than ENERGY_BOUND of the
energy scale (the striker's energy, or the static elastic energy of a resting column).
Overlaps beyond limits.HERTZ_OVERLAP_LIMIT of the smaller radius give a warning: Hertz
theory is then used outside its small-strain range.
"""

import numpy as np

from analysis.engines.trajectory import Trajectory
from analysis.errors import RunError
from analysis.measure import observables
from analysis.model import hertz, limits
from analysis.model.chain import ChainModel

# Energy drift that stops a run: 1 % of the energy scale. Velocity Verlet within the
# timestep guard keeps it below 1e-4 on every paper and hard scene (measured); a drift of
# a percent means the integration has left its accurate range.
ENERGY_BOUND = 1e-2


def _overlaps(model: ChainModel, traj: Trajectory) -> np.ndarray:
    """(samples, contacts [+ wall]) overlap over the smaller radius of the two bodies."""
    delta = observables.contact_overlap(model, traj)
    r = model.radius
    ratio = delta / np.minimum(r[:-1], r[1:])
    if model.wall is not None:
        ratio = np.column_stack([ratio, (r[-1] - traj.position_m[:, -1]) / r[-1]])
    return ratio


def energy_scale(model: ChainModel) -> float:
    """The energy a drift is measured against (J)."""
    static = hertz.elastic_energy(model.static_contact_force, model.contact_stiffness).sum()
    return max(model.striker_energy(), float(static))


def _contact_name(model: ChainModel, c: int) -> str:
    if c == model.n_bodies - 1:
        return f"the wall contact (bead {model.n_beads})"
    upper = "the striker" if c == 0 else f"bead {c}"
    return f"contact {c} ({upper} - bead {c + 1})"


def check(model: ChainModel, traj: Trajectory, start: int = 0, energies=None) -> None:
    """Raise RunError at the first bad sample at or after index start. energies: the run's
    energy series over all its samples (observables.energies, or its signals table), if the
    caller has them: they are not evaluated again."""
    rows = slice(start, traj.time_s.size)
    sub = traj.rows(rows)
    finite = _finite(sub, (sub.position_m, sub.velocity_m_s, sub.contact_force_N))
    problems = _finite_problems(sub.time_s, finite) + _overlap_problems(model, sub)
    if finite.all() and energy_scale(model) > 0:  # no energies computed for a drift never judged
        # Damped contacts: the balance (total + dissipated) where the engine integrates the
        # dissipation, else only a rise of the total (damping can only lower it).
        column = "energy_balance_J" if traj.dissipated_J is not None else "energy_total_J"
        if energies is None:
            first = observables.energies(model, traj.rows(slice(0, 1)))[column][0]
            total = observables.energies(model, sub)[column]
        else:
            series = np.asarray(energies[column])
            first, total = series[0], series[rows]
        problems += _drift_problems(model, sub.time_s, total, first,
                                    traj.dissipated_J is not None)
    _raise(model, traj.engine, problems)


def check_written(model: ChainModel, traj: Trajectory, series, thermo) -> None:
    """The checks of a slim LAMMPS run (analysis.engines.lammps.Series: the other bodies and
    contacts are NaN): RunError if a written number is not finite, a written contact
    overlaps too far (as check), or the total energy of LAMMPS' thermo output (v_total,
    every body; thermo's table, analysis.engines.lammps.dumps.thermo) drifts (not checked
    where the thermo leaves the elastic energy out: long chains, render.ELASTIC_MAX_CONTACTS)."""
    written = (traj.position_m[:, series.bodies], traj.velocity_m_s[:, series.bodies],
               traj.contact_force_N[:, series.contacts])
    finite = _finite(traj, written)
    problems = _finite_problems(traj.time_s, finite) + _overlap_problems(model, traj)
    if "v_elastic" in thermo:
        total = thermo["v_total"].to_numpy()
        problems += _drift_problems(model, thermo["time"].to_numpy(), total, total[0], False)
    _raise(model, traj.engine, problems)


def _finite(traj: Trajectory, arrays) -> np.ndarray:
    """Per sample: every number of arrays (each (samples, ...)) finite."""
    t = traj.time_s
    return np.all([np.isfinite(a).reshape(t.size, -1).all(axis=1) for a in arrays], axis=0)


def _finite_problems(t, finite) -> list[tuple[float, str]]:
    """(time (s), what happened) of the first sample with a number not finite."""
    if finite.all():
        return []
    return [(t[int(np.argmin(finite))], "a position, speed or force is not finite")]


def _overlap_problems(model: ChainModel, traj: Trajectory) -> list[tuple[float, str]]:
    """(time, what) of the first sample whose bodies have passed each other (or the wall) or
    overlap beyond the smaller radius (NaN series, not written, are not checked)."""
    with np.errstate(invalid="ignore"):
        ratio = _overlaps(model, traj)
        passed = np.argwhere(ratio > 2.0)  # centres crossed: overlap beyond both radii
        deep = np.argwhere(ratio > 1.0)
    if passed.size:
        i, c = passed[0]
        return [(traj.time_s[i], f"{_contact_name(model, int(c))}: the bodies have passed "
                                 "through each other")]
    if deep.size:
        i, c = deep[0]
        return [(traj.time_s[i], f"{_contact_name(model, int(c))}: overlap {ratio[i, c]:.2f} "
                                 "of the radius")]
    return []


def _drift_problems(model: ChainModel, t, total, first: float, balanced: bool
                    ) -> list[tuple[float, str]]:
    """(time, what) of the first sample whose total energy (the balance, if balanced) has
    drifted from first by more than ENERGY_BOUND of the energy scale; with damped contacts
    and no balance, only a rise counts."""
    scale = energy_scale(model)
    if scale <= 0:
        return []
    drift = np.abs(total - first) / scale
    if model.damping is not None and not balanced:
        drift = np.maximum(total - first, 0.0) / scale
    if not (drift > ENERGY_BOUND).any():
        return []
    i = int(np.argmax(drift > ENERGY_BOUND))
    return [(t[i], f"the total energy has drifted by {drift[i]:.1%} of the striker's energy "
                   f"(bound {ENERGY_BOUND:.0%})")]


def _raise(model: ChainModel, engine: str, problems: list[tuple[float, str]]) -> None:
    """RunError at the earliest of the problems, if any."""
    if problems:
        t, what = min(problems)
        raise RunError(f"{model.scene.path}: t = {t:.6g} s ({engine}): {what}; fix: a "
                       f"smaller timestep (the guard's limit is "
                       f"{limits.accurate_timestep(model):.3g} s)")


def largest_overlap(model: ChainModel, traj: Trajectory) -> tuple[float, str]:
    """The largest overlap over the smaller radius, and where."""
    ratio = _overlaps(model, traj)
    i, c = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
    return float(ratio[i, c]), _contact_name(model, int(c))


def overlap_warnings(largest: tuple[float, str]) -> list[str]:
    """The warning for the largest overlap of a run (largest_overlap's answer), if any."""
    ratio, where = largest
    if ratio > limits.HERTZ_OVERLAP_LIMIT:
        return [f"{where}: overlap reaches {ratio:.1%} of the radius, beyond Hertz theory's "
                f"small-strain range ({limits.HERTZ_OVERLAP_LIMIT:.0%}): forces there are "
                "an extrapolation"]
    return []


def energy_drift(model: ChainModel, table) -> float:
    """Largest |E_total(t) - E_total(0)| over the energy scale, from a signals table; with
    damped contacts, of the balance total + dissipated where the table has it, else the
    largest rise of the total (damping can only lower it)."""
    balanced = "energy_balance_J" in table
    total = table["energy_balance_J" if balanced else "energy_total_J"].to_numpy()
    scale = energy_scale(model)
    change = total - total[0]
    if model.damping is not None and not balanced:
        change = np.maximum(change, 0.0)
    return float(np.abs(change).max() / scale) if scale > 0 else 0.0
