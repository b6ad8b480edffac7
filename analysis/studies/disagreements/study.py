"""Each disagreement with the paper examined: runs that test candidate explanations, and one
sentence, written from their numbers, on what reconciles the model with the paper, if anything.

Four rows of the claims table (analysis.paper.claims) do not agree with the paper:
alternating_worse, gravity_weak, precompression_peak and steel_speed. Each has a study here
(STUDIES): it takes its claim's scenes, varies one thing (how "one-by-one alternating" is
read, the striker's energy, the added force), measures with the claims' own measures and
verdicts, and returns a JSON-able dict whose ``conclusion`` a function writes from those
numbers. The sweeps, readings and realisations are inputs/studies/disagreements.yaml.

Runs are the reference engine's (it agrees with LAMMPS to round-off on these scenes: the
report's cross-code section) at each scene's own timestep, refused beyond the accurate range
of analysis.model.limits at the run's striker and added force, and checked by
analysis.measure.health. A striker energy is scaled through its speed (energy ~ speed^2).
"""

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from analysis import paths
from analysis.engines import reference
from analysis.errors import InputError
from analysis.measure import health, metrics, observables
from analysis.measure.runs import Run
from analysis.model import chain, hertz, limits
from analysis.paper import claims
from analysis.setup import scenes
from analysis.setup.scenes import Scene, Section
from analysis.setup.schema import load_validated
from analysis.studies.disagreements import STUDY_CLAIMS, study_scenes  # noqa: F401

CLAIMS = {c.key: c for c in claims.CLAIMS}
SCHEMA = "disagreements.schema.json"
# The alternating chain against the double container under each striker: the claims whose
# scenes are (the alternating chain, the double container) with that striker.
LOADINGS = {"shock": "alternating_worse", "solitary": "alternating_no_reflections"}


def holds(verdict: str) -> bool:
    """Whether a claim's verdict (analysis.paper.claims) says the model agrees."""
    return verdict.startswith("agrees")


# ---- configuration ------------------------------------------------------------------------

def load_scene(name: str, scenes_dir=paths.SCENES) -> Scene:
    return scenes.load(paths.scene_file(name, scenes_dir))


def reading_chain(reading: dict, scene: Scene, where: str = "") -> tuple[Section, ...]:
    """A reading's chain (its segments from the top down; ``alternate``: beads of the two
    materials in turn, the first on top), a material's beads as in scene, neighbouring runs
    of one material joined into one section."""
    like = {s.material.name: s for s in scene.chain}
    beads: list[Section] = []
    for j, segment in enumerate(reading["chain"]):
        names = [segment["material"]] if "material" in segment else segment["alternate"]
        for name in names:
            if name not in like:
                raise InputError(paths.DISAGREEMENTS_STUDY, f"{where}.chain[{j}]",
                                 f"{scene.name} has no {name} beads to take the mass from",
                                 f"use one of {', '.join(like)}")
        beads += [like[names[i % len(names)]] for i in range(segment["count"])]
    joined: list[Section] = []
    for bead in beads:
        if joined and joined[-1].material == bead.material:
            joined[-1] = replace(joined[-1], count=joined[-1].count + 1)
        else:
            joined.append(replace(bead, count=1))
    return tuple(joined)


def load_config(path=paths.DISAGREEMENTS_STUDY, scenes_dir=paths.SCENES) -> dict:
    """The studies' configuration, validated against its closed schema, then checked for what
    a schema cannot: each reading's materials and length against the claim's alternating
    scene, the sweeps' ends in order, the sensor pairs inside the steel section."""
    config = load_validated(path, SCHEMA)
    for key in ("gravity.energy_factors", "precompression.forces", "steel_speed.energy_factors"):
        study, sweep = key.split(".")
        spec = config[study][sweep]
        if spec["smallest"] > spec["largest"]:
            raise InputError(path, key, f"smallest {spec['smallest']:g} is above largest "
                             f"{spec['largest']:g}", "give the sweep's ends in order")
    alternating = config["alternating"]
    for key in LOADINGS.values():
        scene = load_scene(CLAIMS[key].scenes[0], scenes_dir)
        need = max(max(scene.sensors.values()), alternating["bottom_beads"])
        for i, reading in enumerate(alternating["readings"]):
            where = f"alternating.readings[{i}]"
            count = sum(s.count for s in reading_chain(reading, scene, where))
            if count < need:
                raise InputError(path, f"{where}.chain", f"{count} beads, fewer than the "
                                 f"{need} that {scene.name}'s sensors and bottom_beads need",
                                 f"give the reading at least {need} beads")
    steel = load_scene(CLAIMS["steel_speed"].scenes[0], scenes_dir)
    top = steel.chain[0].count
    for i, (first, last) in enumerate(config["steel_speed"]["sensor_pairs"]):
        if not first < last <= top:
            raise InputError(path, f"steel_speed.sensor_pairs[{i}]", f"[{first}, {last}] is "
                             f"not two beads in order in {steel.name}'s top section (beads "
                             f"1-{top})", f"give first < last <= {top}")
    return config


def log_spaced(spec: dict, keep: float = 1.0) -> list[float]:
    """spec's count values log-spaced from smallest to largest, and keep (the scene's own)."""
    values = np.geomspace(spec["smallest"], spec["largest"], spec["count"])
    return sorted({*(float(v) for v in values), float(keep)})


def evenly_spaced(spec: dict, keep: float) -> list[float]:
    """spec's count values evenly spaced from smallest to largest, and keep (the scene's own)."""
    values = np.linspace(spec["smallest"], spec["largest"], spec["count"])
    return sorted({*(float(v) for v in values), float(keep)})


def striker_speed_factors(spec: dict) -> list[float]:
    """The realisations' factors on the striker's speed: 1 + u, u uniform in [-spread, spread],
    drawn with the seed."""
    rng = np.random.default_rng(spec["seed"])
    spread = spec["striker_speed_spread"]
    return [float(1.0 + u) for u in rng.uniform(-spread, spread, spec["count"])]


def energy_scaled(scene: Scene, factor: float) -> Scene:
    """The scene with its striker's energy times factor (its speed times sqrt(factor))."""
    return scenes.with_striker_speed_scaled(scene, math.sqrt(factor))


def with_added_force(scene: Scene, force: float) -> Scene:
    """The scene with its added force (on the same beads) set to force (N)."""
    return replace(scene, added_force=replace(scene.added_force, force=force))


# ---- runs ---------------------------------------------------------------------------------

def simulate(scene: Scene) -> Run:
    """The reference run of a scene, refused (InputError) at a timestep beyond the accurate
    range of analysis.model.limits for it, and checked by analysis.measure.health."""
    model = chain.build(scene)
    limit = limits.accurate_timestep(model)
    if scene.run.timestep > limit:
        raise InputError(paths.DISAGREEMENTS_STUDY, scene.name, f"its timestep "
                         f"{scene.run.timestep:g} s is beyond the accurate range ({limit:.3g} s) "
                         "at the study's strongest striker or added force",
                         "narrow the sweep")
    traj = reference.simulate(model)
    health.check(model, traj)
    return Run(model, traj, observables.signals(model, traj))


def interpolated(xs, ys, target: float) -> float | None:
    """The x at which y first reaches target, linearly interpolated in log x against log y
    between the two sweep points around it (xs increasing, ys positive); None if the sweep
    does not reach it."""
    lx, ly, lt = np.log(xs), np.log(ys), math.log(target)
    for i in range(len(xs) - 1):
        if (ly[i] - lt) * (ly[i + 1] - lt) <= 0 and ly[i] != ly[i + 1]:
            return float(np.exp(lx[i] + (lt - ly[i]) / (ly[i + 1] - ly[i]) * (lx[i + 1] - lx[i])))
    return None


def weak_from(xs, changes, level: float) -> float | None:
    """The x from which |change| stays below level to the end of the sweep (xs increasing):
    interpolated in log x between the last point at or above level and the next; xs[0] if no
    point is at or above it; None if the last point is."""
    above = [i for i, c in enumerate(changes) if abs(c) >= level]
    if not above:
        return float(xs[0])
    i = above[-1]
    if i == len(xs) - 1:
        return None
    a, b = abs(changes[i]), abs(changes[i + 1])
    lx0, lx1 = math.log(xs[i]), math.log(xs[i + 1])
    return float(math.exp(lx0 + (a - level) / (a - b) * (lx1 - lx0)))


def spans(values: list[float], chosen: list[bool], unit: str) -> str:
    """The runs of consecutive chosen values as text ("0.25 N", "3-5 N", joined by "and")."""
    runs, current = [], []
    for value, pick in zip(values, chosen, strict=True):
        if pick:
            current.append(value)
        elif current:
            runs.append(current)
            current = []
    if current:
        runs.append(current)
    words = [f"{r[0]:g} {unit}" if len(r) == 1 else f"{r[0]:g}-{r[-1]:g} {unit}" for r in runs]
    return " and ".join(words) if words else "none"


# ---- the alternating chain against the double container -----------------------------------

@dataclass(frozen=True)
class Efficiency:
    """A measure of how well a chain protects the wall."""

    short: str                        # its name in a sentence
    label: str                        # its name in a table
    unit: str
    scale: float                      # the measure's value times scale is in unit
    measure: Callable[[Run], float]
    worse: int                        # +1: a higher value protects worse; -1: a lower one


def transmitted_energy(beads: int) -> Callable[[Run], float]:
    """The most energy the bottom beads (that many) hold at once
    (analysis.measure.observables.held_energy), over the striker's energy."""
    def measure(run: Run) -> float:
        n = run.model.n_beads
        held = observables.held_energy(run.model, run.trajectory, n - beads + 1, n)
        return float(held.max() / run.model.striker_energy())
    return measure


def efficiencies(bottom_beads: int) -> dict[str, Efficiency]:
    """The measures of protection the alternating study computes: the claim's (the wall
    peak) and the other readings of "efficiency" (the claims' own measures where they have one)."""
    return {
        "wall_peak": Efficiency("wall peak", "wall peak", "N", 1.0, claims.wall_peak, +1),
        "impulse": Efficiency("impulse", "force impulse on the wall", "mN s", 1e3,
                              claims.on_signal("wall_N", metrics.impulse), +1),
        "ramp_time": Efficiency("ramp time", "ramp (rise) time at the wall", "µs", claims.US,
                                claims.on_signal("wall_N", metrics.rise_time), -1),
        "transmitted_energy": Efficiency(
            "transmitted energy", f"most energy in the bottom {bottom_beads} beads at once / "
            "striker's", "%", 100.0, transmitted_energy(bottom_beads), +1),
        "trapped_energy": Efficiency("trapped energy", "late energy in the PTFE / striker's",
                                     "%", 100.0, claims.late_soft_fraction, -1),
    }


def _spread(values: list[float]) -> dict:
    """Median and range of the finite values (a measure can be NaN: trapped energy while the
    striker still presses), and how many were not finite."""
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return {"median": None, "low": None, "high": None, "missing": len(values)}
    return {"median": float(np.median(finite)), "low": min(finite), "high": max(finite),
            "missing": len(values) - len(finite)}


def _arrangement(scene: Scene, factors: list[float], measures: dict[str, Efficiency]) -> dict:
    """Every measure on the scene's own run (nominal) and on each realisation."""
    nominal = simulate(scene)
    realised = [simulate(scenes.with_striker_speed_scaled(scene, f)) for f in factors]
    out = {}
    for name, m in measures.items():
        values = [m.measure(r) for r in realised]
        out[name] = {"nominal": m.measure(nominal), "values": values, **_spread(values)}
    return out


def _compare(alternating: dict, double: dict, measures: dict[str, Efficiency]) -> dict:
    """Per measure: whether the alternating chain protects worse than the double container
    by the medians, and whether every realisation of it does worse than every one of the
    double container (their ranges apart on the worse side)."""
    found = {}
    for name, m in measures.items():
        a, d = alternating[name], double[name]
        if a["median"] is None or d["median"] is None:
            found[name] = {"worse": None, "every_realisation": None}
            continue
        worse = m.worse * (a["median"] - d["median"]) > 0
        apart = (a["low"] > d["high"]) if m.worse > 0 else (a["high"] < d["low"])
        found[name] = {"worse": bool(worse), "every_realisation": bool(worse and apart)}
    return found


def alternating(config: dict, scenes_dir=paths.SCENES) -> dict:
    """The alternating chain against the double container (the claim alternating_worse under
    shock, and the same chains under the solitary striker): every reading of the chain and the
    double container on their own run and on realisations of the striker's speed, by each
    measure of efficiency; the claim's verdict on the median wall peaks."""
    measures = efficiencies(config["bottom_beads"])
    factors = striker_speed_factors(config["realisations"])
    loadings = {}
    for loading, key in LOADINGS.items():
        alt_name, double_name = CLAIMS[key].scenes
        alt, double = load_scene(alt_name, scenes_dir), load_scene(double_name, scenes_dir)
        arrangements = {"double_container": _arrangement(double, factors, measures)}
        for i, reading in enumerate(config["readings"]):
            chain_of = reading_chain(reading, alt, f"alternating.readings[{i}]")
            arrangements[reading["name"]] = _arrangement(replace(alt, chain=chain_of), factors,
                                                         measures)
        compared = {}
        for reading in config["readings"]:
            found = _compare(arrangements[reading["name"]], arrangements["double_container"],
                             measures)
            # the claim's own rule on the median wall peaks (its loading is the shock)
            found["wall_peak"]["claim_verdict"] = CLAIMS["alternating_worse"].verdict(
                (arrangements[reading["name"]]["wall_peak"]["median"],
                 arrangements["double_container"]["wall_peak"]["median"]))
            compared[reading["name"]] = found
        loadings[loading] = {"scenes": [alt_name, double_name],
                             "striker_mass_kg": alt.striker.mass,
                             "arrangements": arrangements, "compared": compared}
    double = load_scene(CLAIMS["alternating_worse"].scenes[1], scenes_dir)
    result = {
        "claim": "alternating_worse", "statement": CLAIMS["alternating_worse"].statement,
        "readings": [{"name": "double_container",
                      "label": f"double container {'-'.join(str(s.count) for s in double.chain)}"
                               " (the claim's)"}]
                    + [{"name": r["name"], "label": r["label"]} for r in config["readings"]],
        "measures": {n: {"short": m.short, "label": m.label, "unit": m.unit, "scale": m.scale,
                         "worse_when": "higher" if m.worse > 0 else "lower"}
                     for n, m in measures.items()},
        "realisations": {**config["realisations"], "striker_speed_factors": factors},
        "loadings": loadings,
        "runs": len(LOADINGS) * (1 + len(config["readings"])) * (1 + len(factors)),
    }
    result["conclusion"] = alternating_conclusion(result)
    return result


def _names(names: list[str], total: int) -> str:
    """Reading names as a sentence lists them ("all 4" when that is all of them)."""
    if not names:
        return "none"
    if len(names) == total and total > 1:
        return f"all {total} readings"
    quoted = [f"'{n.replace('_', ' ')}'" for n in names]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " and " + quoted[-1]


def alternating_conclusion(result: dict) -> str:
    """Under shock (the claim's loading): the readings in which the alternating chain's median
    wall peak is above the double container's (the paper's statement; and those in which every
    realisation is) and below it; by which other measures it protects worse in every
    realisation, in which readings; under the solitary striker, by the wall peak; and so where
    the paper's statement holds."""
    readings = [r["name"] for r in result["readings"][1:]]
    total = len(readings)
    spec = result["realisations"]
    measures = result["measures"]

    def worse(loading: str, measure: str, every: bool = False) -> list[str]:
        compared = result["loadings"][loading]["compared"]
        return [r for r in readings
                if compared[r][measure]["every_realisation" if every else "worse"]]

    shock = result["loadings"]["shock"]["arrangements"]
    double = shock["double_container"]["wall_peak"]["median"]
    higher = worse("shock", "wall_peak")
    lower = [r for r in readings if r not in higher]

    def peaks(names):
        return ", ".join(f"{shock[r]['wall_peak']['median']:.1f}" for r in names) + " N"

    text = (f"Under shock ({spec['count']} realisations, striker speeds within "
            f"±{percent(spec['striker_speed_spread'])}) the alternating chain's median wall peak is "
            f"above the double container's {double:.1f} N, as the paper says, ")
    if higher:
        text += (f"in {_names(higher, total)} ({peaks(higher)}; in every realisation in "
                 f"{_names(worse('shock', 'wall_peak', True), total)})")
    else:
        text += "in no reading"
    if lower:
        text += f" and below it in {_names(lower, total)} ({peaks(lower)})"
    robust = {m: worse("shock", m, True) for m in measures if m != "wall_peak"}
    found = [f"by the {measures[m]['short']} in {_names(names, total)}"
             for m, names in robust.items() if names]
    text += ("; in every realisation it protects worse " + ", ".join(found) if found else
             "; by no other measure does it protect worse in every realisation")
    text += (f"; under the solitary striker its wall peak is higher in "
             f"{_names(worse('solitary', 'wall_peak', True), total)}")
    everywhere = [measures[m]["short"] for m, names in robust.items() if len(names) == total]
    always = worse("shock", "wall_peak", True)
    by_median = [r for r in higher if r not in always]
    held = ([f"in every realisation in {_names(always, total)}"] if always else []) + \
        ([f"by the median only in {_names(by_median, total)}"] if by_median else [])
    reconciling = (f"the paper's statement holds for the shock wall peak {' and '.join(held)}"
                   if higher else "no reading reconciles the shock wall peak with the paper")
    if everywhere:
        reconciling += (f", and for the {' and the '.join(everywhere)} in every reading of "
                        "the chain")
    return f"{text}: {reconciling}."


# ---- gravity ------------------------------------------------------------------------------

def gravity(config: dict, scenes_dir=paths.SCENES) -> dict:
    """The single container's wall peak with and without gravity (the claim gravity_weak's
    scenes, measure and verdict) at each striker energy of the sweep, gravity's relative
    change of it and of the incident pulse (the claim incident_amplitude's measure), and the
    incident amplitude from which the change stays below claims.WEAK."""
    claim, incident = CLAIMS["gravity_weak"], CLAIMS["incident_amplitude"]
    pair = [load_scene(name, scenes_dir) for name in claim.scenes]
    points = []
    for factor in log_spaced(config["energy_factors"]):
        runs = [simulate(energy_scaled(scene, factor)) for scene in pair]
        peaks = claim.measure(*runs)
        amplitudes = incident.measure(*runs)
        points.append({"energy_factor": factor,
                       "striker_speed_m_s": float(-runs[0].model.velocity[0]),
                       "incident_amplitude_N": float(amplitudes[0]),
                       "incident_amplitude_no_gravity_N": float(amplitudes[1]),
                       "wall_peak_N": float(peaks[0]), "wall_peak_no_gravity_N": float(peaks[1]),
                       "wall_peak_change": float(peaks[0] / peaks[1] - 1),
                       "incident_change": float(amplitudes[0] / amplitudes[1] - 1),
                       "verdict": claim.verdict(peaks)})
    amplitude = [p["incident_amplitude_N"] for p in points]
    change = [p["wall_peak_change"] for p in points]
    start = weak_from(amplitude, change, claims.WEAK)
    result = {"claim": claim.key, "statement": claim.statement, "scenes": list(claim.scenes),
              "weak": claims.WEAK,
              "paper_amplitude_N": claims.paper_number(incident.paper_experimental),
              "points": points, "weak_from_amplitude_N": start,
              "weak_from_energy_factor": (None if start is None else
                                          interpolated([p["energy_factor"] for p in points],
                                                       amplitude, start)),
              "largest_incident_change": max(abs(p["incident_change"]) for p in points),
              "runs": 2 * len(points)}
    result["conclusion"] = gravity_conclusion(result)
    return result


def percent(fraction: float, digits: int = 0, sign: bool = False) -> str:
    """A fraction as the report writes a percentage ("-17.7 %")."""
    return f"{fraction * 100:{'+' if sign else ''}.{digits}f} %"


def gravity_conclusion(result: dict) -> str:
    """Whether gravity's effect on the wall peak is weak at the paper's incident amplitude,
    from which amplitude it is, and how large it is on the incident pulse itself."""
    weak, paper, start = result["weak"], result["paper_amplitude_N"], result["weak_from_amplitude_N"]
    nominal = next(p for p in result["points"] if p["energy_factor"] == 1.0)
    pulse = result["largest_incident_change"]
    on_pulse = (f"while it changes the incident pulse by at most {percent(pulse, 1)} at every "
                "energy swept")
    though = ", though its effect on the incident pulse is" if pulse < weak else ""
    if start is not None and start <= paper:
        return (f"Gravity changes the single container's wall peak by less than {percent(weak)} "
                f"from an incident amplitude of {start:.1f} N up, which includes the paper's "
                f"~{paper:g} N, {on_pulse}: the paper's amplitudes reconcile the model with it.")
    if start is None:
        highest = result["points"][-1]
        text = (f"Gravity changes the single container's wall peak by {percent(weak)} or more up "
                f"to the strongest striker swept ({highest['incident_amplitude_N']:.1f} N "
                f"incident, {percent(highest['wall_peak_change'], 1, True)})")
    else:
        text = (f"Gravity changes the single container's wall peak by less than {percent(weak)} "
                f"only from an incident amplitude of {start:.1f} N up "
                f"({result['weak_from_energy_factor']:.1f}x the paper's striker energy)")
    return (f"{text}; at the paper's striker energy ({nominal['incident_amplitude_N']:.1f} N "
            f"incident; the experiment's ~{paper:g} N) it changes it by "
            f"{percent(nominal['wall_peak_change'], 1, True)}, {on_pulse}: no amplitude near "
            f"the paper's makes gravity's effect on the wall peak weak{though}.")


# ---- precompression -----------------------------------------------------------------------

def precompression(config: dict, scenes_dir=paths.SCENES) -> dict:
    """The precompression claims (wall peak, impulse, pulse count: their scenes, measures and
    verdicts) at each added force of the sweep on the precompressed double container's top
    bead, against the plain double container run at the same timestep."""
    keys = STUDY_CLAIMS["precompression"]
    pre_name, plain_name = CLAIMS[keys[0]].scenes
    pre = load_scene(pre_name, scenes_dir)
    # the plain container at the precompressed one's timestep: at 0 N the two are one model
    plain = load_scene(plain_name, scenes_dir).with_run(timestep=pre.run.timestep)
    plain_run = simulate(plain)
    points = []
    for force in evenly_spaced(config["forces"], keep=pre.added_force.force):
        run = simulate(with_added_force(pre, force))
        found = {}
        for key in keys:
            values = tuple(float(v) for v in CLAIMS[key].measure(run, plain_run))
            verdict = CLAIMS[key].verdict(values)
            found[key] = {"values": list(values), "verdict": verdict, "holds": holds(verdict)}
        points.append({"added_force_N": force, "claims": found})
    result = {"claim": keys[0], "statement": CLAIMS[keys[0]].statement,
              "claims": {k: CLAIMS[k].statement for k in keys},
              "scenes": [pre_name, plain_name], "timestep_s": pre.run.timestep,
              "beads": list(pre.added_force.beads), "paper_force_N": pre.added_force.force,
              "points": points, "runs": 1 + len(points)}
    result["conclusion"] = precompression_conclusion(result)
    return result


def precompression_conclusion(result: dict) -> str:
    """At which added forces the wall peak is below the plain container's, whether the
    paper's force is among them, and where the impulse (the quantity the paper names) is lower."""
    keys = list(result["claims"])
    peak_key, impulse_key = keys[0], keys[1]
    forces = [p["added_force_N"] for p in result["points"]]
    paper = result["paper_force_N"]
    at = {p["added_force_N"]: p["claims"] for p in result["points"]}
    plain = at[forces[0]][peak_key]["values"][1]
    lower = [at[f][peak_key]["holds"] for f in forces]
    impulse = [at[f][impulse_key]["holds"] for f in forces]
    where = spans(forces, lower, "N")
    best = min(forces, key=lambda f: at[f][peak_key]["values"][0])
    text = (f"Over added forces of {forces[0]:g}-{forces[-1]:g} N the wall peak is below the "
            f"plain container's {plain:.2f} N at {where}")
    if any(lower):
        text += f" (lowest {at[best][peak_key]['values'][0]:.2f} N at {best:g} N)"
    text += (f", {'and' if at[paper][peak_key]['holds'] else 'not'} at the paper's {paper:g} N "
             f"(a peak of {at[paper][peak_key]['values'][0]:.2f} N), while the impulse is lower at "
             f"{spans(forces, impulse, 'N')}")
    if at[paper][peak_key]["holds"]:
        return text + ": the paper's added force reconciles the wall peak with the paper."
    own = (" and at the paper's own force the reduction the paper names, of the impulse, holds"
           if at[paper][impulse_key]["holds"] else
           " and at the paper's own force the impulse is not lower either")
    if lower[-1]:
        first = forces[max((i for i, low in enumerate(lower) if not low), default=-1) + 1]
        return (text + f": an added force from {first:g} N up, above the paper's, reconciles the "
                f"wall peak with the paper,{own}.")
    if any(lower):
        return text + f": only added forces of {where} reconcile the wall peak with the paper,{own}."
    return text + f": no added force swept reconciles the wall peak with the paper,{own}."


# ---- the steel wave speed -----------------------------------------------------------------

def formula_force(scene: Scene, speed: float) -> float:
    """The peak contact force (N) at which Nesterenko's formula (analysis.model.hertz) gives
    the speed in the material of the scene's top section (solved numerically)."""
    from scipy.optimize import brentq  # here: scipy costs 0.5 s to import
    m = scene.chain[0].material
    return float(brentq(lambda f: hertz.solitary_wave_speed(
        m.youngs_modulus, m.poisson_ratio, m.density, scene.bead_diameter, f) - speed,
        1e-12, 1e9, rtol=1e-12))


def speed_point(run: Run, factor: float, pairs) -> dict:
    """The claim steel_speed's numbers on a run (speed, incident amplitude, the formula's
    speed), its verdict, and the time-of-flight speed between each pair of beads."""
    claim = CLAIMS["steel_speed"]
    values = tuple(float(v) for v in claim.measure(run))
    between = {(a, b): claims.speed_between(a, b)(run) for a, b in pairs}
    return {"energy_factor": factor, "speed_m_s": values[0], "amplitude_N": values[1],
            "formula_m_s": values[2], "verdict": claim.verdict(values),
            "pairs": [{"beads": [a, b], "speed_m_s": float(found[0]),
                       "verdict": claim.verdict(found)} for (a, b), found in between.items()]}


def steel_speed(config: dict, scenes_dir=paths.SCENES) -> dict:
    """The claim steel_speed's time of flight at the pulse peak over striker energies; at the
    striker energies that give the experiment's incident amplitude and the measured speed
    (interpolated in the sweep, then each run), the speed between every sensor pair; and the
    peak force at which Nesterenko's formula gives the measured speed."""
    claim, incident = CLAIMS["steel_speed"], CLAIMS["incident_amplitude"]
    base = load_scene(claim.scenes[0], scenes_dir)
    pairs = [tuple(p) for p in config["sensor_pairs"]]
    measured = claims.paper_number(claim.paper_experimental)
    amplitude = claims.paper_number(incident.paper_experimental)
    points = [speed_point(simulate(energy_scaled(base, f)), f, pairs)
              for f in log_spaced(config["energy_factors"])]
    factors = [p["energy_factor"] for p in points]

    def run_at(x, values):
        factor = interpolated(factors, values, x)
        return None if factor is None else speed_point(simulate(energy_scaled(base, factor)),
                                                        factor, pairs)

    at_amplitude = run_at(amplitude, [p["amplitude_N"] for p in points])
    at_speed = run_at(measured, [p["speed_m_s"] for p in points])
    result = {"claim": claim.key, "statement": claim.statement, "scene": base.name,
              "measured_m_s": measured, "paper_amplitude_N": amplitude,
              "output_interval_s": base.run.output_interval, "points": points,
              "nominal": next(p for p in points if p["energy_factor"] == 1.0),
              "at_paper_amplitude": at_amplitude, "at_measured_speed": at_speed,
              "formula_force_N": formula_force(base, measured),
              "amplitude_verdict": (None if at_speed is None else
                                    incident.verdict((at_speed["amplitude_N"],))),
              "runs": len(points) + (at_amplitude is not None) + (at_speed is not None)}
    result["conclusion"] = steel_speed_conclusion(result)
    return result


def steel_speed_conclusion(result: dict) -> str:
    """At which incident amplitude the model's time of flight gives the measured speed, against
    the experiment's amplitude, and whether any sensor pair gives it at that amplitude."""
    measured, paper = result["measured_m_s"], result["paper_amplitude_N"]
    at_speed, at_amp = result["at_measured_speed"], result["at_paper_amplitude"]
    if at_amp is None:
        return (f"The sweep does not reach the experiment's ~{paper:g} N incident amplitude, so "
                "it cannot say what reconciles the model with the measured speed.")
    pair_speeds = [p["speed_m_s"] for p in at_amp["pairs"]]
    fitting = [p["beads"] for p in at_amp["pairs"] if holds(p["verdict"])]
    there = (f"where the time of flight gives {at_amp['speed_m_s']:.0f} m/s and the sensor pairs "
             f"{min(pair_speeds):.0f}-{max(pair_speeds):.0f} m/s")
    if at_speed is None:
        text = (f"The model's speed stays above the measured {measured:g} m/s down to the "
                f"weakest striker swept ({result['points'][0]['amplitude_N']:.2f} N incident), "
                f"and at the experiment's ~{paper:g} N it is {at_amp['speed_m_s']:.0f} m/s")
        amplitude_fits = False
    else:
        text = (f"The model's time of flight gives the measured {measured:g} m/s only near an "
                f"incident amplitude of {at_speed['amplitude_N']:.2f} N "
                f"({at_speed['energy_factor']:.3g}x the paper's striker energy, where the run "
                f"gives {at_speed['speed_m_s']:.0f} m/s; Nesterenko's formula: a peak contact "
                f"force of {result['formula_force_N']:.2f} N), "
                f"{paper / at_speed['amplitude_N']:.0f} times below the experiment's ~{paper:g} N, "
                + there)
        amplitude_fits = holds(result["amplitude_verdict"])
    if amplitude_fits:
        return text + ": the experiment's amplitude reconciles the model with the measured speed."
    if fitting:
        return (text + ": only the sensor pair" + ("s " if len(fitting) > 1 else " ")
                + ", ".join(f"{a}-{b}" for a, b in fitting) + " reconciles the model with the "
                "measured speed at the experiment's amplitude.")
    return (text + ": neither the experiment's amplitude nor any choice of sensor pair reconciles "
            "the model with the measured speed.")


STUDIES: dict[str, Callable[..., dict]] = {"alternating": alternating, "gravity": gravity,
                                           "precompression": precompression,
                                           "steel_speed": steel_speed}
