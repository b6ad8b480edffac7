"""--timestep auto: the largest timestep the accuracy study's error model predicts to meet
a tolerance on the wall peak, verified on the scene itself.

The model is error ~ C (dt / t_c)^p per integrator (analysis.measure.accuracy.fit_error_model),
kept in the repository (paths.ERROR_MODEL) from the study's last run; the study writes a
fresh fit to results/accuracy/error_model.json and the report compares the two. It was fitted
on predictable scenes; a chaotic one amplifies the timestep's error by a factor no model of
t_c gives. So the choice is checked: the reference runs the scene at dt and dt/2, and
|P(dt) - P(dt/2)| 2^p / (2^p - 1) estimates the error of the wall peak P(dt) (Richardson).
The step peak also misses the continuous maximum by an amount that depends on where it falls
between steps, so the estimate can be small by luck; the accuracy study measures how it
does against the converged answer (tests/integration/test_auto_timestep.py on unseen scenes).
If the estimate exceeds the tolerance the timestep shrinks by (tolerance / estimate)^(1/p)
and the check repeats, at most MAX_CHECKS times and to no less than MIN_FRACTION of the
model's timestep: a scene that still misses the tolerance (a chaotic one, whose error grows
with every halving's run as fast as it shrinks) is reported as unverified, not run for hours.
If it meets it, the timestep doubles (to the next whole fraction of the output interval,
within the guard) while the doubled one's estimate still meets it, at most MAX_GROWTH times:
the model errs on the safe side for every scene of the study, so for most scenes it is
several times too cautious, and the check finds how far it can go.
"""

import json
import math
from pathlib import Path

from analysis import paths
from analysis.engines import reference
from analysis.errors import InputError
from analysis.measure import observables
from analysis.measure.accuracy import predicted_error, richardson, timestep_for
from analysis.model import chain, limits
from analysis.model.chain import ChainModel

MAX_CHECKS = 3
MAX_GROWTH = 3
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
    if model.wall is None:
        raise InputError(model.scene.path, "--timestep", "auto tunes the timestep to the wall "
                         "peak, and this scene has no wall", "give --timestep explicitly")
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
    """The step wall peak at this timestep (the samples are not kept: memory stays small)."""
    traj = reference.simulate(chain.build(model.scene.with_run(timestep=timestep)),
                              integrator=integrator, keep_trajectory=False)
    return observables.step_wall_peak(traj)[0]


def verified_timestep(model: ChainModel, tolerance: float, integrator: str = "verlet",
                      fits: dict | None = None) -> dict:
    """The recommended timestep, checked by runs at half of it (shrunk while it misses the
    tolerance, grown while the doubled one meets it): the chosen timestep, the error the model
    predicts there, the estimated error, and whether the estimate met the tolerance."""
    fits = error_model() if fits is None else fits
    dt, _ = recommended_timestep(model, tolerance, integrator, fits)
    smallest = dt * MIN_FRACTION
    order = fits[integrator]["order"]
    peaks: dict[float, float] = {}

    def estimate(step: float) -> float:
        for t in (step, step / 2.0):
            if t not in peaks:
                peaks[t] = _peak(model, t, integrator)
        coarse, fine = peaks[step], peaks[step / 2.0]
        if fine == 0.0:
            return math.inf  # the pulse never reaches the wall: nothing to tune on
        return abs(coarse - richardson(coarse, fine, 2.0, order)) / abs(fine)

    for check in range(MAX_CHECKS):
        error = estimate(dt)
        if error <= tolerance or not math.isfinite(error) or check == MAX_CHECKS - 1 \
                or dt <= smallest * (1 + 1e-9):
            break
        dt = _whole_fraction(model, max(dt * 0.9 * (tolerance / error) ** (1.0 / order),
                                        smallest))
    for _ in range(MAX_GROWTH if error <= tolerance else 0):
        bigger = _whole_fraction(model, 2.0 * dt)
        if bigger <= dt * (1 + 1e-9):
            break  # at the guard's limit or the output interval
        bigger_error = estimate(bigger)
        if not bigger_error <= tolerance:
            break
        dt, error = bigger, bigger_error
    predicted = predicted_error(fits[integrator], dt, model.shortest_time_scale())
    return {"timestep_s": dt, "predicted_wall_peak_rel_error": float(predicted),
            "estimated_wall_peak_rel_error": float(error), "verified": bool(error <= tolerance)}


def timestep_error(model: ChainModel, chosen: dict | None = None, integrator: str = "verlet",
                   fits: dict | None = None) -> dict:
    """What is known of the wall peak's error owed to the model's timestep: with --timestep
    auto, its record (chosen: the error model's prediction, the checking runs' estimate,
    verified); else the error model's prediction at this timestep (None without a wall, or
    without a fit for the integrator). The model was fitted on predictable scenes: a chaotic
    one amplifies the error past its predictability horizon."""
    timestep = model.scene.run.timestep
    if chosen:
        return {"timestep_s": timestep, "auto": True, **chosen}
    fits = error_model() if fits is None else fits
    predicted = None
    if model.wall is not None and integrator in fits:
        predicted = float(predicted_error(fits[integrator], timestep,
                                          model.shortest_time_scale()))
    return {"timestep_s": timestep, "auto": False, "predicted_wall_peak_rel_error": predicted}
