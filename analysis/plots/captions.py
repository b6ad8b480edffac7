"""Each scene's figure captions, written from the scene: its chain, striker, wall, gravity,
added force and sensors, and what to look at in that chain (templates/captions/scene/forces.rst
and space_time.rst, Jinja templates rendered with the facts below). report.md prints them
under the scene's figures; the HTML report shows them beside each figure (the Snakefile passes
them as the scene_figures rule's params). Light: no matplotlib, nothing of the engines."""

from analysis.setup.scenes import Scene
from analysis.templating import render

SCENE_FIGURES = ("forces", "space_time")  # the figures every scene gets
# A striker this many times heavier than the top bead drives a shock (a long train of pulses),
# not a solitary wave: the paper's 0.47 g striker is ~1x a 0.45 g steel bead, its 63 g ~140x.
SHOCK_MASS_RATIO = 5.0


def blocks(scene: Scene) -> list[dict]:
    """The chain's runs of one material, top down: material, first and last bead, and whether
    it is soft (the least stiff material of a chain of several)."""
    stiffness = {s.material.name: s.material.youngs_modulus for s in scene.chain}
    soft = min(stiffness, key=stiffness.get) if len(stiffness) > 1 else None
    out, first = [], 1
    for section in scene.chain:
        if out and out[-1]["material"] == section.material.name:
            out[-1]["last"] += section.count
        else:
            out.append({"material": section.material.name, "first": first,
                        "last": first + section.count - 1, "soft": section.material.name == soft})
        first += section.count
    return out


def facts(scene: Scene) -> dict:
    """What the caption templates say of a scene."""
    chain = blocks(scene)
    sensors = sorted(scene.sensors.items(), key=lambda kv: kv[1])
    material = {b: block["material"] for block in chain
                for b in range(block["first"], block["last"] + 1)}
    return {
        "name": scene.name.replace("_", " "),
        "chain": chain,
        "soft": [b for b in chain if b["soft"]],
        "interfaces": [b["first"] - 1 for b in chain[1:]],  # contact k: between beads k and k+1
        "striker_g": scene.striker.mass * 1e3,
        "striker_material": scene.striker.material.name,
        "speed": scene.striker.velocity,
        "shock": scene.striker.mass > SHOCK_MASS_RATIO * scene.chain[0].mass,
        "wall": scene.wall.name if scene.wall is not None else None,
        "gravity": scene.gravity,
        "added": scene.added_force,
        "sensors": [{"name": n, "bead": b, "material": material[b]} for n, b in sensors],
    }


def scene_caption(scene: Scene, figure: str) -> str:
    """The caption of one of a scene's figures (SCENE_FIGURES), on one line."""
    if figure not in SCENE_FIGURES:
        raise ValueError(f"no scene figure {figure!r}; scene figures: {SCENE_FIGURES}")
    return " ".join(render(f"captions/scene/{figure}.rst", facts(scene)).split())
