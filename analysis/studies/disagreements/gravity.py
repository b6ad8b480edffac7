"""The study of the claim gravity_weak: gravity's effect on the single container's wall peak.

The paper says gravity has "a weak effect at the investigated pulse amplitudes". The study
sweeps the striker's energy (the claim's scenes, with and without gravity) and finds from
which incident amplitude (the claim incident_amplitude's measure) gravity's change of the wall
peak stays below claims.WEAK, against the experiment's amplitude.
"""

import numpy as np

from analysis import paths
from analysis.paper import claims
from analysis.paper.claims import percent
from analysis.plots.style import plt, scene_label
from analysis.studies.disagreements.common import (
    PAPER,
    claims_named,
    energy_scaled,
    finish,
    interpolated,
    load_scene,
    log_spaced,
    plain_log,
    simulate,
    weak_from,
)

# The claim examined, and the claim whose measure (the incident amplitude) it uses.
CLAIMS = claims_named("gravity_weak", "incident_amplitude")
CLAIM, INCIDENT = CLAIMS


def run(config: dict, scenes_dir=paths.SCENES) -> dict:
    """The single container's wall peak with and without gravity (the claim gravity_weak's
    scenes, measure and verdict) at each striker energy of the sweep, gravity's relative
    change of it and of the incident pulse (the claim incident_amplitude's measure), and the
    incident amplitude from which the change stays below claims.WEAK."""
    pair = [load_scene(name, scenes_dir) for name in CLAIM.scenes]
    points = []
    for factor in log_spaced(config["energy_factors"]):
        runs = [simulate(energy_scaled(scene, factor)) for scene in pair]
        peaks = CLAIM.measure(*runs)
        amplitudes = INCIDENT.measure(*runs)
        points.append({"energy_factor": factor,
                       "striker_speed_m_s": float(-runs[0].model.velocity[0]),
                       "incident_amplitude_N": float(amplitudes[0]),
                       "incident_amplitude_no_gravity_N": float(amplitudes[1]),
                       "wall_peak_N": float(peaks[0]), "wall_peak_no_gravity_N": float(peaks[1]),
                       "wall_peak_change": float(peaks[0] / peaks[1] - 1),
                       "incident_change": float(amplitudes[0] / amplitudes[1] - 1),
                       "verdict": CLAIM.verdict(peaks)})
    amplitude = [p["incident_amplitude_N"] for p in points]
    change = [p["wall_peak_change"] for p in points]
    start = weak_from(amplitude, change, claims.WEAK)
    result = {"claim": CLAIM.key, "statement": CLAIM.statement, "scenes": list(CLAIM.scenes),
              "weak": claims.WEAK,
              "paper_amplitude_N": claims.paper_number(INCIDENT.paper_experimental),
              "points": points, "weak_from_amplitude_N": start,
              "weak_from_energy_factor": (None if start is None else
                                          interpolated([p["energy_factor"] for p in points],
                                                       amplitude, start)),
              "largest_incident_change": max(abs(p["incident_change"]) for p in points),
              "runs": 2 * len(points)}
    result["conclusion"] = conclusion(result)
    return result


def conclusion(result: dict) -> str:
    """Whether gravity's effect on the wall peak is weak at the paper's incident amplitude,
    from which amplitude it is, and how large it is on the incident pulse itself."""
    weak, paper, start = result["weak"], result["paper_amplitude_N"], result["weak_from_amplitude_N"]
    nominal = next(p for p in result["points"] if p["energy_factor"] == 1.0)
    pulse = result["largest_incident_change"]
    on_pulse = (f"while it changes the incident pulse by at most "
                f"{percent(pulse, 1, edges=(weak,))} at every energy swept")
    though = ", though its effect on the incident pulse is" if pulse < weak else ""
    if start is not None and start <= paper:
        return (f"Gravity changes the single container's wall peak by less than {percent(weak)} "
                f"from an incident amplitude of {start:.1f} N up, which includes the paper's "
                f"~{paper:g} N, {on_pulse}: the paper's amplitudes reconcile the model with it.")
    if start is None:
        highest = result["points"][-1]
        text = (f"Gravity changes the single container's wall peak by {percent(weak)} or more up "
                f"to the strongest striker swept ({highest['incident_amplitude_N']:.1f} N "
                f"incident, {percent(highest['wall_peak_change'], 1, True, (weak,))})")
    else:
        text = (f"Gravity changes the single container's wall peak by less than {percent(weak)} "
                f"only from an incident amplitude of {start:.1f} N up "
                f"({result['weak_from_energy_factor']:.1f}x the paper's striker energy)")
    return (f"{text}; at the paper's striker energy ({nominal['incident_amplitude_N']:.1f} N "
            f"incident; the experiment's ~{paper:g} N) it changes it by "
            f"{percent(nominal['wall_peak_change'], 1, True, (weak,))}, {on_pulse}: no amplitude "
            f"near the paper's makes gravity's effect on the wall peak weak{though}.")


def figure(result: dict, base):
    """The single container's wall peak with and without gravity against the incident
    amplitude, and gravity's relative change of it and of the incident pulse."""
    points = result["points"]
    amplitude = np.array([p["incident_amplitude_N"] for p in points])
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.0, 3.4))
    left.loglog(amplitude, [p["wall_peak_N"] for p in points], "o-", ms=3, color="k",
                label="with gravity")
    left.loglog(amplitude, [p["wall_peak_no_gravity_N"] for p in points], "s--", ms=3,
                color="C0", mfc="none", label="without gravity")
    left.set_ylabel("wall peak (N)")
    right.semilogx(amplitude, [100 * p["wall_peak_change"] for p in points], "o-", ms=3,
                   color="k", label="wall peak")
    right.semilogx(amplitude, [100 * p["incident_change"] for p in points], "^-", ms=3,
                   color="C2", label="incident pulse (top sensor)")
    weak = 100 * result["weak"]
    right.axhspan(-weak, weak, color="0.92", zorder=0, label=f"within ±{weak:g} % (weak)")
    right.axhline(0, color="0.6", lw=0.6)
    right.set_ylabel("change with gravity (%)")
    if result["weak_from_amplitude_N"] is not None:
        right.axvline(result["weak_from_amplitude_N"], color="C1", lw=0.9)
        right.annotate(f"weak from {result['weak_from_amplitude_N']:.1f} N",
                       (result["weak_from_amplitude_N"], -weak), xytext=(4, -12),
                       textcoords="offset points", fontsize=7, color="C1")
    for ax in (left, right):
        ax.axvline(result["paper_amplitude_N"], **PAPER,
                   label=f"the experiment's ~{result['paper_amplitude_N']:g} N")
        ax.set_xlabel("incident amplitude at the top sensor, with gravity (N)")
        ax.legend(fontsize=7)
    plain_log(left)
    plain_log(right, "x")
    return finish(fig, f"Gravity's effect on the single container "
                  f"({scene_label(result['scenes'][0])}, with and without gravity), over striker "
                  "energies", base)


def table(result: dict) -> dict:
    """The report's table: per striker energy, the incident amplitude and the wall peak with
    and without gravity, their changes and the claim's verdict; from where the change is weak."""
    rows = [{"factor": f"{p['energy_factor']:.3g}", "speed": f"{p['striker_speed_m_s']:.3f}",
             "incident": f"{p['incident_amplitude_N']:.2f} / {p['incident_amplitude_no_gravity_N']:.2f}",
             "incident_change": percent(p["incident_change"], 2, True, (result["weak"],)),
             "wall": f"{p['wall_peak_N']:.2f} / {p['wall_peak_no_gravity_N']:.2f}",
             "wall_change": percent(p["wall_peak_change"], 1, True, (result["weak"],)),
             "verdict": p["verdict"].split(":")[0]} for p in result["points"]]
    start = result["weak_from_amplitude_N"]
    return {"rows": rows, "weak": f"{result['weak'] * 100:g} %",
            "weak_from": "not within the sweep" if start is None else
            f"{start:.1f} N incident ({result['weak_from_energy_factor']:.2f}x the striker energy)"}
