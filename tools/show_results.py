#!/usr/bin/python3
"""Print the results table of hopper HDF5 files (one row per replica) and a short summary.

usage: tools/show_results.py RESULTS.h5 [...]
"""
import sys

import h5py
import numpy as np


def show(path):
    with h5py.File(path, "r") as f:
        rows = f["results"][:]
        reasons = h5py.check_enum_dtype(f["results"].dtype["end_reason"])
        names = {v: k for k, v in reasons.items()}
        print(f"{path}: {len(rows)} replica(s); scene {f.attrs['scene_path']}")
        print(f"  features: {f.attrs['features']}")
        cols = ["seed", "avalanche_size", "clog_time", "end_reason", "pour_time", "settle_time",
                "discharge_time", "particles_remaining", "steps", "wall_seconds"]
        print("  " + " ".join(f"{c:>16}" for c in cols))
        for r in rows:
            cells = []
            for c in cols:
                v = r[c]
                if c == "end_reason":
                    v = names[int(v)]
                cells.append(f"{v:>16.6g}" if isinstance(v, (float, np.floating)) else f"{v!s:>16}")
            print("  " + " ".join(cells))
        clogged = rows[rows["censored"] == 0]
        if len(clogged):
            s = clogged["avalanche_size"]
            err = s.std(ddof=1) / np.sqrt(len(s)) if len(s) > 1 else float("nan")
            print(f"  clogged: {len(clogged)}, <s> = {s.mean():.2f} +- {err:.2f}; "
                  f"censored: {len(rows) - len(clogged)}")
        if "discharge" in f:
            t, out = f["discharge/time"][...], f["discharge/exits"][...]
            rate = out[-1] / t[-1] if len(t) > 1 and t[-1] > 0 else float("nan")
            print(f"  discharge curve: {len(t)} points over {t[-1]:.4g} s, {out[-1]} out, "
                  f"mean rate {rate:.4g} particles/s (tools/beverloo fits the steady part)")
        if "snapshots" in f:
            print(f"  snapshots: {len(f['snapshots'])} (open {path.rsplit('.', 1)[0]}.xmf in ParaView)")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for p in sys.argv[1:]:
        show(p)
