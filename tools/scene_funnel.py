"""The particles and funnel of the scene stored in a hopper results file (its `scene_text`
attribute), in metres, and its snapshot of the settled bed: the shared reading of
tools/repose, tools/beverloo and tools/trim_run. Lengths in the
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


def opening_snapshot(f):
    """The last snapshot at or before the orifice opened (after the pour and settle times of
    the file's first result row), or None without one."""
    if "snapshots" not in f:
        return None
    row = f["results"][0]
    t_open = float(row["pour_time"] + row["settle_time"])
    snaps = [s for s in f["snapshots"].values() if float(s.attrs["time"]) <= t_open + 1e-12]
    return max(snaps, key=lambda s: float(s.attrs["time"])) if snaps else None
