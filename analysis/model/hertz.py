"""Hertz contact between elastic spheres (and flats): closed-form results.

F = k delta^(3/2), k = 4/3 E* sqrt(R*), with
1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2 and 1/R* = 1/R1 + 1/R2 (a flat has 1/R = 0).
Source: K. L. Johnson, Contact Mechanics (CUP 1985), sections 4.2 and 11.4;
V. F. Nesterenko, Dynamics of Heterogeneous Materials (Springer 2001), chapter 1.
"""


import numpy as np

# int_0^1 dx / sqrt(1 - x^(5/2)), by quadrature
_RETURN_INTEGRAL = 1.4716375921621


def effective_modulus(e1: float, nu1: float, e2: float, nu2: float) -> float:
    """E* of two bodies in contact (Pa)."""
    return 1.0 / ((1.0 - nu1**2) / e1 + (1.0 - nu2**2) / e2)


def reduced_radius(r1: float, r2: float | None) -> float:
    """R* of two curved surfaces (m); r2 None is a flat."""
    return r1 if r2 is None else r1 * r2 / (r1 + r2)


def stiffness(e_star: float, r_star: float) -> float:
    """k of F = k delta^(3/2) (N/m^1.5)."""
    return 4.0 / 3.0 * e_star * np.sqrt(r_star)


def modulus_for(k: float, r_star: float) -> float:
    """E that gives stiffness k (N/m^1.5) at R* for two like bodies with nu = 0, whose
    E* = E/2: E = 2 k / (4/3 sqrt(R*)) (Pa). How LAMMPS is told an exact k."""
    return 2.0 * k / (4.0 / 3.0 * np.sqrt(r_star))


def elastic_energy(force, k):
    """Energy stored in a Hertz contact carrying force F: (2/5) F delta, delta = (F/k)^(2/3) (J)."""
    return 0.4 * force ** (5.0 / 3.0) / k ** (2.0 / 3.0)


def elastic_energy_at(delta, k):
    """Energy stored in a Hertz contact at overlap delta: (2/5) k max(delta, 0)^(5/2) (J)."""
    d = np.maximum(delta, 0.0)
    return 0.4 * k * d * d * np.sqrt(d)


def overlap(force, k):
    """delta = (F/k)^(2/3) (m)."""
    return (force / k) ** (2.0 / 3.0)


def linear_stiffness(k, force):
    """dF/d delta of a contact carrying force F: 3/2 k^(2/3) F^(1/3) (N/m), its stiffness for
    small motions about F."""
    return 1.5 * k ** (2.0 / 3.0) * force ** (1.0 / 3.0)


def reduced_mass(m1: float, m2: float | None) -> float:
    """m* of a collision; m2 None is an immovable body."""
    return m1 if m2 is None else m1 * m2 / (m1 + m2)


def peak_overlap(m_star: float, k: float, v: float) -> float:
    """Largest overlap of a collision at relative speed v: (15 m* v^2 / (16 E* sqrt(R*)))^(2/5)
    = (5 m* v^2 / (4 k))^(2/5) (Johnson eq. 11.23)."""
    return (5.0 * m_star * v**2 / (4.0 * k)) ** 0.4


def contact_time(m_star: float, k: float, v: float) -> float:
    """Duration of a Hertz collision: 2 (delta_max / v) int_0^1 dx / sqrt(1 - x^(5/2))
    = 2.9432 delta_max / v, i.e. 2.868 (m*^2 / (R* E*^2 v))^(1/5) (Johnson eq. 11.24)."""
    return 2.0 * _RETURN_INTEGRAL * peak_overlap(m_star, k, v) / v


def solitary_wave_speed(youngs_modulus: float, poisson_ratio: float, density: float,
                        diameter: float, peak_force: float) -> float:
    """Speed of the Nesterenko solitary wave of peak contact force F_m in a chain of like beads:
    V = 0.68 (4 E^2 F_m / (D^2 rho^3 (1 - nu^2)^2))^(1/6) (Nesterenko 2001, eq. 1.2.37)."""
    return 0.68 * (4.0 * youngs_modulus**2 * peak_force
                   / (diameter**2 * density**3 * (1.0 - poisson_ratio**2) ** 2)) ** (1.0 / 6.0)
