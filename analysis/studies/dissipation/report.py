"""The report's damped column and section: every claim with an experimental value, measured
on the damped variants of its scenes (<scene>_damped), with a verdict against the
experiment, the calibration, and a paragraph written from the numbers on what dissipation
explains and what it does not.

The damping has one coefficient (analysis.paper.calibration), fitted to one of these claims,
stated in advance (CALIBRATED): that row is the calibration, not a test.
"""

from dataclasses import replace

from analysis.engines import ENGINES, reference
from analysis.measure import observables
from analysis.measure.runs import RunSource
from analysis.model import chain
from analysis.paper import calibration, claims
from analysis.setup.scenes import DAMPED

# The claim whose experimental value the damping coefficient is calibrated on (stated in
# advance: the single container's reduction of the wall force, ~5x in the experiments).
CALIBRATED = "uniform_over_single"


def damped_claim(claim: claims.Claim) -> claims.Claim:
    """The claim on the damped variants of its scenes."""
    return replace(claim, scenes=tuple(s + DAMPED for s in claim.scenes))


def calibration_target() -> tuple[tuple[str, ...], float]:
    """The damped scenes of the calibration claim (upper, lower) and its experimental ratio."""
    claim = next(c for c in claims.CLAIMS if c.key == CALIBRATED)
    return damped_claim(claim).scenes, claims.paper_number(claim.paper_experimental)


UNCHANGED = 0.02  # a distance from the experiment that moves by under 2 points is unchanged


def experimental_verdict(claim: claims.Claim):
    """The claim's verdict rule against its experimental value (None if it has none): its
    Near band around the experiment's number, or its Direction (already the experiment's)."""
    if claims.paper_number(claim.paper_experimental) is None:
        return None
    if isinstance(claim.verdict, claims.Near):
        note = "calibrated: the damping was chosen to give it" if claim.key == CALIBRATED else ""
        # the claim re-reads the paper's value of the new kind (claims.Claim.__post_init__)
        return replace(claim, verdict=replace(claim.verdict, kind="experimental",
                                              note=note)).verdict
    return claim.verdict


def off(claim: claims.Claim, values: tuple) -> float | None:
    """Relative distance of the claim's first number from the experiment's (None for a
    Direction claim)."""
    rule = experimental_verdict(claim)
    return rule.gap(values) if isinstance(rule, claims.Near) else None


def rows(runs: RunSource, available: set[str]) -> list[dict]:
    """One row per claim with an experimental value whose elastic and damped scenes were all
    run: the elastic and damped numbers (LAMMPS; the reference's where they differ in
    the shown digits), and the verdicts of both against the experiment."""
    out = []
    for claim in claims.CLAIMS:
        rule = experimental_verdict(claim)
        damped = damped_claim(claim)
        if rule is None or not set(claim.scenes + damped.scenes) <= available:
            continue
        values = {e: claims.measure(damped, runs, e) for e in ENGINES}
        elastic = claims.measure(claim, runs, "lammps")
        shown = claim.show(values["lammps"])
        if claim.show(values["reference"]) != shown:
            shown += f" (reference: {claim.show(values['reference'])})"
        plain = replace(rule, note="") if isinstance(rule, claims.Near) else rule  # elastic: no note
        out.append({"key": claim.key, "claim": claim.statement,
                    "experimental": claim.paper_experimental, "calibrated": claim.key == CALIBRATED,
                    "elastic": claim.show(elastic), "damped": shown,
                    "elastic_verdict": plain(elastic), "verdict": rule(values["lammps"]),
                    "elastic_off": off(claim, elastic), "damped_off": off(claim, values["lammps"]),
                    "values": {e: list(v) for e, v in values.items()}, "elastic_values": list(elastic)})
    return out


def with_damped(claim_rows: list[dict], damped_rows: list[dict]) -> list[dict]:
    """The claims table's rows with the damped column: number and verdict against the
    experiment, '-' for a claim without an experimental value (or without damped runs)."""
    found = {r["key"]: r for r in damped_rows}
    return [{**row, "damped": (f"{found[row['key']]['damped']}: {found[row['key']]['verdict']}"
                               if row["key"] in found else "-")} for row in claim_rows]


def _moved(row: dict) -> str:
    """One Near claim against the experiment, elastic then damped, in words (the distances
    shown on the side of the agreement band that the paragraph's grouping reads)."""
    gaps = [claims.percent(abs(row[k]), edges=claims.BANDS) for k in ("elastic_off", "damped_off")]
    return (f"{row['claim'][0].lower()}{row['claim'][1:]}: {row['elastic']} elastic, "
            f"{row['damped']} damped, against {row['experimental']} "
            f"({gaps[0]} then {gaps[1]} off)")


def _speed_note(row: dict, measured_amplitude: str) -> str:
    """For a speed claim still off: the contact force, or the Young's modulus, at which
    Nesterenko's formula (speed as (E^2 F)^(1/6)) would give the measured speed."""
    speed, amplitude, formula = row["values"]["lammps"]
    factor = claims.paper_number(row["experimental"]) / formula
    return (f"For {row['experimental']} in the steel, Nesterenko's formula (speed as "
            f"(E^2 F)^(1/6)) would need a pulse force {factor ** 6:.2f} times the damped "
            f"one's ({factor ** 6 * amplitude:.2f} N instead of {amplitude:.2f} N; the "
            f"experiment's incident pulse is {measured_amplitude}), or a contact modulus "
            f"{factor ** 3:.2f} times the handbook one: dissipation, which changes the "
            "amplitude little, does not explain the slower steel pulse.")


def paragraph(damped_rows: list[dict], dissipated: dict[str, float]) -> str:
    """What dissipation explains and what it does not, from the rows. Against the experiment,
    a claim's damped number is: explained, nearer than the elastic one and within the
    agreement band (claims.AGREES); narrowed, nearer by more than UNCHANGED but outside the band;
    unchanged, within UNCHANGED of the elastic distance; or farther. dissipated: damped
    scene -> fraction of the striker's energy dissipated by the end of the run."""
    tested = [r for r in damped_rows if not r["calibrated"]]
    near = [r for r in tested if r["elastic_off"] is not None]
    change = {r["key"]: abs(r["damped_off"]) - abs(r["elastic_off"]) for r in near}
    groups = {
        "It explains": [r for r in near if change[r["key"]] < -UNCHANGED
                        and abs(r["damped_off"]) <= claims.AGREES],
        "It narrows, without closing, the gap in": [r for r in near if change[r["key"]] < -UNCHANGED
                                                    and abs(r["damped_off"]) > claims.AGREES],
        "It leaves essentially unchanged": [r for r in near if abs(change[r["key"]]) <= UNCHANGED],
        "It moves away from the experiment": [r for r in near if change[r["key"]] > UNCHANGED]}
    calibrated = next((r for r in damped_rows if r["calibrated"]), None)
    words = []
    if calibrated:
        words.append(f"The one damping coefficient was calibrated on one claim, "
                     f"{calibrated['claim'][0].lower()}{calibrated['claim'][1:]} (experiment "
                     f"{calibrated['experimental']}: {calibrated['elastic']} elastic, "
                     f"{calibrated['damped']} damped); every other row tests it.")
    if dissipated:
        words.append("By the end of the run the damping has dissipated "
                     + ", ".join(f"{f:.0%} of the striker's energy in {s}"
                                 for s, f in dissipated.items()) + ".")
    for title, group in groups.items():
        if group:
            words.append(f"{title}: " + "; ".join(_moved(r) for r in group) + ".")
    for r in tested:
        if r["elastic_off"] is None:
            words.append(f"{r['claim']}: {r['elastic']} elastic ({r['elastic_verdict']}), "
                         f"{r['damped']} damped ({r['verdict']}).")
        elif r["key"] == "steel_speed" and abs(r["damped_off"]) > claims.AGREES:
            amplitude = next(c.paper_experimental for c in claims.CLAIMS
                             if c.key == "incident_amplitude")
            words.append(_speed_note(r, amplitude))
    return " ".join(words)


def half_timestep_change(runs: RunSource, scene: str) -> float:
    """Relative change of a scene's wall peak (reference) when it runs at half its timestep:
    the damped chain's timestep error (first order in the damping term, which takes the
    half-kicked velocities)."""
    model = runs.model(scene)
    full = observables.step_wall_peak(runs.trajectory(scene, "reference"))[0]
    half = chain.build(model.scene.with_run(timestep=model.scene.run.timestep / 2))
    return abs(observables.step_wall_peak(reference.simulate(half, keep_trajectory=False))[0]
               / full - 1.0)


def context(runs: RunSource, scenes: list[str], claim_rows: list[dict]) -> tuple[dict | None, list]:
    """The report's dissipation section (None without damped runs) and the claims rows with
    their damped column."""
    available = set(scenes)
    damped_rows = rows(runs, available)
    table = with_damped(claim_rows, damped_rows)
    if not damped_rows:
        return None, table
    damped_scenes = [s for s in scenes if s.endswith(DAMPED)]
    dissipated = {}
    for scene in damped_scenes:
        signals = runs.signals(scene, "reference")
        dissipated[scene] = float(signals["energy_dissipated_J"].iloc[-1]
                                  / runs.model(scene).striker_energy())
    scene = runs.model(damped_scenes[0]).scene
    dissipation = scene.dissipation
    return {"rows": damped_rows, "law": dissipation.law, "coefficient": dissipation.coefficient,
            "timestep_change": {s: half_timestep_change(runs, s) for s in damped_scenes},
            "restitution": calibration.restitution_table(scene, dissipation.coefficient),
            "scenes": damped_scenes, "dissipated": dissipated,
            "paragraph": paragraph(damped_rows, dissipated)}, table
