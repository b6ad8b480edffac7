"""Each disagreement with the paper examined by runs (inputs/studies/disagreements.yaml).

Light: the Snakefile reads the studies' scenes from here (numpy, not the engines)."""

from analysis.paper import claims

# The claims each study examines (the first) and the claims whose scenes or measures it uses.
STUDY_CLAIMS = {
    "alternating": ("alternating_worse", "alternating_no_reflections"),
    "gravity": ("gravity_weak", "incident_amplitude"),
    "precompression": ("precompression_peak", "precompression_impulse", "precompression_pulses"),
    "steel_speed": ("steel_speed", "incident_amplitude"),
}


def study_scenes() -> list[str]:
    """The scene files (stems) the studies start from: their claims' scenes."""
    return sorted({s for keys in STUDY_CLAIMS.values() for k in keys for s in _CLAIMS[k].scenes})


_CLAIMS = {c.key: c for c in claims.CLAIMS}
