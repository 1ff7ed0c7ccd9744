"""The particles and funnel of a hopper results file, from the attributes hopper writes there
(particle_diameter, particle_count, funnel_diameter, orifice_diameter, ...: metres), and its
snapshot of the settled bed: the shared reading of tools/repose, tools/beverloo and
tools/trim_run."""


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
