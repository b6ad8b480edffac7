"""The study of the claim steel_speed: the solitary wave's speed in the top steel section.

The paper measures the speed at an incident amplitude (the claim incident_amplitude's). The
study sweeps the striker's energy and finds at which amplitude the claim's time of flight
gives the measured speed, what the speed is at the experiment's amplitude, how much the choice
of sensor pair matters, and which peak force Nesterenko's formula needs for that speed.
"""

import numpy as np

from analysis import paths
from analysis.measure.runs import Run
from analysis.model import hertz
from analysis.paper import claims
from analysis.plots.style import plt, scene_label
from analysis.setup.scenes import Scene
from analysis.studies.disagreements.common import (
    PAPER,
    claims_named,
    energy_scaled,
    finish,
    holds,
    interpolated,
    load_scene,
    log_spaced,
    plain_log,
    simulate,
)

# The claim examined, and the claim whose paper value (the experiment's amplitude) it uses.
CLAIMS = claims_named("steel_speed", "incident_amplitude")
CLAIM, INCIDENT = CLAIMS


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
    values = tuple(float(v) for v in CLAIM.measure(run))
    between = {(a, b): claims.speed_between(a, b)(run) for a, b in pairs}
    return {"energy_factor": factor, "speed_m_s": values[0], "amplitude_N": values[1],
            "formula_m_s": values[2], "verdict": CLAIM.verdict(values),
            "pairs": [{"beads": [a, b], "speed_m_s": float(found[0]),
                       "verdict": CLAIM.verdict(found)} for (a, b), found in between.items()]}


def run(config: dict, scenes_dir=paths.SCENES) -> dict:
    """The claim steel_speed's time of flight at the pulse peak over striker energies; at the
    striker energies that give the experiment's incident amplitude and the measured speed
    (interpolated in the sweep, then each run), the speed between every sensor pair; and the
    peak force at which Nesterenko's formula gives the measured speed."""
    base = load_scene(CLAIM.scenes[0], scenes_dir)
    pairs = [tuple(p) for p in config["sensor_pairs"]]
    measured = claims.paper_number(CLAIM.paper_experimental)
    amplitude = claims.paper_number(INCIDENT.paper_experimental)
    points = [speed_point(simulate(energy_scaled(base, f)), f, pairs)
              for f in log_spaced(config["energy_factors"])]
    factors = [p["energy_factor"] for p in points]

    def run_at(x, values):
        factor = interpolated(factors, values, x)
        return None if factor is None else speed_point(simulate(energy_scaled(base, factor)),
                                                        factor, pairs)

    at_amplitude = run_at(amplitude, [p["amplitude_N"] for p in points])
    at_speed = run_at(measured, [p["speed_m_s"] for p in points])
    result = {"claim": CLAIM.key, "statement": CLAIM.statement, "scene": base.name,
              "measured_m_s": measured, "paper_amplitude_N": amplitude,
              "output_interval_s": base.run.output_interval, "points": points,
              "nominal": next(p for p in points if p["energy_factor"] == 1.0),
              "at_paper_amplitude": at_amplitude, "at_measured_speed": at_speed,
              "formula_force_N": formula_force(base, measured),
              "amplitude_verdict": (None if at_speed is None else
                                    INCIDENT.verdict((at_speed["amplitude_N"],))),
              "runs": len(points) + (at_amplitude is not None) + (at_speed is not None)}
    result["conclusion"] = conclusion(result)
    return result


def conclusion(result: dict) -> str:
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


def figure(result: dict, base):
    """The speed in the steel (time of flight at the pulse peak) and Nesterenko's formula
    against the incident amplitude; and the speed between each sensor pair at the scene's and
    at the experiment's amplitude."""
    points = result["points"]
    amplitude = [p["amplitude_N"] for p in points]
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.5, 3.6),
                                      gridspec_kw={"width_ratios": (1.6, 1.0)})
    left.loglog(amplitude, [p["speed_m_s"] for p in points], "o", ms=3.5, color="k",
                label="time of flight at the pulse peak (the claim's beads)")
    left.loglog(amplitude, [p["formula_m_s"] for p in points], "-", color="C0", lw=1,
                label="Nesterenko's formula at the peak contact force")
    for key, marker, text in (("at_measured_speed", "D", "run at the measured speed"),
                              ("at_paper_amplitude", "s", "run at the experiment's amplitude")):
        if result[key] is not None:
            left.plot(result[key]["amplitude_N"], result[key]["speed_m_s"], marker, ms=6,
                      mfc="none", color="C1", label=text)
    left.axhline(result["measured_m_s"], **PAPER, label=f"measured {result['measured_m_s']:g} m/s")
    left.axvline(result["paper_amplitude_N"], color="C2", lw=0.9, ls=":",
                 label=f"the experiment's ~{result['paper_amplitude_N']:g} N")
    left.set_xlabel("incident amplitude at the top sensor (N)")
    left.set_ylabel("wave speed in the steel (m/s)")
    left.legend(fontsize=6.5)
    plain_log(left)
    cases = _cases(result, "the scenes' striker", "at the experiment's amplitude")
    width = 0.8 / len(cases)
    pairs = [f"{a}-{b}" for a, b in (p["beads"] for p in cases[0][0]["pairs"])]
    for j, (case, label) in enumerate(cases):
        x = np.arange(len(pairs)) + (j - (len(cases) - 1) / 2) * width
        right.bar(x, [p["speed_m_s"] for p in case["pairs"]], width, color=f"C{j}",
                  alpha=0.7, label=f"{label} ({case['amplitude_N']:.1f} N)")
    right.axhline(result["measured_m_s"], **PAPER, label=f"measured {result['measured_m_s']:g} m/s")
    right.set_xticks(np.arange(len(pairs)), pairs)
    right.set_xlabel("sensor pair (beads)")
    right.set_ylabel("time-of-flight speed (m/s)")
    right.set_ylim(0, 1.25 * max(p["speed_m_s"] for c, _ in cases for p in c["pairs"]))
    right.legend(fontsize=6.5, loc="upper left")
    return finish(fig, f"Solitary wave speed in the top steel section "
                  f"({scene_label(result['scene'])}), over striker energies", base)


def _cases(result: dict, nominal: str, at_amplitude: str) -> list[tuple[dict, str]]:
    """The runs whose sensor pairs are compared, with their labels: the scene's own striker,
    and the run at the experiment's amplitude if the sweep reached it."""
    cases = [(result["nominal"], nominal)]
    if result["at_paper_amplitude"] is not None:
        cases.append((result["at_paper_amplitude"], at_amplitude))
    return cases


def table(result: dict) -> dict:
    """The report's tables: per striker energy (and the interpolated runs), the amplitude, the
    speed, the formula's speed and the claim's verdict (and the value it is against); each
    sensor pair's speed in each case."""
    checks = {"at_measured_speed": "run at the measured speed (interpolated)",
              "at_paper_amplitude": "run at the experiment's amplitude (interpolated)"}
    points = [(p, "the scenes' striker" if p["energy_factor"] == 1.0 else "")
              for p in result["points"]]
    points += [(result[k], label) for k, label in checks.items() if result[k] is not None]
    rows = [{"factor": f"{p['energy_factor']:.3g}", "note": note,
             "amplitude": f"{p['amplitude_N']:.2f}", "speed": f"{p['speed_m_s']:.0f}",
             "formula": f"{p['formula_m_s']:.0f}", "verdict": p["verdict"].split(" (")[0]}
            for p, note in sorted(points, key=lambda pn: pn[0]["energy_factor"])]
    cases = _cases(result, "the scenes' striker", "the experiment's amplitude")
    pairs = [{"beads": f"{a}-{b}",
              "speeds": [f"{case['pairs'][i]['speed_m_s']:.0f}" for case, _ in cases]}
             for i, (a, b) in enumerate(p["beads"] for p in result["nominal"]["pairs"])]
    return {"rows": rows, "pairs": pairs,
            "cases": [f"{label} ({case['amplitude_N']:.2f} N)" for case, label in cases],
            "formula_force": f"{result['formula_force_N']:.2f}",
            "verdict_against": CLAIM.verdict.against}
