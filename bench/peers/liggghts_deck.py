#!/usr/bin/env python3
"""A hopper pile (the checkpoint `hopper bench --pile` keeps) as a LIGGGHTS data file, and the
LIGGGHTS deck that steps it as hopper does: the study material (E = 70 GPa, nu = 0.25, e = 0.8,
mu = 0.2, walls alike), Hertz with tangential history, the funnel's cylinder and a flat
bottom (the closed baffle and the floor, one plane), gravity, the same time step and skin.

    liggghts_deck.py PILE.h5 SCENE_ATTRIBUTES_FROM.yaml OUTDIR WARMUP STEPS
"""
import sys

import h5py
import yaml

pile, scene_path, out, warmup, steps = sys.argv[1:6]
scene = yaml.safe_load(open(scene_path))
d = float(scene["particles"]["diameter"])


def length(v):
    return float(v[:-1]) * d if isinstance(v, str) and v.strip().endswith("d") else float(v)


r_c = length(scene["funnel"]["diameter"]) / 2
rho = float(scene["particles"]["density"])
p = scene["particles"]
dt = float(scene["time_step"])
skin = length(scene.get("neighbor_skin", "0.1 d"))
with h5py.File(pile, "r") as f:
    g = f["particles"]
    x, v, w, r = g["position"][...], g["velocity"][...], g["omega"][...], g["radius"][...]
    ids = g["id"][...]
n = len(x)
top = float(x[:, 2].max()) + 4 * d
with open(f"{out}/pack.data", "w") as fd:
    fd.write(f"hopper pile {pile}\n\n{n} atoms\n1 atom types\n\n")
    fd.write(f"{-r_c - d:.9g} {r_c + d:.9g} xlo xhi\n{-r_c - d:.9g} {r_c + d:.9g} ylo yhi\n{-2 * d:.9g} {top:.9g} zlo zhi\n\n")
    fd.write("Atoms\n\n")
    for k in range(n):
        fd.write(f"{ids[k] + 1} 1 {2 * r[k]:.17g} {rho:.17g} {x[k, 0]:.17g} {x[k, 1]:.17g} {x[k, 2]:.17g}\n")
    fd.write("\nVelocities\n\n")
    for k in range(n):
        fd.write(f"{ids[k] + 1} {v[k, 0]:.17g} {v[k, 1]:.17g} {v[k, 2]:.17g} {w[k, 0]:.17g} {w[k, 1]:.17g} {w[k, 2]:.17g}\n")
with open(f"{out}/in.bench", "w") as fd:
    fd.write(f"""# LIGGGHTS: the hopper pile {pile}, stepped as hopper steps it
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data {out}/pack.data
neighbor {skin:.9g} bin
neigh_modify delay 0
hard_particles yes
fix m1 all property/global youngsModulus peratomtype {float(p['young_modulus']):.9g}
fix m2 all property/global poissonsRatio peratomtype {float(p['poisson_ratio']):.9g}
fix m3 all property/global coefficientRestitution peratomtypepair 1 {float(p['restitution']):.9g}
fix m4 all property/global coefficientFriction peratomtypepair 1 {float(p['friction']):.9g}
pair_style gran model hertz tangential history
pair_coeff * *
timestep {dt:.9g}
fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix cylinder all wall/gran model hertz tangential history primitive type 1 zcylinder {r_c:.9g} 0.0 0.0
fix bottom all wall/gran model hertz tangential history primitive type 1 zplane 0.0
fix integr all nve/sphere
compute contacts all contact/atom
compute total all reduce sum c_contacts
thermo_style custom step atoms c_total
thermo {int(steps)}
run {int(warmup)}
run {int(steps)}
""")
print(f"{n} particles written to {out}/pack.data, deck {out}/in.bench")
