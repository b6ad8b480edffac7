"""The paper's claims, each beside what both codes computed.

A claim names the scenes it needs, measures a tuple of numbers on one engine's results
(with the methods of analysis.metrics), formats them, and judges them against the paper
in words. Nothing here is tuned to the paper: the verdict rules are fixed bands around the
paper's value or the direction of the effect the paper describes.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from analysis import hertz, metrics, observables
from analysis.results import Results
from analysis.trajectory import ENGINES

D = 4.76e-3  # bead diameter (m) of every paper scene


@dataclass(frozen=True)
class Claim:
    key: str
    statement: str          # the paper's claim, in its words
    paper_numerical: str    # the paper's computed value ("" if it gives none)
    paper_experimental: str
    scenes: tuple[str, ...]
    measure: Callable[[Results, str], tuple]  # (results, engine) -> numbers
    show: Callable[[tuple], str]
    judge: Callable[[tuple], str]             # numbers -> verdict in words


def near(target: float, unit: str = "", scale: float = 1.0):
    """Verdict against a paper value: within 10 % agrees, within 30 % is close, else differs."""
    def judge(values):
        value = values[0] * scale
        off = (value - target) / target
        words = f"{abs(off):.0%} {'above' if off > 0 else 'below'} the paper's {target:g}{unit}"
        if abs(off) <= 0.10:
            return f"agrees ({words})"
        if abs(off) <= 0.30:
            return f"close ({words})"
        return f"differs ({words})"
    return judge


def direction(holds: Callable[[tuple], bool], yes: str, no: str):
    return lambda values: f"agrees: {yes}" if holds(values) else f"does not agree: {no}"


# ---- measurements -----------------------------------------------------------------------

def _t(r, scene, engine):
    return r.signals(scene, engine)["time_s"].to_numpy()


def wall_peak(scene):
    return lambda r, e: (observables.wall_peak(r.signals(scene, e))[0],)


def wall_peak_ratio(top, bottom):
    return lambda r, e: (observables.wall_peak(r.signals(top, e))[0]
                         / observables.wall_peak(r.signals(bottom, e))[0],)


def _bead_force(r, scene, engine, bead):
    return observables.sensor_force(r.model(scene), r.trajectory(scene, engine), bead)


def speed_between(scene, first, last, material):
    """Speed from bead first to bead last, its amplitude at bead first, and Nesterenko's
    speed for that amplitude (the formula takes the contact force, so the largest contact
    force of the pulse between the two beads)."""
    def measure(r, e):
        t = _t(r, scene, e)
        v = metrics.speed(t, _bead_force(r, scene, e, first), _bead_force(r, scene, e, last),
                          (last - first) * D)
        amplitude = metrics.dynamic(_bead_force(r, scene, e, first)).max()
        traj = r.trajectory(scene, e)
        f_m = metrics.dynamic(traj.contact_force_N[:, first:last].max(axis=1)).max()
        m = r.model(scene).scene.chain
        mat = next(s.material for s in m if s.material.name == material)
        return v, amplitude, hertz.solitary_wave_speed(mat.youngs_modulus, mat.poisson_ratio,
                                                       mat.density, D, f_m)
    return measure


def leak(scene, soft, below, top_contact, bottom_contact):
    def measure(r, e):
        s, traj = r.signals(scene, e), r.trajectory(scene, e)
        return (metrics.first_rebound_leak(s["time_s"].to_numpy(), s[soft].to_numpy(),
                                           s[below].to_numpy(), traj.contact_force_N[:, top_contact],
                                           traj.contact_force_N[:, bottom_contact]),)
    return measure


def soft_energy(r, scene, e):
    """Energy held in all PTFE sections as a fraction of the striker's energy."""
    s = r.signals(scene, e)
    columns = [c for c in s.columns if c.startswith("energy_ptfe")]
    return s[columns].sum(axis=1).to_numpy() / r.model(scene).striker_energy()


def late_soft_fraction(r, scene, e):
    """Energy still trapped: the mean fraction of the striker's energy held in the soft
    sections over the last quarter of the run, once the striker has left the chain (its
    contact with bead 1 open for good); NaN if the striker is still pressing then."""
    fraction = soft_energy(r, scene, e)
    traj = r.trajectory(scene, e)
    touching = np.flatnonzero(traj.contact_force_N[:, 0] > 0.0)
    start = max(3 * fraction.size // 4, int(touching[-1]) + 1 if touching.size else 0)
    return float(fraction[start:].mean()) if start < fraction.size else float("nan")


def on_signal(scene, column, metric):
    return lambda r, e: (metric(_t(r, scene, e), r.signals(scene, e)[column].to_numpy()),)


def pair(measure_a, measure_b):
    return lambda r, e: measure_a(r, e) + measure_b(r, e)


def on_both(scene_a, scene_b, column, metric):
    """The same metric of the same signal in two scenes: (value in a, value in b)."""
    return pair(on_signal(scene_a, column, metric), on_signal(scene_b, column, metric))


# ---- the claims ---------------------------------------------------------------------------

S, X = "_solitary", "_shock"
U, SC, DC, PC, AL = ("uniform_steel", "single_container", "double_container",
                     "double_container_precompressed", "alternating")
us = 1e6


def _claims() -> list[Claim]:
    return [
        Claim("uniform_wall", "Wall force of the uniform steel chain, solitary loading",
              "~20 N", "", (U + S,), wall_peak(U + S), lambda v: f"{v[0]:.2f} N",
              lambda v: near(20.0, " N")(v) + "; calibrated: the drop height was chosen to give it"),
        Claim("single_wall", "Wall force of the single container (first and largest pulse)",
              "6.7 N", "", (SC + S,), wall_peak(SC + S), lambda v: f"{v[0]:.2f} N",
              near(6.7, " N")),
        Claim("uniform_over_single", "Single container reduces the wall force vs uniform steel",
              "~3x", "~5x", (U + S, SC + S), wall_peak_ratio(U + S, SC + S),
              lambda v: f"{v[0]:.2f}x", near(3.0, "x")),
        Claim("single_over_double", "Double container reduces it further vs the single",
              "3.4x", "2.4x", (SC + S, DC + S), wall_peak_ratio(SC + S, DC + S),
              lambda v: f"{v[0]:.2f}x", near(3.4, "x")),
        Claim("uniform_over_double", "Double container vs uniform steel chain",
              "~10x", "", (U + S, DC + S), wall_peak_ratio(U + S, DC + S),
              lambda v: f"{v[0]:.2f}x", near(10.0, "x")),
        Claim("first_rebound_leak", "Energy leaked by the single container's PTFE at the first "
              "rebound", "~28%", "", (SC + S,),
              leak(SC + S, "energy_ptfe_1_J", "energy_steel316_2_J", 11, 21),
              lambda v: f"{v[0]:.1%}", near(28.0, " %", scale=100.0)),
        Claim("incident_length", "Length of the incident solitary pulse (top sensor, single "
              "container)", "", "~40 us", (SC + S,), on_signal(SC + S, "top_N", metrics.pulse_width),
              lambda v: f"{v[0] * us:.1f} us", near(40.0, " us", scale=us)),
        Claim("incident_amplitude", "Amplitude of the incident pulse (top sensor, single container)",
              "", "~8 N", (SC + S,), on_signal(SC + S, "top_N", lambda t, f: metrics.dynamic(f).max()),
              lambda v: f"{v[0]:.2f} N", near(8.0, " N")),
        Claim("double_train", "Train reaching the wall of the double container lasts over 1000 us",
              "", "> 1000 us", (DC + S,), on_signal(DC + S, "wall_N", metrics.train_duration),
              lambda v: f"{v[0] * us:.0f} us",
              direction(lambda v: v[0] > 1e-3, "longer than 1000 us", "shorter than 1000 us")),
        Claim("steel_speed", "Solitary wave speed in the steel section (single container, "
              "beads 4 to 10)", "", "357 m/s", (SC + S,), speed_between(SC + S, 4, 10, "steel316"),
              lambda v: f"{v[0]:.0f} m/s at {v[1]:.2f} N (formula: {v[2]:.0f} m/s)",
              near(357.0, " m/s")),
        Claim("ptfe_speed", "Signal speed in the PTFE section (single container, beads 13 to 20)",
              "", "137.4 m/s", (SC + S,), speed_between(SC + S, 13, 20, "ptfe"),
              lambda v: f"{v[0]:.0f} m/s at {v[1]:.2f} N (formula: {v[2]:.0f} m/s)",
              near(137.4, " m/s")),
        Claim("double_traps_longer", "The double container keeps the energy trapped longer than "
              "the single (late energy in PTFE / striker energy)", "", "",
              (SC + S, DC + S), lambda r, e: (late_soft_fraction(r, DC + S, e),
                                              late_soft_fraction(r, SC + S, e)),
              lambda v: f"double {v[0]:.1%}, single {v[1]:.1%}",
              direction(lambda v: v[0] > v[1], "the double container holds more",
                        "the single container holds as much or more")),
        Claim("shock_transformer", "Under shock the soft sections transform rather than trap "
              "(late energy in PTFE / striker energy, double container)", "", "",
              (DC + X, DC + S), lambda r, e: (late_soft_fraction(r, DC + X, e),
                                              late_soft_fraction(r, DC + S, e)),
              lambda v: f"shock {v[0]:.1%}, solitary {v[1]:.1%}",
              direction(lambda v: v[0] < 0.5 * v[1], "shock leaves less than half the "
                        "solitary fraction trapped", "shock leaves a comparable fraction trapped")),
        Claim("shock_rise", "Double container drastically lengthens the wall's ramp (rise) time "
              "under shock", "", "", (U + X, DC + X),
              on_both(DC + X, U + X, "wall_N", metrics.rise_time),
              lambda v: f"double {v[0] * us:.0f} us, uniform {v[1] * us:.0f} us",
              direction(lambda v: v[0] > 3 * v[1], "over 3x longer", "not 3x longer")),
        Claim("alternating_worse", "The alternating chain protects the wall worse than the double "
              "container (shock wall peak)", "", "", (AL + X, DC + X),
              pair(wall_peak(AL + X), wall_peak(DC + X)),
              lambda v: f"alternating {v[0]:.1f} N, double {v[1]:.1f} N",
              direction(lambda v: v[0] > v[1], "higher wall peak in the alternating chain",
                        "the alternating chain gives the lower wall peak")),
        Claim("alternating_no_reflections", "The alternating chain responds as a homogenised "
              "chain without reflected pulses (pulses at the top sensor, solitary)", "", "",
              (AL + S, DC + S), on_both(AL + S, DC + S, "top_N", metrics.pulse_count),
              lambda v: f"alternating {v[0]:.0f}, double {v[1]:.0f}",
              direction(lambda v: v[0] < v[1], "fewer pulses at the top sensor",
                        "as many reflected pulses or more")),
        Claim("precompression_impulse", "Precompression (2.38 N) reduces the force impulse on the "
              "wall (double container, solitary)", "", "", (PC + S, DC + S),
              on_both(PC + S, DC + S, "wall_N", metrics.impulse),
              lambda v: f"{v[0] * 1e3:.3f} vs {v[1] * 1e3:.3f} mN s",
              direction(lambda v: v[0] < v[1], "smaller impulse with precompression",
                        "no smaller impulse")),
        Claim("precompression_pulses", "Precompression splits the wall signal into more separate "
              "pulses", "", "", (PC + S, DC + S),
              on_both(PC + S, DC + S, "wall_N", metrics.pulse_count),
              lambda v: f"{v[0]:.0f} vs {v[1]:.0f} pulses",
              direction(lambda v: v[0] > v[1], "more pulses", "not more pulses")),
        Claim("precompression_speed", "Precompression speeds up the signal (arrival at the wall)",
              "", "", (PC + S, DC + S), on_both(PC + S, DC + S, "wall_N", metrics.arrival_time),
              lambda v: f"{v[0] * us:.0f} vs {v[1] * us:.0f} us",
              direction(lambda v: v[0] < v[1], "earlier arrival", "no earlier arrival")),
        Claim("precompression_reflections", "Precompression creates multiple reflected pulses at "
              "the top sensor", "", "", (PC + S, DC + S),
              on_both(PC + S, DC + S, "top_N", metrics.pulse_count),
              lambda v: f"{v[0]:.0f} vs {v[1]:.0f} pulses",
              direction(lambda v: v[0] > v[1], "more pulses", "not more pulses")),
        Claim("precompression_peak", "Precompression reduces the wall force (wall peak)", "", "",
              (PC + S, DC + S), pair(wall_peak(PC + S), wall_peak(DC + S)),
              lambda v: f"{v[0]:.2f} vs {v[1]:.2f} N",
              direction(lambda v: v[0] < v[1], "lower peak", "the peak is not lower")),
        Claim("gravity_weak", "Gravity has a weak effect at these amplitudes (single container "
              "wall peak with and without gravity)", "", "", (SC + S, SC + S + "_no_gravity"),
              pair(wall_peak(SC + S), wall_peak(SC + S + "_no_gravity")),
              lambda v: f"{v[0]:.2f} vs {v[1]:.2f} N ({v[0] / v[1] - 1:+.0%})",
              direction(lambda v: abs(v[0] / v[1] - 1) < 0.10, "under 10 % change",
                        "gravity changes the wall peak by 10 % or more")),
    ]


CLAIMS = _claims()


def evaluate(results: Results, available: set[str], horizons: dict[str, float] | None = None
             ) -> list[dict]:
    """Rows of the claims table for the claims whose scenes are all in ``available``.

    ``horizons`` maps a chaotic scene to its predictability horizon (s, analysis.compare):
    a claim using such a scene says so, since its values past the horizon are one sample
    of a chaotic evolution, and the two codes may then differ."""
    horizons = horizons or {}
    rows = []
    for claim in CLAIMS:
        if not set(claim.scenes) <= available:
            continue
        values = {e: tuple(float(x) for x in claim.measure(results, e)) for e in ENGINES}
        verdicts = {e: claim.judge(values[e]) for e in ENGINES}
        verdict = verdicts["lammps"]
        if verdicts["reference"] != verdict:
            verdict += f" (reference: {verdicts['reference']})"
        chaotic = [f"{s} after {horizons[s] * 1e3:.2f} ms" for s in claim.scenes if s in horizons]
        if chaotic:
            verdict += "; chaotic: " + ", ".join(chaotic)
        rows.append({"key": claim.key, "claim": claim.statement,
                     "paper_numerical": claim.paper_numerical or "-",
                     "paper_experimental": claim.paper_experimental or "-",
                     "reference": claim.show(values["reference"]),
                     "lammps": claim.show(values["lammps"]), "verdict": verdict,
                     "values": {e: list(v) for e, v in values.items()}})
    return rows

