"""tools/trim_run on a synthetic run file: the result rows, the discharge curve and the scene
attributes are copied unchanged; of the snapshots (the loose pour, two before the opening, two
after) only the last one before the opening and the last one are kept, with their ids,
positions and radii equal to the originals and no velocities.

    test_trim_run.py TRIM_RUN WORKDIR
"""
import os
import subprocess
import sys

import h5py
import numpy as np

tool, work = sys.argv[1:3]
os.makedirs(work, exist_ok=True)
src, dst = os.path.join(work, "run.h5"), os.path.join(work, "trimmed.h5")
rng = np.random.default_rng(3)
row = np.array([(0.1, 0.2, 7)], dtype=[("pour_time", "f8"), ("settle_time", "f8"), ("steps", "i8")])
times = {"000000000010": 0.01, "000000000200": 0.2, "000000000300": 0.3, "000000000400": 0.4,
         "000000000900": 0.9}  # the opening is at 0.1 + 0.2 = 0.3 s
with h5py.File(src, "w") as f:
    f.attrs["scene_text"] = "particles: {count: 5}"
    f["results"] = row
    f["discharge/time"] = np.linspace(0, 1, 11)
    f["discharge/exits"] = np.arange(11)
    for name, t in times.items():
        g = f.create_group(f"snapshots/{name}")
        g.attrs["time"] = t
        g["id"] = np.arange(5)
        for field in ("position", "velocity", "angular_velocity"):
            g[field] = rng.normal(size=(5, 3))
        g["radius"] = rng.uniform(size=5)

subprocess.run([tool, src, dst], check=True)
with h5py.File(src, "r") as f, h5py.File(dst, "r") as g:
    assert g.attrs["scene_text"] == f.attrs["scene_text"]
    assert np.array_equal(g["results"][...], f["results"][...])
    for name in ("time", "exits"):
        assert np.array_equal(g["discharge"][name][...], f["discharge"][name][...])
    assert sorted(g["snapshots"]) == ["000000000300", "000000000900"], list(g["snapshots"])
    for name in g["snapshots"]:
        kept, original = g["snapshots"][name], f["snapshots"][name]
        assert sorted(kept) == ["id", "position", "radius"], list(kept)
        assert kept.attrs["time"] == original.attrs["time"]
        for field in kept:
            assert np.array_equal(kept[field][...], original[field][...]), field
print("rows, curve and scene copied; the settled bed at the opening and the last snapshot kept")

# --keep none: only rows, curve, attributes (and the bed's packing fraction when the geometry is
# known); --keep last --float32: the last snapshot in single precision
with h5py.File(src, "a") as f:
    f.attrs.update(particle_diameter=1.0, particle_count=5, funnel_diameter=20.0, orifice_diameter=2.0)
    bed = f["snapshots/000000000300"]  # the settled bed: five centres in r < 8, 2 < z < 7 (top 10)
    bed["position"][...] = [[0, 0, 3], [1, 0, 4], [0, 1, 5], [2, 2, 6], [0, 0, 10]]
none, last = os.path.join(work, "none.h5"), os.path.join(work, "last.h5")
subprocess.run([tool, src, none, "--keep", "none"], check=True)
subprocess.run([tool, src, last, "--keep", "last", "--float32"], check=True)
with h5py.File(src, "r") as f, h5py.File(none, "r") as g, h5py.File(last, "r") as h:
    assert "snapshots" not in g and "discharge" in g and "packing_fraction" in g.attrs
    assert list(h["snapshots"].keys()) == ["000000000900"], list(h["snapshots"].keys())
    assert h["snapshots/000000000900/position"].dtype == np.float32
    assert np.allclose(h["snapshots/000000000900/position"][...], f["snapshots/000000000900/position"][...], rtol=1e-6)
print("--keep none and --keep last --float32 cut as asked")
# --curve-points: the discharge curve thinned to about N samples, its first and last kept
thin = os.path.join(work, "thin.h5")
subprocess.run([tool, src, thin, "--curve-points", "4"], check=True)
with h5py.File(src, "r") as f, h5py.File(thin, "r") as g:
    t, u = f["discharge/time"][...], g["discharge/time"][...]
    assert len(u) == 4 and u[0] == t[0] and u[-1] == t[-1], u
print("--curve-points thins the curve")
