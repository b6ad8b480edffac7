"""The disagreement studies: each row of the claims table that does not agree with the paper
(alternating_worse, gravity_weak, precompression_peak, steel_speed), examined by runs that test
candidate explanations (inputs/studies/disagreements.yaml), and one sentence, written from
their numbers, on what reconciles the model with the paper, if anything.

This is their registry. Each study is a module of this package (the registry's name) with
``run(config, scenes_dir)`` (its runs and numbers: a JSON-able dict, ``conclusion`` included),
``conclusion(result)``, ``figure(result, base)`` (PNG and PDF) and ``table(result)`` (its
numbers as the report's tables show them); ``common`` holds what they share and ``report``
the report's section. Importing this package costs only the claims table (the Snakefile
reads it): a study's module, with the engines and matplotlib, is imported by ``module``.
"""

from types import ModuleType

from analysis.paper import claims

# Each study -> the claim it examines, then the claims whose scenes or measures it uses; in the
# order the report shows them.
STUDIES: dict[str, tuple[str, ...]] = {
    "alternating": ("alternating_worse", "alternating_no_reflections"),
    "gravity": ("gravity_weak", "incident_amplitude"),
    "precompression": ("precompression_peak", "precompression_impulse", "precompression_pulses"),
    "steel_speed": ("steel_speed", "incident_amplitude"),
}


def study_scenes() -> list[str]:
    """The scene files (stems) the studies start from: their claims' scenes."""
    scenes = {c.key: c.scenes for c in claims.CLAIMS}
    return sorted({s for keys in STUDIES.values() for k in keys for s in scenes[k]})


def module(name: str) -> ModuleType:
    """The module of the study of that name (a key of STUDIES)."""
    # Imported here, not above: a study's module imports the engines and matplotlib.
    from analysis.studies.disagreements import alternating, gravity, precompression, steel_speed
    found = {m.__name__.rpartition(".")[2]: m
             for m in (alternating, gravity, precompression, steel_speed)}
    return found[name]
