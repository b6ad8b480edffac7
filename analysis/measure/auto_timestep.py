"""--timestep auto: the largest timestep the accuracy study's error model predicts to meet
a tolerance on the wall peak, verified on the scene itself.

The model is error ~ C (dt / t_c)^p per integrator (analysis.measure.accuracy.fit_error_model),
kept in the repository (paths.ERROR_MODEL) from the study's last run; the study writes a
fresh fit to results/accuracy/error_model.json and the report compares the two. It was fitted
on predictable scenes; a chaotic one amplifies the timestep's error by a factor no model of
t_c gives. So the choice is checked: the reference runs the scene at dt and dt/2, and
|P(dt) - P(dt/2)| 2^p / (2^p - 1) estimates the error of the wall peak P(dt) (Richardson).
If the estimate exceeds the tolerance the timestep shrinks by (tolerance / estimate)^(1/p)
and the check repeats, at most MAX_CHECKS times and to no less than MIN_FRACTION of the
model's timestep: a scene that still misses the tolerance (a chaotic one, whose error grows
with every halving's run as fast as it shrinks) is reported as unverified, not run for hours.
"""

import json
import math
from pathlib import Path

from analysis import paths
from analysis.engines import reference
from analysis.errors import InputError
from analysis.measure import observables
from analysis.measure.accuracy import predicted_error, timestep_for
from analysis.model import chain, limits
from analysis.model.chain import ChainModel

MAX_CHECKS = 3
MIN_FRACTION = 1.0 / 16.0  # 256x less error than the model's choice, for a second-order method


def error_model(path=paths.ERROR_MODEL) -> dict:
    """The fitted error model per integrator (fit_error_model's output, as JSON)."""
    return json.loads(Path(path).read_text())


def recommended_timestep(model: ChainModel, tolerance: float, integrator: str = "verlet",
                         fits: dict | None = None) -> tuple[float, float]:
    """The largest timestep (s) whose predicted wall-peak error is within tolerance, made a
    whole fraction of the output interval and kept within the guard's accurate range
    (limits.accurate_timestep); and the error the model predicts there."""
    fits = error_model() if fits is None else fits
    if integrator not in fits:
        raise InputError(model.scene.path, "--integrator", f"the error model has no fit for "
                         f"{integrator!r} (it has {', '.join(fits)})",
                         "give --timestep explicitly, or run the accuracy study for it")
    t_c = model.shortest_time_scale()
    dt = _whole_fraction(model, timestep_for(fits[integrator], tolerance, t_c))
    return dt, predicted_error(fits[integrator], dt, t_c)


def _whole_fraction(model: ChainModel, largest: float) -> float:
    """The largest whole fraction of the output interval within largest and the guard."""
    interval = model.scene.run.output_interval
    largest = min(largest, limits.accurate_timestep(model), interval)
    return interval / math.ceil(interval / largest * (1.0 - 1e-12))


def _peak(model: ChainModel, timestep: float, integrator: str) -> float:
    traj = reference.simulate(chain.build(model.scene.with_run(timestep=timestep)),
                              integrator=integrator)
    return observables.step_wall_peak(traj)[0]


def verified_timestep(model: ChainModel, tolerance: float, integrator: str = "verlet",
                      fits: dict | None = None) -> dict:
    """The recommended timestep, checked (and shrunk if needed) by runs at half of it: the
    chosen timestep, the error the model predicts there, the estimated error, and whether
    the estimate met the tolerance within MAX_CHECKS checks."""
    fits = error_model() if fits is None else fits
    dt, predicted = recommended_timestep(model, tolerance, integrator, fits)
    smallest = dt * MIN_FRACTION
    order = fits[integrator]["order"]
    for check in range(MAX_CHECKS):
        coarse, fine = _peak(model, dt, integrator), _peak(model, dt / 2.0, integrator)
        estimate = abs(coarse - fine) * 2.0**order / (2.0**order - 1.0) / abs(fine)
        if estimate <= tolerance or not math.isfinite(estimate) or check == MAX_CHECKS - 1 \
                or dt <= smallest * (1 + 1e-9):
            break
        shrunk = max(dt * 0.9 * (tolerance / estimate) ** (1.0 / order), smallest)
        dt = _whole_fraction(model, shrunk)
    return {"timestep_s": dt, "predicted_wall_peak_rel_error": float(predicted),
            "estimated_wall_peak_rel_error": float(estimate),
            "verified": bool(estimate <= tolerance)}
