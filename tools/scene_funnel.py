"""The particles and funnel of the scene stored in a hopper results file (its `scene_text`
attribute), in metres: the shared reading of tools/repose and tools/beverloo. Lengths in the
scene are metres or "<x> d" (particle diameters); the defaults are input/SCHEMA.md's."""
import yaml


def length(value, d):
    """A scene length: metres, or "<x> d" in particle diameters."""
    if isinstance(value, str) and value.strip().endswith("d"):
        return float(value.strip()[:-1]) * d
    return float(value)


def scene_funnel(f):
    """(d, count or None, cylinder radius, orifice radius) of the open results file f."""
    scene = yaml.safe_load(f.attrs["scene_text"])
    particles = scene["particles"]
    d = float(particles["diameter"])
    funnel = scene.get("funnel", {})
    count = int(particles["count"]) if "count" in particles else None
    return (d, count, length(funnel.get("diameter", "15 d"), d) / 2,
            length(funnel.get("orifice_diameter", "3 d"), d) / 2)
