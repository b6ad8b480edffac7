"""Calibration of the solitary striker's drop height (the paper does not give it)."""

import math
from dataclasses import replace

from analysis.engines import reference
from analysis.errors import InputError
from analysis.measure import observables
from analysis.model import chain
from analysis.setup.scenes import Scene, impact_speed


def wall_peak_at(scene: Scene, drop_height: float) -> float:
    striker = replace(scene.striker, drop_height=drop_height,
                      velocity=impact_speed(drop_height, scene.gravity))
    model = chain.build(replace(scene, striker=striker))
    return observables.step_wall_peak(reference.simulate(model))[0]


def calibrate_drop_height(scene: Scene, target_peak: float, rel_tol: float = 1e-4):
    """Bisect the drop height (m) whose reference wall peak is target_peak (N).

    The wall peak grows monotonically with the impact speed (a solitary wave's amplitude
    goes as v^(6/5), Nesterenko 2001 eq. 1.2.40), so bisection on log h converges."""
    lo, hi = 1e-6, 1.0
    if not wall_peak_at(scene, lo) < target_peak < wall_peak_at(scene, hi):
        raise InputError(scene.path, "--target-wall-peak", f"{target_peak:g} N is outside the "
                         f"wall peaks of drop heights {lo:g}..{hi:g} m",
                         "give a target the striker can reach from 1 um to 1 m")
    while hi / lo > 1.0 + rel_tol:
        mid = math.sqrt(lo * hi)
        if wall_peak_at(scene, mid) < target_peak:
            lo = mid
        else:
            hi = mid
    height = math.sqrt(lo * hi)
    return height, wall_peak_at(scene, height)
