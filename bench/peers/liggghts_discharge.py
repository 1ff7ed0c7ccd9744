#!/usr/bin/env python3
"""The same packs discharged by hopper and by LIGGGHTS (docs/validation.md, "Cross-code:
LIGGGHTS on identical packs"). For each pack k: hopper pours and settles it (pour.seed k,
stages pour and settle, the pack at the opening kept as a snapshot), or with --pack-source
liggghts LIGGGHTS does (tools/liggghts_pour, seed k) and hopper reads its dump; hopper opens
it with each friction cap (`pour.mode: file`, the full clog window); LIGGGHTS opens it
(tools/to_liggghts, `liggghts -in in.discharge`) and tools/dump_discharge applies hopper's clog
rules to its dump. One CSV row per pack and code, with the discharge's wall time (the same 1 s
after the opening in both codes: hopper's `run` of the opened pack, LIGGGHTS's run of its
deck); tools/cross_code compares them.

    liggghts_discharge.py SCENE.yaml WORKDIR FIRST_SEED COUNT [--hopper build/hopper]
                          [--pack-source hopper|liggghts] [--threads 2]

SCENE is the study scene as the comparison runs it (e.g. input/flat_D3.yaml softened to
E x 0.001 with a 1 s time limit). A pack already done (its row in WORKDIR/rows.csv) is skipped,
so the same command continues an interrupted comparison.
"""
import argparse
import csv
import os
import subprocess
import sys
import time

import h5py
import yaml

here = os.path.dirname(os.path.abspath(__file__))
tools = os.path.join(here, "..", "..", "tools")
FIELDS = ["pack", "source", "code", "avalanche_size", "clog_time", "censored", "wall_seconds"]


def write_scene(path, scene):
    with open(path, "w") as f:
        yaml.safe_dump(scene, f, sort_keys=False)


def hopper_row(hopper, scene_path, out, threads):
    t0 = time.monotonic()
    subprocess.run([hopper, "run", scene_path, "--out", out, "--overwrite", "--quiet", "--threads", str(threads),
                    "--no-final-snapshot"], check=True, capture_output=True)
    with h5py.File(out) as f:
        r = f["results"][0]
        return dict(avalanche_size=int(r["avalanche_size"]), clog_time=float(r["clog_time"]), censored=int(r["censored"]),
                    wall_seconds=round(time.monotonic() - t0, 2))


def reference_run(a, base):
    """A hopper run of the scene with a few grains: its attributes give tools/liggghts_pour the
    scene's material, walls, time step and funnel."""
    ref = os.path.join(a.work, "reference.h5")
    if not os.path.exists(ref):
        scene = yaml.safe_load(yaml.safe_dump(base))
        scene["particles"]["count"] = 20
        scene["stages"] = ["pour"]
        write_scene(os.path.join(a.work, "reference.yaml"), scene)
        subprocess.run([a.hopper, "run", os.path.join(a.work, "reference.yaml"), "--out", ref, "--overwrite",
                        "--quiet", "--threads", "1"], check=True, capture_output=True)
    return ref


def hopper_pack(a, base, seed, d, pack):
    """Pack k poured and settled by hopper (pour.seed k), the pack at the opening a snapshot."""
    scene = yaml.safe_load(yaml.safe_dump(base))
    scene.setdefault("pour", {})["seed"] = seed
    scene["stages"] = ["pour", "settle"]
    write_scene(os.path.join(d, "pack.yaml"), scene)
    subprocess.run([a.hopper, "run", os.path.join(d, "pack.yaml"), "--out", pack, "--overwrite", "--quiet",
                    "--threads", str(a.threads), "--stage-snapshots"], check=True, capture_output=True)


def liggghts_pack(a, base, ref, seed, d, pack):
    """Pack k poured and settled by LIGGGHTS, then read into hopper (`pour.mode: file`, the pour
    stage alone) so that both codes open it from the same results file."""
    lig = os.path.join(d, "pour")
    subprocess.run([sys.executable, os.path.join(tools, "liggghts_pour"), ref, lig, "--seed", str(seed),
                    "--count", str(base["particles"]["count"])], check=True, capture_output=True)
    subprocess.run([a.liggghts, "-in", "in.pour"], cwd=lig, check=True, capture_output=True)
    scene = yaml.safe_load(yaml.safe_dump(base))
    scene["particles"].pop("count", None)
    scene["pour"] = {"mode": "file", "file": "pour/pack.dump", "overlap_tolerance": "0.05 d"}
    scene["stages"] = ["pour"]
    write_scene(os.path.join(d, "pack.yaml"), scene)
    subprocess.run([a.hopper, "run", os.path.join(d, "pack.yaml"), "--out", pack, "--overwrite", "--quiet",
                    "--threads", str(a.threads)], check=True, capture_output=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("work")
    ap.add_argument("first", type=int)
    ap.add_argument("count", type=int)
    ap.add_argument("--hopper", default=os.path.join(here, "..", "..", "build", "hopper"))
    ap.add_argument("--liggghts", default="liggghts")
    ap.add_argument("--threads", type=int, default=2,
                    help="hopper's threads (1 beside other work: OpenMP threads that wait for a core lose most)")
    ap.add_argument("--pack-source", choices=("hopper", "liggghts"), default="hopper",
                    help="who pours and settles the packs: hopper (pour.seed k) or LIGGGHTS (tools/liggghts_pour, seed k)")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    base = yaml.safe_load(open(a.scene))
    base.setdefault("discharge", {})["stop_at_rest"] = False  # the full window, as the dump's analysis
    rows_path = os.path.join(a.work, "rows.csv")
    done = set()
    if os.path.exists(rows_path):
        old = list(csv.DictReader(open(rows_path)))
        if old and "source" not in old[0]:  # rows from before the source and timing columns
            for r in old:
                r["source"] = "hopper"
            with open(rows_path, "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=FIELDS, restval="")
                w.writeheader()
                w.writerows(old)
        done = {(r["source"], int(r["pack"]), r["code"]) for r in old}
    new_file = not os.path.exists(rows_path)
    with open(rows_path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        if new_file:
            w.writeheader()
        for seed in range(a.first, a.first + a.count):
            d = os.path.join(a.work, f"pack_{seed}" if a.pack_source == "hopper" else f"liggghts_pack_{seed}")
            os.makedirs(d, exist_ok=True)
            pack = os.path.join(d, "pack.h5")
            if not os.path.exists(pack) and a.pack_source == "hopper":
                hopper_pack(a, base, seed, d, pack)
            elif not os.path.exists(pack):
                liggghts_pack(a, base, reference_run(a, base), seed, d, pack)
            for cap in ("total", "spring"):
                code = f"hopper-{cap}"
                if (a.pack_source, seed, code) in done:
                    continue
                scene = yaml.safe_load(yaml.safe_dump(base))
                scene["particles"].pop("count", None)
                # a softened pile's resting contacts overlap more than the default tolerance
                scene["pour"] = {"mode": "file", "file": "pack.h5", "overlap_tolerance": "0.05 d"}
                scene["stages"] = ["pour", "discharge"]
                scene.setdefault("contact", {})["friction_cap"] = cap
                write_scene(os.path.join(d, f"open_{cap}.yaml"), scene)
                row = hopper_row(a.hopper, os.path.join(d, f"open_{cap}.yaml"), os.path.join(d, f"open_{cap}.h5"),
                                 a.threads)
                w.writerow(dict(pack=seed, source=a.pack_source, code=code, **row))
                f.flush()
            if (a.pack_source, seed, "liggghts") not in done:
                lig = os.path.join(d, "liggghts")
                subprocess.run([sys.executable, os.path.join(tools, "to_liggghts"), pack, lig], check=True,
                               capture_output=True)
                t0 = time.monotonic()
                subprocess.run([a.liggghts, "-in", "in.discharge"], cwd=lig, check=True, capture_output=True)
                wall = round(time.monotonic() - t0, 2)
                subprocess.run([sys.executable, os.path.join(tools, "dump_discharge"), lig, "--csv",
                                os.path.join(lig, "row.csv")], check=True, capture_output=True)
                r = next(csv.DictReader(open(os.path.join(lig, "row.csv"))))
                w.writerow(dict(pack=seed, source=a.pack_source, code="liggghts", avalanche_size=r["avalanche_size"],
                                clog_time=r["clog_time"], censored=r["censored"], wall_seconds=wall))
                f.flush()
                os.remove(os.path.join(lig, "dump.discharge"))  # large; its row is kept
            print(f"pack {seed} done", flush=True)


if __name__ == "__main__":
    main()
