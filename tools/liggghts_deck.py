"""What every LIGGGHTS deck of a hopper scene shares (tools/to_liggghts, tools/liggghts_pour):
the scene read from a hopper results file's attributes, the funnel's meshes and the deck's
material, contact, gravity and wall block. Particles are type 1, walls type 2; SI units.
LIGGGHTS caps the tangential spring (hopper's `contact.friction_cap: spring`); hopper's rigid
walls (E = inf) become LIGGGHTS walls of 1000 x the particles' E.
"""
import math
import os

import numpy as np

SEGMENTS = 96  # the orifice and the cylinder as polygons of this many sides


def scene_of(attrs):
    """The scene's numbers from a hopper results file's attributes."""
    if "removal_depth" not in attrs:
        raise SystemExit("the results file lacks the wall attributes: written by an older hopper; run the scene again")
    E = float(attrs["young_modulus"])
    Ew = float(attrs["wall_young_modulus"])
    scene_text = attrs["scene_text"]
    scene_text = scene_text.decode() if isinstance(scene_text, bytes) else str(scene_text)
    check = 200
    for line in scene_text.splitlines():
        if line.strip().startswith("check_every:"):
            check = int(line.split(":")[1].split("#")[0])
    return dict(d=float(attrs["particle_diameter"]), rho=float(attrs["particle_density"]),
                R=float(attrs["funnel_diameter"]) / 2, Ro=float(attrs["orifice_diameter"]) / 2,
                theta=math.radians(float(attrs["cone_angle"])), dt=float(attrs["time_step"]),
                g=float(attrs["gravity"]), E=E, nu=float(attrs["poisson_ratio"]),
                Ew=1000 * E if not math.isfinite(Ew) else Ew, nuw=float(attrs["wall_poisson_ratio"]),
                e=float(attrs["restitution"]), mu=float(attrs["friction"]),
                ew=float(attrs["wall_restitution"]), muw=float(attrs["wall_friction"]),
                skin=float(attrs["neighbor_skin"]), time_limit=float(attrs["time_limit"]),
                check_every=check, scene_text=scene_text)


def ring(z_inner, r_inner, z_outer, r_outer):
    """Triangles of the surface of revolution between two circles (a flat annulus or a cone)."""
    out = []
    for k in range(SEGMENTS):
        a, b = 2 * math.pi * k / SEGMENTS, 2 * math.pi * (k + 1) / SEGMENTS
        p = lambda r, z, t: (r * math.cos(t), r * math.sin(t), z)  # noqa: E731
        i0, i1, o0, o1 = p(r_inner, z_inner, a), p(r_inner, z_inner, b), p(r_outer, z_outer, a), p(r_outer, z_outer, b)
        out += [(i0, o0, o1), (i0, o1, i1)]
    return out


def disc(z, r):
    return [((0, 0, z), (r * math.cos(2 * math.pi * k / SEGMENTS), r * math.sin(2 * math.pi * k / SEGMENTS), z),
             (r * math.cos(2 * math.pi * (k + 1) / SEGMENTS), r * math.sin(2 * math.pi * (k + 1) / SEGMENTS), z))
            for k in range(SEGMENTS)]


def write_stl(path, name, triangles):
    with open(path, "w") as f:
        f.write(f"solid {name}\n")
        for t in triangles:
            a, b, c = (np.array(v, dtype=float) for v in t)
            n = np.cross(b - a, c - a)
            n = n / (np.linalg.norm(n) or 1)
            f.write(f"facet normal {n[0]:.9g} {n[1]:.9g} {n[2]:.9g}\nouter loop\n")
            for v in (a, b, c):
                f.write(f"vertex {v[0]:.17g} {v[1]:.17g} {v[2]:.17g}\n")
            f.write("endloop\nendfacet\n")
        f.write(f"endsolid {name}\n")


def write_meshes(out, s):
    """bottom.stl (the floor with its orifice, or the cone from the orifice to the cylinder) and
    baffle.stl (the disc over the orifice)."""
    cone_top = (s["R"] - s["Ro"]) * math.tan(s["theta"])
    write_stl(os.path.join(out, "bottom.stl"), "bottom", ring(0.0, s["Ro"], cone_top, s["R"]))
    write_stl(os.path.join(out, "baffle.stl"), "baffle", disc(0.0, s["Ro"] * 1.001))


def header():
    return """atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
"""


def physics(s):
    """Material, contact model, time step, gravity and the closed funnel (baffle in place)."""
    return f"""neighbor {s['skin']:.9g} bin
neigh_modify delay 0
hard_particles yes
fix m1 all property/global youngsModulus peratomtype {s['E']:.9g} {s['Ew']:.9g}
fix m2 all property/global poissonsRatio peratomtype {s['nu']:.9g} {s['nuw']:.9g}
fix m3 all property/global coefficientRestitution peratomtypepair 2 {s['e']:.9g} {s['ew']:.9g} {s['ew']:.9g} {s['ew']:.9g}
fix m4 all property/global coefficientFriction peratomtypepair 2 {s['mu']:.9g} {s['muw']:.9g} {s['muw']:.9g} {s['muw']:.9g}
pair_style gran model hertz tangential history
pair_coeff * *
timestep {s['dt']:.9g}
fix gravi all gravity {s['g']:.9g} vector 0.0 0.0 -1.0
fix cylinder all wall/gran model hertz tangential history primitive type 2 zcylinder {s['R']:.17g} 0.0 0.0
fix bottom all mesh/surface file bottom.stl type 2
fix baffle all mesh/surface file baffle.stl type 2
fix walls all wall/gran model hertz tangential history mesh n_meshes 2 meshes bottom baffle
"""
