"""tools/to_liggghts round trip: the tiny hopper poured and settled by hopper (its pack at the
opening, --stage-snapshots), written as a LIGGGHTS data file and read back by hopper
(`pour.mode: file`): every position, velocity and radius of the data file equals the snapshot's
as printed (17 significant digits: exact), and hopper's loader finds in it the same initial
contacts, as deep, as in the snapshot itself. The meshes close the funnel: the bottom's
triangles span the orifice's radius to the cylinder's, the baffle's the orifice.
tools/liggghts_pour writes a pour deck of the same scene with LIGGGHTS's prime seeds.

    test_to_liggghts.py TO_LIGGGHTS HOPPER SOURCE_DIR WORKDIR
"""
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

tool, hopper, source, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
with open(os.path.join(source, "input/test_tiny_hopper.yaml")) as f:
    tiny = f.read()
scene = os.path.join(work, "pack.yaml")
with open(scene, "w") as f:
    f.write(tiny + "stages: [pour, settle]\n")
run = os.path.join(work, "pack.h5")
subprocess.run([hopper, "run", scene, "--out", run, "--quiet", "--threads", "1", "--stage-snapshots"],
               check=True, capture_output=True)
out = os.path.join(work, "liggghts")
subprocess.run([tool, run, out], check=True)
with h5py.File(run) as f:
    last = sorted(f["snapshots"], key=int)[-1]
    g = f["snapshots"][last]
    x, v, r, ids = g["position"][...], g["velocity"][...], g["radius"][...], g["id"][...]
    D, R = f.attrs["orifice_diameter"] / 2, f.attrs["funnel_diameter"] / 2

# the data file, parsed here: exact to the printed digits
text = open(os.path.join(out, "pack.data")).read()
atoms = text.split("Atoms\n\n")[1].split("\n\n")[0].splitlines()
vels = text.split("Velocities\n\n")[1].strip().splitlines()
A = np.array([[float(t) for t in line.split()] for line in atoms])
V = np.array([[float(t) for t in line.split()] for line in vels])
order = np.argsort(ids)
assert np.array_equal(A[:, 0], ids[order] + 1), "LIGGGHTS ids are hopper's + 1"
assert np.array_equal(A[:, 4:7], x[order]) and np.array_equal(A[:, 2], 2 * r[order]), "positions, diameters"
assert np.array_equal(V[:, 1:4], v[order]), "velocities"

# read back by hopper: the same initial contacts as the snapshot itself gives
def initial_state(pack, fmt):
    path = os.path.join(work, f"reload_{fmt}.yaml")
    with open(path, "w") as f:
        f.write(re.sub(r"pour:\n(  .*\n)+", "", tiny).replace("  count: 250\n", "") +
                f"pour:\n  mode: file\n  file: {pack}\n  format: {fmt}\n")
    info = subprocess.run([hopper, "info", path], check=True, capture_output=True, text=True).stdout
    return [line for line in info.splitlines() if line.startswith("initial state")]

from_data = initial_state(os.path.join(out, "pack.data"), "lammps-data")
from_snapshot = initial_state(run, "hopper")
assert from_data and from_data[0].split(" from ")[1].split(":", 1)[1] == from_snapshot[0].split(" from ")[1].split(":", 1)[1], (from_data, from_snapshot)
assert "overlap" in from_data[0], from_data  # a settled pack: contacts, and hopper sees them all

# the meshes: the bottom from the orifice to the cylinder, the baffle over the orifice
def radii(stl):
    pts = np.array([[float(t) for t in line.split()[1:]] for line in open(os.path.join(out, stl)) if line.startswith("vertex")])
    return np.hypot(pts[:, 0], pts[:, 1])

b = radii("bottom.stl")
assert abs(b.min() - D) < 1e-12 and abs(b.max() - R) < 1e-12, (b.min(), b.max())
assert radii("baffle.stl").max() >= D
deck = open(os.path.join(out, "in.discharge")).read()
for must in ("read_data pack.data", "zcylinder", "meshes bottom baffle", "unfix walls", "dump.discharge"):
    assert must in deck, must
print(from_data[0])
print("the pack round-trips exactly; hopper reads the same contacts from the data file as from its snapshot")

# tools/liggghts_pour: a deck of the same scene, its seeds LIGGGHTS's primes, one set per pack
pour = os.path.join(os.path.dirname(tool), "liggghts_pour")
seeds = []
for k in (1, 2):
    lig = os.path.join(work, f"pour_{k}")
    subprocess.run([pour, run, lig, "--seed", str(k)], check=True, capture_output=True)
    deck = open(os.path.join(lig, "in.pour")).read()
    with h5py.File(run) as f:
        dt, count = float(f.attrs["time_step"]), int(f.attrs["particle_count"])
    assert f"timestep {dt:.9g}" in deck and f"nparticles {count} " in deck, deck
    assert "meshes bottom baffle" in deck and "dump pack all custom 1 pack.dump" in deck, deck
    seed_fixes = r"(?:particletemplate/sphere|particledistribution/discrete|insert/rate/region seed) (\d+)"
    found = [int(x) for x in re.findall(seed_fixes, deck)]
    assert len(found) == 3 and all(n > 10000 and all(n % p for p in range(2, int(n**0.5) + 1)) for n in found), found
    seeds.append(set(found))
assert not seeds[0] & seeds[1], seeds
r = subprocess.run([pour, run, os.path.join(work, "pour_0"), "--seed", "0"], capture_output=True, text=True)
assert r.returncode != 0 and "a seed is 1 or more" in r.stderr, r.stderr
print("liggghts_pour: the scene's time step and count, prime seeds > 10000, another set per pack")

# the discharge deck stops once hopper's clog rule holds; tools/dump_discharge then gives the
# verdict of a run to the time limit (run here where LIGGGHTS is installed, bench/peers)
if shutil.which("liggghts"):
    full = os.path.join(work, "liggghts_full")
    subprocess.run([tool, run, full, "--to-limit"], check=True, capture_output=True)
    verdicts, frames = [], []
    for d in (out, full):
        subprocess.run(["liggghts", "-in", "in.discharge"], cwd=d, check=True, capture_output=True)
        csv_path = os.path.join(d, "row.csv")
        subprocess.run([os.path.join(os.path.dirname(tool), "dump_discharge"), d, "--csv", csv_path], check=True,
                       capture_output=True)
        row = open(csv_path).read().splitlines()[1].split(",")
        verdicts.append(row[1:4])  # avalanche_size, clog_time, censored
        frames.append(open(os.path.join(d, "dump.discharge")).read().count("ITEM: TIMESTEP"))
    assert verdicts[0] == verdicts[1] and verdicts[0][2] == "0", verdicts
    assert frames[0] < frames[1] / 2, frames
    print(f"the deck stops at the clog: s = {verdicts[0][0]} as in the run to the limit, {frames[0]} dump frames "
          f"of {frames[1]}")
else:
    print("liggghts not installed: the early stop of the discharge deck is not run here")
