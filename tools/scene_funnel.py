"""The particles and funnel of a hopper results file, from the attributes hopper writes there
(particle_diameter, particle_count, funnel_diameter, orifice_diameter, ...: metres), and its
snapshot of the settled bed and its packing fraction: the shared reading of tools/repose,
tools/render, tools/packing, tools/beverloo and tools/trim_run."""


def scene_funnel(f):
    """(d, count, cylinder radius, orifice radius) of the open results file f."""
    a = f.attrs
    missing = [k for k in ("particle_diameter", "particle_count", "funnel_diameter", "orifice_diameter")
               if k not in a]
    if missing:
        raise SystemExit(f"{f.filename}: no {', '.join(missing)} attribute (written by hopper 0.2 and later; "
                         "rerun the scene)")
    return (float(a["particle_diameter"]), int(a["particle_count"]), float(a["funnel_diameter"]) / 2,
            float(a["orifice_diameter"]) / 2)


def opening_snapshot(f):
    """The last snapshot at or before the orifice opened (after the pour and settle times of
    the file's first result row), or None without one."""
    if "snapshots" not in f:
        return None
    row = f["results"][0]
    t_open = float(row["pour_time"] + row["settle_time"])
    snaps = [s for s in f["snapshots"].values() if float(s.attrs["time"]) <= t_open + 1e-12]
    return max(snaps, key=lambda s: float(s.attrs["time"])) if snaps else None


def bed_packing_fraction(f):
    """phi of the settled bed: the centres in the cylinder r < r_c - 2 d, from 2 d above the
    floor to 3 d below the top of the snapshot at or before the opening, over that volume; or
    the file's packing_fraction attribute (a run cut to its curve); None without either."""
    import math

    import numpy as np

    if "packing_fraction" in f.attrs:
        return float(f.attrs["packing_fraction"])
    snap = opening_snapshot(f)
    if snap is None:
        return None
    d, _, r_c, _ = scene_funnel(f)
    x = snap["position"][...]
    top = x[:, 2].max()
    r_in, z0, z1 = r_c - 2 * d, 2 * d, top - 3 * d
    if z1 <= z0:
        return None
    inside = (np.hypot(x[:, 0], x[:, 1]) < r_in) & (x[:, 2] > z0) & (x[:, 2] < z1)
    return float(inside.sum() * math.pi / 6 * d ** 3 / (math.pi * r_in ** 2 * (z1 - z0)))
