"""Observables: one definition for both engines, from a Trajectory to the signals table.

- wall force: the force on the wall (N);
- a sensor's force: the mean of the two contact forces on its bead (N), as a piezo sensor
  embedded in a bead measures (Daraio et al., PRE 72, 016603 (2005));
- energies (J): kinetic, elastic (2/5) F delta of every contact, the work potential of the
  body-force effects, their total (conserved by the undamped chain), and the energy held
  in each section; with damped contacts the force includes the damping, so the elastic
  energy is (2/5) k delta^(5/2) of the overlap, and the engine's dissipated energy (if it
  integrates it) is a column too, with the balance total + dissipated (constant).

The energy a section holds is what the wave brought to it: the kinetic energy of its beads
plus, for its inner contacts and half of its two boundary contacts, the elastic energy in
excess of the static state, U(delta) - U(delta0) - F0 (delta - delta0). The wall is no body,
so the bottom section holds all of the wall contact's energy; the striker is, so the top
section holds half of the striker's contact. The sections then hold together exactly the
energy the striker has given the chain. Without
precompression (F0 = 0) this is exactly (2/5) F delta; with it, the term F0 (delta - delta0)
removes the static load's work, which the body-force potential balances in the total, so
the section energies of a column at rest are exactly zero and they are never negative.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from analysis.engines.trajectory import Trajectory
from analysis.model import hertz
from analysis.model.chain import ChainModel

if TYPE_CHECKING:
    import pandas as pd


def contact_overlap(model: ChainModel, traj: Trajectory) -> np.ndarray:
    """delta of every contact (m, negative = gap) from the full-precision positions."""
    z, r = traj.position_m, model.radius
    return r[:-1] + r[1:] - (z[:, :-1] - z[:, 1:])


def _stored(model: ChainModel, force, overlap, k):
    """Elastic energy of contacts (J): from the measured force for elastic contacts, from the
    overlap for damped ones (their force includes the damping)."""
    if model.damping is None:
        return hertz.elastic_energy(force, k)
    return hertz.elastic_energy_at(overlap, k)


def _excess_elastic(stored, static_force, overlap, k):
    """U(delta) - U(delta0) - F0 (delta - delta0), U of the contacts (stored: _stored)."""
    delta0 = hertz.overlap(static_force, k)
    return stored - hertz.elastic_energy(static_force, k) - static_force * (overlap - delta0)


def _elastic_terms(model: ChainModel, traj: Trajectory):
    """Per sample, each contact's elastic energy (_stored) and its overlap, and the wall's
    (None without a wall): the power of the Hertz law, the costly part of the energies,
    evaluated once for all that is summed from them."""
    overlap = contact_overlap(model, traj)
    contacts = (_stored(model, traj.contact_force_N, overlap, model.contact_stiffness), overlap)
    if model.wall is None:
        return contacts, None
    wall_overlap = model.radius[-1] - traj.position_m[:, -1]
    return contacts, (_stored(model, traj.wall_force_N, wall_overlap, model.wall.stiffness),
                      wall_overlap)


def sensor_force(model: ChainModel, traj: Trajectory, bead: int) -> np.ndarray:
    """Mean of the contact forces above and below bead ``bead`` (the wall for the bottom bead)."""
    below = traj.wall_force_N if bead == model.n_beads else traj.contact_force_N[:, bead]
    return 0.5 * (traj.contact_force_N[:, bead - 1] + below)


def _held_terms(model: ChainModel, traj: Trajectory, elastic=None):
    """What the energy held by beads is summed from: each body's kinetic energy, each
    contact's elastic energy in excess of the static state, and that excess of the contact
    below each bead (the wall's counted twice, so its half is all of it). elastic: the
    run's _elastic_terms, if already evaluated."""
    (stored, overlap), wall = elastic or _elastic_terms(model, traj)
    kinetic_body = 0.5 * model.mass * traj.velocity_m_s**2
    excess = _excess_elastic(stored, model.static_contact_force, overlap,
                             model.contact_stiffness)
    wall_excess = np.zeros_like(traj.time_s)
    if wall is not None:
        wall_excess = _excess_elastic(wall[0], model.static_wall_force, wall[1],
                                      model.wall.stiffness)
    # Contact c joins body c and c+1: bead b has contact b-1 above and b (or the wall) below;
    # the wall contact counts twice its half, i.e. wholly, for the bottom bead.
    below = np.column_stack([excess[:, 1:], 2.0 * wall_excess])
    return kinetic_body, excess, below


def _held(terms, first: int, last: int) -> np.ndarray:
    kinetic_body, excess, below = terms
    inner = excess[:, first:last].sum(axis=1)
    boundary = 0.5 * (excess[:, first - 1] + below[:, last - 1])
    return kinetic_body[:, first:last + 1].sum(axis=1) + inner + boundary


def held_energy(model: ChainModel, traj: Trajectory, first: int, last: int) -> np.ndarray:
    """Energy held by the beads first to last (bead numbers, inclusive), counted as a
    section's (the module's docstring): their kinetic energy, their inner contacts' and half
    of their two boundary contacts' elastic energy in excess of the static state (J)."""
    return _held(_held_terms(model, traj), first, last)


def energies(model: ChainModel, traj: Trajectory) -> dict[str, np.ndarray]:
    """Energy series (J), keyed by signal column name."""
    contacts, wall = parts = _elastic_terms(model, traj)
    terms = _held_terms(model, traj, parts)
    elastic = contacts[0].sum(axis=1)
    if wall is not None:
        elastic = elastic + wall[0]
    body_force = model.body_force()
    potential = np.zeros_like(traj.time_s)
    if body_force is not None:
        potential = -((traj.position_m - model.position) * body_force).sum(axis=1)
    kinetic = terms[0].sum(axis=1)
    out = {"energy_kinetic_J": kinetic, "energy_elastic_J": elastic,
           "energy_potential_J": potential, "energy_total_J": kinetic + elastic + potential}
    if traj.dissipated_J is not None:
        out["energy_dissipated_J"] = traj.dissipated_J
        out["energy_balance_J"] = out["energy_total_J"] + traj.dissipated_J
    for span in model.sections:
        out[f"energy_{span.label}_J"] = _held(terms, span.first_bead, span.last_bead)
    return out


def signals(model: ChainModel, traj: Trajectory) -> pd.DataFrame:
    """The wide signals table: time_s, wall_N, <sensor>_N, energy_*_J (totals, static load in)."""
    columns = {"time_s": traj.time_s, "wall_N": traj.wall_force_N}
    for name, bead in model.scene.sensors.items():
        columns[f"{name}_N"] = sensor_force(model, traj, bead)
    columns.update(energies(model, traj))
    import pandas as pd  # here: the claims and the Snakefile import this module without pandas
    return pd.DataFrame(columns)


def soft_energy(model: ChainModel, traj: Trajectory, material: str = "ptfe") -> np.ndarray:
    """Energy held in all sections of the soft material, per sample (J): the sum of their
    section energies (held_energy; zeros without such a section)."""
    terms = _held_terms(model, traj)
    held = [_held(terms, s.first_bead, s.last_bead) for s in model.sections if s.material == material]
    return np.sum(held, axis=0) if held else np.zeros_like(traj.time_s)


def soft_energy_fraction(model: ChainModel, table: pd.DataFrame, material: str = "ptfe"
                         ) -> np.ndarray:
    """Energy held in all sections of the soft material as a fraction of the striker's energy."""
    columns = [f"energy_{s.label}_J" for s in model.sections if s.material == material]
    return table[columns].sum(axis=1).to_numpy() / model.striker_energy()


def step_wall_peak(traj: Trajectory) -> tuple[float, float]:
    """Wall peak: the largest rise of the wall force above its value at t = 0 (N), over every
    step of the run (tracked inside the engine's loop), and when (s). It does not depend on
    the output interval."""
    return traj.wall_force_max_N - float(traj.wall_force_N[0]), traj.wall_force_max_time_s


def wall_peak(table: pd.DataFrame) -> tuple[float, float]:
    """Sampled wall peak: the largest rise of the wall force above its value at t = 0 (N), over
    the output samples, and when (s). Below the step wall peak by up to the force's change
    over half an output interval (0.9e-4 to 2.8e-4 relative at 0.5 us on the solitary scenes of
    the accuracy study)."""
    rise = table["wall_N"].to_numpy() - table["wall_N"].iloc[0]
    i = int(np.argmax(rise))
    return float(rise[i]), float(table["time_s"].iloc[i])


def summary(model: ChainModel, traj: Trajectory, table: pd.DataFrame) -> dict:
    peak, when = step_wall_peak(traj)
    sampled, sampled_when = wall_peak(table)
    return {"scene": model.scene.name, "engine": traj.engine, "integrator": traj.integrator,
            "wall_peak_N": peak, "wall_peak_time_s": when, "sampled_wall_peak_N": sampled,
            "sampled_wall_peak_time_s": sampled_when, "timestep_s": traj.timestep_s,
            "output_interval_s": model.scene.run.output_interval, "steps": traj.steps,
            "wall_clock_s": traj.wall_clock_s, "striker_energy_J": model.striker_energy(),
            "striker_velocity_m_s": float(-model.velocity[0]),
            "samples": len(table)}
