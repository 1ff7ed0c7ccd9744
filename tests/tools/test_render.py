"""tools/render on a synthetic snapshot: the image has the expected size, and discs appear where
the grains are: all of them sit left of the axis, in the slab, so the left half of the plot
holds far more coloured pixels than the right; a grain outside the slab is not drawn; the side
view draws it.

    test_render.py RENDER WORKDIR
"""
import os
import subprocess
import sys

import h5py
import matplotlib.image as mpimg
import numpy as np

render, work = sys.argv[1:3]
os.makedirs(work, exist_ok=True)
d = 1e-3
path = os.path.join(work, "run.h5")
rng = np.random.default_rng(3)
n = 60
x = np.column_stack([rng.uniform(-6.5, -2.5, n) * d, rng.uniform(-0.5, 0.5, n) * d, rng.uniform(0.5, 12, n) * d])
x = np.vstack([x, [[3 * d, 5 * d, 3 * d]]])  # off the slab (|y| = 5 d), right of the axis
with h5py.File(path, "w") as f:
    f.attrs.update(particle_diameter=d, particle_count=len(x), funnel_diameter=15 * d, orifice_diameter=3 * d,
                   cone_angle=0.0)  # as hopper writes them
    f["results"] = np.array([(0.1, 0.1, 0.5, 1)], dtype=[("pour_time", "f8"), ("settle_time", "f8"),
                                                          ("discharge_time", "f8"), ("end_reason", "i4")])
    g = f.create_group("snapshots/000000100000")
    g["position"] = x
    g["velocity"] = rng.normal(0, 0.1, x.shape)
    g["angular_velocity"] = np.zeros_like(x)
    g["radius"] = np.full(len(x), d / 2)
    g["id"] = np.arange(len(x))
    g.attrs.update(time=0.7, step=100000, fixed_particles=0)

failures = []


def coloured(png):
    img = mpimg.imread(png)[..., :3]
    h, w, _ = img.shape
    # the plot's middle band (left of the colour bar): grey walls are thin, discs are solid
    band = img[int(0.15 * h):int(0.85 * h), int(0.12 * w):int(0.72 * w)]
    paint = (np.abs(band - 1).sum(axis=2) > 0.3) & (band.std(axis=2) > 0.05)  # coloured, not grey
    half = band.shape[1] // 2
    return img.shape, int(paint[:, :half].sum()), int(paint[:, half:].sum())


slab = os.path.join(work, "slab.png")
subprocess.run([sys.executable, render, path, "--out", slab], check=True)
shape, left, right = coloured(slab)
print(f"slab view {shape}: coloured pixels left {left}, right {right}")
if shape[0] < 400 or shape[1] < 400:
    failures.append(f"image too small: {shape}")
if not (left > 2000 and left > 20 * max(right, 1)):
    failures.append("the discs are not where the grains are (left of the axis)")
side = os.path.join(work, "side.png")
subprocess.run([sys.executable, render, path, "--out", side, "--side"], check=True)
_, left_side, right_side = coloured(side)
print(f"side view: left {left_side}, right {right_side}")
if right_side < 100:
    failures.append("the side view does not show the grain off the slab")
frames = os.path.join(work, "frames")
subprocess.run([sys.executable, render, path, "--frames", frames], check=True)
if not os.path.exists(os.path.join(frames, "frame_00000.png")):
    failures.append("no frame written")
# the colour scale: the 99th percentile of the slab's speeds, not its fastest grain; the arch
with h5py.File(path, "r+") as f:
    g = f["snapshots/000000100000"]
    v = g["velocity"][...]
    v[0] = [0, 0, -3.0]  # one grain falling fast
    g["velocity"][...] = v
    x = g["position"][...]
    x[1:4] = [[-1.0 * d, 0, 0.5 * d], [0.0, 0, 0.6 * d], [1.0 * d, 0, 0.55 * d]]  # three over the orifice
    g["position"][...] = x
out = subprocess.run([sys.executable, render, path, "--out", slab, "--arch"], check=True, capture_output=True,
                     text=True).stdout
print(out.strip())
with h5py.File(path, "r") as f:
    g = f["snapshots/000000100000"]
    speed = np.linalg.norm(g["velocity"][...], axis=1)
    in_slab = np.abs(g["position"][:, 1]) < d
expected = np.percentile(speed[in_slab], 99)
if f"to {expected:.4g} (1 grains above it)" not in out:
    failures.append(f"the colour scale does not end at the 99th percentile {expected:.4g}: {out}")
if "; 3 grains of the arch outlined" not in out:
    failures.append(f"the three grains over the orifice are not the arch: {out}")
if failures:
    sys.exit("; ".join(failures))
print("render: all checks passed")
