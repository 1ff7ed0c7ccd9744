"""tools/dump_discharge and tools/cross_code on synthetic runs with known answers. A dump of
four grains, one frame per 0.1 s: grains 1 and 2 pass the exit depth at 0.1 and 0.3 s, grain 3
stays at the orifice moving at 1 mm/s (under clog_speed), grain 4 far above moving fast
(outside the observed region): the clog comes 0.3 s after the last exit, s = 2 at 0.3 s. The
same with grain 3 at 1 cm/s never clogs and is censored at the 1 s limit with 2 out. Rows of
five packs: the spring cap equals LIGGGHTS on three and is one larger on two; the total cap has
a flow where LIGGGHTS clogged. Rows of two packs poured by LIGGGHTS, in the format with the
source and wall-time columns, are counted apart: one identical s, one differing by 3, and the
median wall times.

    test_cross_code.py TOOLS_DIR WORKDIR
"""
import csv
import json
import os
import subprocess
import sys

tools, work = sys.argv[1:3]
os.makedirs(work, exist_ok=True)


def run_dir(name, speed3):
    d = os.path.join(work, name)
    os.makedirs(d, exist_ok=True)
    json.dump(dict(time_step=1e-3, dump_every=100, time_limit=1.0, exit_depth=1e-3, removal_depth=5e-3,
                   clog_window=0.3, clog_speed=5e-3, observe_radius=9e-3, particles=4), open(os.path.join(d, "discharge.json"), "w"))
    with open(os.path.join(d, "dump.discharge"), "w") as f:
        for k in range(11):
            t = 0.1 * k
            # out at the exit depth, then gone below the removal depth a frame later
            z1 = 1e-3 if k < 1 else -2e-3 if k == 1 else -1e-2
            z2 = 1e-3 if k < 3 else -2e-3 if k == 3 else -1e-2
            f.write(f"ITEM: TIMESTEP\n{100 * k}\nITEM: NUMBER OF ATOMS\n4\nITEM: BOX BOUNDS\n0 1\n0 1\n0 1\n"
                    f"ITEM: ATOMS id x y z vx vy vz\n1 0 0 {z1} 0 0 -0.5\n2 0 0 {z2} 0 0 -0.5\n"
                    f"3 0 0 5e-4 {speed3} 0 0\n4 0 0 0.05 1 0 0\n")
    return d


out = subprocess.run([os.path.join(tools, "dump_discharge"), run_dir("clog", 1e-3), run_dir("flow", 1e-2),
                      "--csv", os.path.join(work, "runs.csv")], check=True, capture_output=True, text=True).stdout
print(out)
rows = list(csv.DictReader(open(os.path.join(work, "runs.csv"))))
assert (int(rows[0]["avalanche_size"]), round(float(rows[0]["clog_time"]), 9), int(rows[0]["censored"])) == (2, 0.3, 0), rows[0]
assert round(float(rows[0]["end"]), 9) == 0.6, rows[0]  # 0.3 s after the last exit
assert (int(rows[1]["avalanche_size"]), int(rows[1]["censored"])) == (2, 1), rows[1]

packs = os.path.join(work, "rows.csv")
with open(packs, "w") as f:
    f.write("pack,code,avalanche_size,clog_time,censored\n")
    for p, (lig, spring, total) in enumerate([(5, 5, 5), (8, 8, 9), (12, 12, 12), (7, 8, 7), (20, 21, 300)], 1):
        f.write(f"{p},liggghts,{lig},0.1,0\n{p},hopper-spring,{spring},0.1,0\n")
        f.write(f"{p},hopper-total,{total},0.1,{1 if total == 300 else 0}\n")
lig_packs = os.path.join(work, "rows_liggghts_packs.csv")
with open(lig_packs, "w") as f:
    f.write("pack,source,code,avalanche_size,clog_time,censored,wall_seconds\n")
    for p, (lig, spring, wl, wh) in enumerate([(6, 6, 100.0, 10.0), (9, 12, 140.0, 20.0)], 1):
        f.write(f"{p},liggghts,liggghts,{lig},0.1,0,{wl}\n{p},liggghts,hopper-spring,{spring},0.1,0,{wh}\n")
table = os.path.join(work, "table.csv")
out = subprocess.run([os.path.join(tools, "cross_code"), packs, lig_packs, "--csv", table,
                      "--plot", os.path.join(work, "ps.png")], check=True, capture_output=True, text=True).stdout
print(out)
t = {(r["source"], r["variant"]): r for r in csv.DictReader(open(table))}
lp = t[("liggghts", "hopper-spring")]
assert (int(lp["packs"]), int(lp["identical_s"]), float(lp["mean_difference"])) == (2, 1, 1.5), lp
assert (float(lp["wall_hopper"]), float(lp["wall_liggghts"])) == (15.0, 120.0), lp
assert ("liggghts", "hopper-total") not in t, "no total-cap rows for LIGGGHTS's packs"
t = {v: r for (src, v), r in t.items() if src == "hopper"}
s = t["hopper-spring"]
assert (int(s["packs"]), int(s["both_clogged"]), int(s["identical_s"])) == (5, 5, 3), s
assert abs(float(s["mean_difference"]) - 0.4) < 1e-12 and int(s["flows_hopper"]) == 0, s
tt = t["hopper-total"]
assert (int(tt["both_clogged"]), int(tt["identical_s"]), int(tt["flows_hopper"]), int(tt["flows_liggghts"])) == (4, 3, 1, 0), tt
print("the dump's clog and censoring by hopper's rules; identical shares, differences and flows counted")
