"""What a scene can be trusted with: the largest force it can reach, the timestep that
velocity Verlet integrates stably and accurately at that force, and the small-strain range
of Hertz theory.

Velocity Verlet is stable for a linear chain while omega_max dt < 2 (Hairer, Lubich and
Wanner, Geometric Numerical Integration, sec. I.1), with omega_max the chain's highest
frequency. A Hertz contact is stiffer the harder it is pressed: at force F its linearised
stiffness is k_lin = dF/d delta = 3/2 k^(2/3) F^(1/3). The highest frequency of a chain of
masses m joined by springs k_lin is bounded by 2 sqrt(k_lin / m) (its zone-boundary mode);
taking each contact with the lighter of its two bodies and with the largest force the scene
can reach bounds omega_max from above, so the guard errs on the safe side.
"""

import math

import numpy as np

from analysis.model import hertz
from analysis.model.chain import ChainModel

# omega_max dt beyond which a run is refused. 2 is the stability limit (measured on the
# paper scenes: finite but 4-17 % off just above it, NaN at twice it); at 0.5, a quarter of
# it, the wall peak of the paper's solitary scenes is off by 2e-4 to 1e-2 against dt = 10 ns
# (benchmarks/timestep_breakdown.py): the end of the range where a run is worth reporting.
ACCURATE_OMEGA_DT = 0.5
# Fewer steps than this per shortest Hertz collision time gives a warning: on the paper's
# solitary scenes the wall peak is then off by 1e-4 to 4e-3 (dt = 10 ns x 50).
STEPS_PER_CONTACT_TIME = 50
# Overlap over the smaller radius of the two bodies beyond which Hertz theory (contact radius
# a = sqrt(R* delta) small against R) is used outside its small-strain range: at 2 % a/R*
# reaches 0.2 for like spheres (R* = R/2), where Johnson (Contact Mechanics, sec. 4.2) puts
# the end of the linear-elastic, small-contact assumptions.
HERTZ_OVERLAP_LIMIT = 0.02


def _contacts(model: ChainModel) -> tuple[np.ndarray, np.ndarray]:
    """Each contact's stiffness k (N/m^1.5) and static force (N): the contacts, then the wall."""
    k, static = list(model.contact_stiffness), list(model.static_contact_force)
    if model.wall is not None:
        k.append(model.wall.stiffness)
        static.append(model.static_wall_force)
    return np.array(k), np.array(static)


def largest_force(model: ChainModel) -> np.ndarray:
    """Upper bound (N) of each contact's force (contacts, then the wall): its static load
    plus the force at which the contact alone would store the striker's whole energy E,
    F = k^(2/5) (5 E / 2)^(3/5) (from U = 2/5 k delta^(5/2))."""
    k, static = _contacts(model)
    return static + k ** 0.4 * (2.5 * model.striker_energy()) ** 0.6


def highest_frequency(model: ChainModel) -> float:
    """Upper bound of the chain's highest angular frequency (rad/s) at the largest forces."""
    k, _ = _contacts(model)
    lighter = np.minimum(model.mass[:-1], model.mass[1:])
    if model.wall is not None:
        lighter = np.append(lighter, model.mass[-1])
    k_lin = hertz.linear_stiffness(k, largest_force(model))
    return float((2.0 * np.sqrt(k_lin / lighter)).max()) if k_lin.size else 0.0


def wall_arrival_time(model: ChainModel) -> float | None:
    """Estimated time (s) from the striker's impact until its pulse reaches the wall, or None
    without a wall (nothing to reach) or without a pulse (a striker at rest).

    The pulse crosses each bead (its diameter D, from its top contact to the contact below)
    at the faster of two speeds: the Nesterenko solitary-wave speed
    (hertz.solitary_wave_speed) at the largest force the contact below can carry
    (largest_force: the striker's whole energy in that one contact, static load included),
    with the bead's own density (its mass over its volume: a light bead is crossed fast);
    and the long-wave sound speed at the contact's static load, D sqrt(k_lin / m) (the
    solitary-wave formula assumes no precompression; a strongly precompressed chain carries
    waves up to 1.37x faster). Both overestimate the speed, so the estimate errs early: on
    the 21 scenes with a wall of inputs/scenes/ and inputs/scenes/hard/ (the 63 g shocks
    included, whose force bound is the loosest) the wall force first reaches half its peak
    1.08-2.5x later than this."""
    energy = model.striker_energy()
    if model.wall is None or energy <= 0.0:
        return None
    scene = model.scene
    diameter = scene.bead_diameter
    beads = [s.material for s in scene.chain for _ in range(s.count)]
    youngs = np.array([m.youngs_modulus for m in beads])
    poisson = np.array([m.poisson_ratio for m in beads])
    k, static = _contacts(model)  # contact b joins body b and b + 1: below bead b is contact b
    mass = model.mass[1:]
    density = mass / (np.pi * diameter**3 / 6.0)
    solitary = hertz.solitary_wave_speed(youngs, poisson, density, diameter,
                                         largest_force(model)[1:])
    sound = diameter * np.sqrt(hertz.linear_stiffness(k[1:], static[1:]) / mass)
    return float(np.sum(diameter / np.maximum(solitary, sound)))


def stable_timestep(model: ChainModel) -> float:
    """Largest timestep (s) velocity Verlet integrates stably (omega_max dt = 2)."""
    omega = highest_frequency(model)
    return 2.0 / omega if omega > 0 else math.inf


def accurate_timestep(model: ChainModel) -> float:
    """Largest timestep (s) the guard accepts (omega_max dt = ACCURATE_OMEGA_DT)."""
    omega = highest_frequency(model)
    return ACCURATE_OMEGA_DT / omega if omega > 0 else math.inf


def timestep_warnings(model: ChainModel) -> list[str]:
    """Warnings about a timestep the guard accepts but that resolves the collisions coarsely."""
    dt, t_c = model.scene.run.timestep, model.shortest_time_scale()
    if t_c / dt < STEPS_PER_CONTACT_TIME:
        return [f"timestep {dt:g} s gives {t_c / dt:.0f} steps per shortest contact time "
                f"({t_c:.3g} s), fewer than {STEPS_PER_CONTACT_TIME}: peaks may be off by "
                "1e-4 to 1e-2"]
    return []
