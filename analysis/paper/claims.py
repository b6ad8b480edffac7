"""The paper's claims, each a record beside what both codes computed.

A claim names its scenes once (by file name), a ``measure`` that takes one ``Run`` per scene,
in that order, and returns a tuple of numbers (with the methods of analysis.measure), how to
``show`` them, and a ``verdict`` rule. Sections and contacts come from each run's model.
Nothing here is tuned to the paper: a verdict is a fixed band around one of the paper's two
values, numerical or experimental, which it names (``Near``), or the direction of the effect
the paper describes (``Direction``).

``evaluate`` takes any RunSource (analysis.measure.runs): a results folder or runs held
in memory.
"""

import re
from collections.abc import Callable
from dataclasses import dataclass, replace
from decimal import Decimal

import numpy as np

from analysis.engines import ENGINES
from analysis.measure import metrics, observables
from analysis.measure.runs import Run, RunSource, run_of
from analysis.model import hertz

# ---- verdict rules ------------------------------------------------------------------------

PAPER_KINDS = ("numerical", "experimental")  # a claim's two paper values: paper_<kind>
AGREES, CLOSE = 0.10, 0.30  # Near's bands: a gap up to AGREES agrees, up to CLOSE is close
BANDS = (AGREES, CLOSE)


def paper_number(text: str) -> float | None:
    """The number in a paper value as a Claim writes it ("~20 N" -> 20.0, "3.4x" -> 3.4),
    None where the paper gives none ("")."""
    found = re.search(r"\d+(?:\.\d+)?", text)
    return float(found[0]) if found else None


def _side(a, b) -> int:
    return (a > b) - (a < b)


def percent(fraction: float, digits: int = 0, sign: bool = False,
            edges: tuple[float, ...] = ()) -> str:
    """A fraction as the report writes a percentage ("-17.7 %"), with digits decimals or, where
    a verdict's band edges (fractions) sit nearby, the fewest more that keep the shown number on
    the same side of every edge as the fraction itself (on an edge only if it is on it): a gap
    of 10.04 % is "close", and shown as 10 % or 10.0 % it would read as "agrees"."""
    fraction = float(fraction)  # a numpy float's comparisons are numpy booleans
    value = fraction * 100
    for places in range(digits, 18):  # 17 decimals part any two doubles of a percentage's size
        shown = f"{value:{'+' if sign else ''}.{places}f}"
        # the shown decimal against each edge as written (0.3 is 30 %, not 30.000000000000004)
        if all(_side(abs(Decimal(shown)), Decimal(repr(e)) * 100) == _side(abs(fraction), e)
               for e in edges):
            break
    return f"{shown} %"


@dataclass(frozen=True)
class Near:
    """Against one of the claim's paper values (kind: "numerical" or "experimental"): a gap
    within AGREES agrees, within CLOSE is close, else differs. The band is decided on the
    unrounded gap, and the verdict names the value it compares with, as the paper writes it."""

    kind: str
    scale: float = 1.0  # multiplies the first measured value into the paper's unit
    note: str = ""      # appended to the verdict
    paper: str = ""     # that paper value's text ("~20 N"): set by the Claim from paper_<kind>

    @property
    def target(self) -> float:
        return paper_number(self.paper)

    @property
    def against(self) -> str:
        """The value compared with, in words ("the paper's numerical ~20 N")."""
        return f"the paper's {self.kind} {self.paper}"

    def gap(self, values: tuple) -> float:
        """The first value's relative distance from the paper's (positive: above it)."""
        return (values[0] * self.scale - self.target) / self.target

    def __call__(self, values: tuple) -> str:
        off = self.gap(values)
        band = "agrees" if abs(off) <= AGREES else "close" if abs(off) <= CLOSE else "differs"
        words = f"{percent(abs(off), edges=BANDS)} {'above' if off > 0 else 'below'} {self.against}"
        return f"{band} ({words})" + (f"; {self.note}" if self.note else "")


@dataclass(frozen=True)
class Direction:
    """Against a described effect: whether it holds on the measured values."""

    holds: Callable[[tuple], bool]
    yes: str
    no: str

    def __call__(self, values: tuple) -> str:
        return f"agrees: {self.yes}" if self.holds(values) else f"does not agree: {self.no}"


@dataclass(frozen=True)
class Claim:
    key: str
    statement: str                  # the paper's claim, in its words
    scenes: tuple[str, ...]         # scene file names; measure gets one Run per scene
    measure: Callable[..., tuple]   # (*runs) -> numbers
    show: Callable[[tuple], str]    # numbers -> text for the table
    verdict: Near | Direction       # numbers -> verdict in words
    paper_numerical: str = ""       # the paper's computed value, as the paper writes it
    paper_experimental: str = ""

    def __post_init__(self):
        # A Near verdict reads its target from the claim's paper value of its kind, so the
        # number is written once; dataclasses.replace (another kind) reads it again.
        if isinstance(self.verdict, Near):
            kind = self.verdict.kind
            text = getattr(self, f"paper_{kind}", "") if kind in PAPER_KINDS else ""
            if paper_number(text) is None:
                raise ValueError(f"claim {self.key}: its Near verdict is against the paper's "
                                 f"{kind} value, and the claim gives none")
            object.__setattr__(self, "verdict", replace(self.verdict, paper=text))


# ---- measurements: functions of one Run -------------------------------------------------

def wall_peak(run: Run) -> float:
    return observables.step_wall_peak(run.trajectory)[0]


def on_signal(column: str, metric: Callable) -> Callable[[Run], float]:
    """metric(t, signal) of one signal column."""
    return lambda run: metric(run.time, run.column(column))


def each(measure: Callable[[Run], float]) -> Callable[..., tuple]:
    """The same measure on every scene of the claim: (value in the first, in the second, ...)."""
    return lambda *runs: tuple(measure(run) for run in runs)


def ratio(measure: Callable[[Run], float]) -> Callable[..., tuple]:
    """The measure in the first scene over the measure in the second."""
    return lambda first, second: (measure(first) / measure(second),)


def bead_force(run: Run, bead: int) -> np.ndarray:
    return observables.sensor_force(run.model, run.trajectory, bead)


def speed_between(first: int, last: int) -> Callable[[Run], tuple]:
    """Speed from bead first to bead last (distance: bead diameters), its amplitude at bead
    first, and Nesterenko's speed for that amplitude (the formula takes the contact force, so
    the largest contact force of the pulse between the two beads) in the beads' material."""
    def measure(run: Run) -> tuple:
        scene = run.model.scene
        v = metrics.speed(run.time, bead_force(run, first), bead_force(run, last),
                          (last - first) * scene.bead_diameter)
        amplitude = metrics.dynamic(bead_force(run, first)).max()
        f_m = metrics.dynamic(run.trajectory.contact_force_N[:, first:last].max(axis=1)).max()
        mat = next(s.material for s in scene.chain if s.material.name == run.model.material[first])
        return v, amplitude, hertz.solitary_wave_speed(mat.youngs_modulus, mat.poisson_ratio,
                                                       mat.density, scene.bead_diameter, f_m)
    return measure


def show_speed(values: tuple) -> str:
    """speed_between's numbers as the table shows them."""
    speed, amplitude, formula = values
    return f"{speed:.0f} m/s at {amplitude:.2f} N (formula: {formula:.0f} m/s)"


def first_rebound_leak(material: str = "ptfe") -> Callable[[Run], tuple]:
    """metrics.first_rebound_leak of the first section of the material, with the section
    below it and the contacts on its two interfaces, all from the model."""
    def measure(run: Run) -> tuple:
        soft = next(s for s in run.model.sections if s.material == material)
        below = run.model.section_below(soft)
        forces = run.trajectory.contact_force_N
        return (metrics.first_rebound_leak(run.time, run.column(f"energy_{soft.label}_J"),
                                           run.column(f"energy_{below.label}_J"),
                                           forces[:, soft.contact_above],
                                           forces[:, soft.contact_below]),)
    return measure


def late_soft_fraction(run: Run) -> float:
    """Energy still trapped: the mean fraction of the striker's energy held in the soft
    sections over the last quarter of the run, once the striker has left the chain (its
    contact with bead 1 open for good); NaN if the striker is still pressing then."""
    fraction = observables.soft_energy_fraction(run.model, run.signals)
    touching = np.flatnonzero(run.trajectory.contact_force_N[:, 0] > 0.0)
    start = max(3 * fraction.size // 4, int(touching[-1]) + 1 if touching.size else 0)
    return float(fraction[start:].mean()) if start < fraction.size else float("nan")


US = 1e6  # s -> us, for showing times
WEAK = 0.10  # a relative change of the wall peak below this is the paper's "weak effect"
PRECOMPRESSED_VS_PLAIN = ("double_container_precompressed_solitary", "double_container_solitary")

# ---- the claims ---------------------------------------------------------------------------

CLAIMS = (
    Claim(key="uniform_wall", statement="Wall force of the uniform steel chain, solitary loading",
          paper_numerical="~20 N", scenes=("uniform_steel_solitary",), measure=each(wall_peak),
          show=lambda v: f"{v[0]:.2f} N",
          verdict=Near("numerical", note="calibrated: the drop height was chosen to give it")),
    Claim(key="single_wall",
          statement="Wall force of the single container (first and largest pulse)",
          paper_numerical="6.7 N", scenes=("single_container_solitary",), measure=each(wall_peak),
          show=lambda v: f"{v[0]:.2f} N", verdict=Near("numerical")),
    Claim(key="uniform_over_single",
          statement="Single container reduces the wall force vs uniform steel",
          paper_numerical="~3x", paper_experimental="~5x",
          scenes=("uniform_steel_solitary", "single_container_solitary"),
          measure=ratio(wall_peak), show=lambda v: f"{v[0]:.2f}x", verdict=Near("numerical")),
    Claim(key="single_over_double", statement="Double container reduces it further vs the single",
          paper_numerical="3.4x", paper_experimental="2.4x",
          scenes=("single_container_solitary", "double_container_solitary"),
          measure=ratio(wall_peak), show=lambda v: f"{v[0]:.2f}x", verdict=Near("numerical")),
    Claim(key="uniform_over_double", statement="Double container vs uniform steel chain",
          paper_numerical="~10x", scenes=("uniform_steel_solitary", "double_container_solitary"),
          measure=ratio(wall_peak), show=lambda v: f"{v[0]:.2f}x", verdict=Near("numerical")),
    Claim(key="first_rebound_leak",
          statement="Energy leaked by the single container's PTFE at the first rebound",
          paper_numerical="~28%", scenes=("single_container_solitary",),
          measure=first_rebound_leak("ptfe"), show=lambda v: f"{v[0]:.1%}",
          verdict=Near("numerical", scale=100.0)),
    Claim(key="incident_length",
          statement="Length of the incident solitary pulse (top sensor, single container)",
          paper_experimental="~40 µs", scenes=("single_container_solitary",),
          measure=each(on_signal("top_N", metrics.pulse_width)),
          show=lambda v: f"{v[0] * US:.1f} µs", verdict=Near("experimental", scale=US)),
    Claim(key="incident_amplitude",
          statement="Amplitude of the incident pulse (top sensor, single container)",
          paper_experimental="~8 N", scenes=("single_container_solitary",),
          measure=each(on_signal("top_N", lambda t, f: metrics.dynamic(f).max())),
          show=lambda v: f"{v[0]:.2f} N", verdict=Near("experimental")),
    Claim(key="double_train",
          statement="Train reaching the wall of the double container lasts over 1000 µs",
          paper_experimental="> 1000 µs", scenes=("double_container_solitary",),
          measure=each(on_signal("wall_N", metrics.train_duration)),
          show=lambda v: f"{v[0] * US:.0f} µs",
          verdict=Direction(lambda v: v[0] > 1e-3, "longer than 1000 µs", "shorter than 1000 µs")),
    Claim(key="steel_speed",
          statement="Solitary wave speed in the steel section (single container, beads 4 to 10)",
          paper_experimental="357 m/s", scenes=("single_container_solitary",),
          measure=speed_between(4, 10),
          show=show_speed,
          verdict=Near("experimental")),
    Claim(key="ptfe_speed",
          statement="Signal speed in the PTFE section (single container, beads 13 to 20)",
          paper_experimental="137.4 m/s", scenes=("single_container_solitary",),
          measure=speed_between(13, 20),
          show=show_speed,
          verdict=Near("experimental")),
    Claim(key="double_traps_longer",
          statement="The double container keeps the energy trapped longer than the single "
                    "(late energy in PTFE / striker energy)",
          scenes=("double_container_solitary", "single_container_solitary"),
          measure=each(late_soft_fraction), show=lambda v: f"double {v[0]:.1%}, single {v[1]:.1%}",
          verdict=Direction(lambda v: v[0] > v[1], "the double container holds more",
                            "the single container holds as much or more")),
    Claim(key="shock_transformer",
          statement="Under shock the soft sections transform rather than trap "
                    "(late energy in PTFE / striker energy, double container)",
          scenes=("double_container_shock", "double_container_solitary"),
          measure=each(late_soft_fraction), show=lambda v: f"shock {v[0]:.1%}, solitary {v[1]:.1%}",
          verdict=Direction(lambda v: v[0] < 0.5 * v[1],
                            "shock leaves less than half the solitary fraction trapped",
                            "shock leaves a comparable fraction trapped")),
    Claim(key="shock_rise",
          statement="Double container drastically lengthens the wall's ramp (rise) time under shock",
          scenes=("double_container_shock", "uniform_steel_shock"),
          measure=each(on_signal("wall_N", metrics.rise_time)),
          show=lambda v: f"double {v[0] * US:.0f} µs, uniform {v[1] * US:.0f} µs",
          verdict=Direction(lambda v: v[0] > 3 * v[1], "over 3x longer", "not 3x longer")),
    Claim(key="alternating_worse",
          statement="The alternating chain protects the wall worse than the double container "
                    "(shock wall peak)",
          scenes=("alternating_shock", "double_container_shock"), measure=each(wall_peak),
          show=lambda v: f"alternating {v[0]:.1f} N, double {v[1]:.1f} N",
          verdict=Direction(lambda v: v[0] > v[1], "higher wall peak in the alternating chain",
                            "the alternating chain gives the lower wall peak")),
    Claim(key="alternating_no_reflections",
          statement="The alternating chain responds as a homogenised chain without reflected "
                    "pulses (pulses at the top sensor, solitary)",
          scenes=("alternating_solitary", "double_container_solitary"),
          measure=each(on_signal("top_N", metrics.pulse_count)),
          show=lambda v: f"alternating {v[0]:.0f}, double {v[1]:.0f}",
          verdict=Direction(lambda v: v[0] < v[1], "fewer pulses at the top sensor",
                            "as many reflected pulses or more")),
    Claim(key="precompression_impulse",
          statement="Precompression (2.38 N) reduces the force impulse on the wall "
                    "(double container, solitary)",
          scenes=PRECOMPRESSED_VS_PLAIN,
          measure=each(on_signal("wall_N", metrics.impulse)),
          show=lambda v: f"{v[0] * 1e3:.3f} vs {v[1] * 1e3:.3f} mN s",
          verdict=Direction(lambda v: v[0] < v[1], "smaller impulse with precompression",
                            "no smaller impulse")),
    Claim(key="precompression_pulses",
          statement="Precompression splits the wall signal into more separate pulses",
          scenes=PRECOMPRESSED_VS_PLAIN,
          measure=each(on_signal("wall_N", metrics.pulse_count)),
          show=lambda v: f"{v[0]:.0f} vs {v[1]:.0f} pulses",
          verdict=Direction(lambda v: v[0] > v[1], "more pulses", "not more pulses")),
    Claim(key="precompression_speed",
          statement="Precompression speeds up the signal (arrival at the wall)",
          scenes=PRECOMPRESSED_VS_PLAIN,
          measure=each(on_signal("wall_N", metrics.arrival_time)),
          show=lambda v: f"{v[0] * US:.0f} vs {v[1] * US:.0f} µs",
          verdict=Direction(lambda v: v[0] < v[1], "earlier arrival", "no earlier arrival")),
    Claim(key="precompression_reflections",
          statement="Precompression creates multiple reflected pulses at the top sensor",
          scenes=PRECOMPRESSED_VS_PLAIN,
          measure=each(on_signal("top_N", metrics.pulse_count)),
          show=lambda v: f"{v[0]:.0f} vs {v[1]:.0f} pulses",
          verdict=Direction(lambda v: v[0] > v[1], "more pulses", "not more pulses")),
    Claim(key="precompression_peak", statement="Precompression reduces the wall force (wall peak)",
          scenes=PRECOMPRESSED_VS_PLAIN,
          measure=each(wall_peak), show=lambda v: f"{v[0]:.2f} vs {v[1]:.2f} N",
          verdict=Direction(lambda v: v[0] < v[1], "lower peak", "the peak is not lower")),
    Claim(key="gravity_weak",
          statement="Gravity has a weak effect at these amplitudes (single container wall peak "
                    "with and without gravity)",
          scenes=("single_container_solitary", "single_container_solitary_no_gravity"),
          measure=each(wall_peak),
          show=lambda v: (f"{v[0]:.2f} vs {v[1]:.2f} N "
                          f"({percent(v[0] / v[1] - 1, sign=True, edges=(WEAK,))})"),
          verdict=Direction(lambda v: abs(v[0] / v[1] - 1) < WEAK, f"under {WEAK * 100:g} % change",
                            f"gravity changes the wall peak by {WEAK * 100:g} % or more")),
)


# The claims that give one scene's wall peak over another's (the first scene's over the
# second's), chained from the uniform chain: the paper's wall peaks relative to it.
WALL_PEAK_RATIOS = ("uniform_over_single", "single_over_double")


def paper_wall_peaks(kind: str) -> dict[str, float]:
    """The paper's wall peaks (kind: "numerical" or "experimental") relative to the uniform
    chain's, scene -> fraction, from the ratios of WALL_PEAK_RATIOS; a scene whose ratio the
    paper does not give (of that kind) is absent."""
    by_key = {claim.key: claim for claim in CLAIMS}
    peaks = {by_key[WALL_PEAK_RATIOS[0]].scenes[0]: 1.0}
    for key in WALL_PEAK_RATIOS:
        claim = by_key[key]
        above, below = claim.scenes
        ratio = paper_number(getattr(claim, f"paper_{kind}"))
        if ratio is not None and above in peaks:
            peaks[below] = peaks[above] / ratio
    return peaks


def measure(claim: Claim, runs: RunSource, engine: str) -> tuple[float, ...]:
    """The claim's numbers on one engine's runs of its scenes."""
    return tuple(float(x) for x in claim.measure(*(run_of(runs, s, engine) for s in claim.scenes)))


def not_evaluated(available: set[str]) -> list[dict]:
    """The claims evaluate leaves out for want of scenes: key, statement and the scenes
    missing from ``available`` (a run over a subset of the scenes)."""
    return [{"key": c.key, "claim": c.statement,
             "missing": [s for s in c.scenes if s not in available]}
            for c in CLAIMS if not set(c.scenes) <= available]


def evaluate(runs: RunSource, available: set[str], horizons: dict[str, float] | None = None
             ) -> list[dict]:
    """Rows of the claims table for the claims whose scenes are all in ``available``.

    ``horizons`` maps a chaotic scene to its predictability horizon (s, analysis.measure.compare):
    a claim using such a scene says so, since its values past the horizon are one sample
    of a chaotic evolution, and the two codes may then differ."""
    horizons = horizons or {}
    rows = []
    for claim in CLAIMS:
        if not set(claim.scenes) <= available:
            continue
        values = {e: measure(claim, runs, e) for e in ENGINES}
        verdicts = {e: claim.verdict(values[e]) for e in ENGINES}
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
