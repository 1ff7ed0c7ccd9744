#!/usr/bin/python3
"""Cost against error of the accuracy benchmark (`hopper bench --accuracy --csv FILE`): one
panel per error measure, the cost per particle and simulated second on the x axis, one marker
per setting (colour: time step in Rayleigh times, shape: stiffness scale, filled: double, open:
mixed, open with a cross: float), the 1 % line drawn.

    tools/accuracy_plot.py accuracy.csv --out accuracy.png [--title "NVIDIA H100 80GB HBM3"]
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MEASURES = [
    ("restitution_error", "restitution (worst of 0.05-2 m/s)"),
    ("contact_time_error", "contact time (worst of 0.05-2 m/s)"),
    ("impulse_ratio_error", "oblique impact: J_t / J_n"),
    ("tangential_shape_error", "oblique impact: F_t(t / t_c) / max F_n"),
    ("pile_balance", "settled pile: |walls - weight| / weight"),
]
MARKERS = ["o", "s", "^", "D", "v", "P"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    with open(a.csv) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"{a.csv} holds no settings")
    fractions = sorted({float(r["dt_fraction"]) for r in rows})
    scales = sorted({float(r["stiffness_scale"]) for r in rows}, reverse=True)
    cmap = plt.get_cmap("viridis")
    fig, grid = plt.subplots(2, 3, figsize=(13, 8), sharex=True)
    axes = grid.flat
    for ax, (key, label) in zip(axes, MEASURES):
        for r in rows:
            err = float(r[key])
            if err == 0:  # the reference against itself
                continue
            c = cmap(fractions.index(float(r["dt_fraction"])) / max(1, len(fractions) - 1))
            m = MARKERS[scales.index(float(r["stiffness_scale"])) % len(MARKERS)]
            x = float(r["cost_per_simulated_second"])
            mode = r.get("precision", "double")
            if mode == "double":
                ax.scatter(x, err, color=c, marker=m)
            else:
                ax.scatter(x, err, facecolors="none", edgecolors=[c], marker=m)
                if mode == "float":
                    ax.scatter(x, err, color=c, marker="+")
        ax.axhline(0.01, color="grey", ls="--", lw=0.8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(label, fontsize=9)
        ax.set_xlabel("cost [s per particle per simulated s]")
    for ax in grid[:, 0]:
        ax.set_ylabel("relative error against the reference")
    handles = [plt.Line2D([], [], ls="", marker="o", color=cmap(i / max(1, len(fractions) - 1)),
                          label=f"dt = {f:g} t_R") for i, f in enumerate(fractions)]
    handles += [plt.Line2D([], [], ls="", marker=MARKERS[i % len(MARKERS)], color="k",
                           label=f"E x {s:g}") for i, s in enumerate(scales)]
    modes = sorted({r.get("precision", "double") for r in rows})
    if modes != ["double"]:
        handles += [plt.Line2D([], [], ls="", marker="o", color="k", label="double"),
                    plt.Line2D([], [], ls="", marker="o", markerfacecolor="none", color="k", label="mixed"),
                    plt.Line2D([], [], ls="", marker="P", markerfacecolor="none", color="k", label="float")]
    legend = grid.flat[len(MEASURES)]
    legend.axis("off")
    legend.legend(handles=handles, fontsize=9, loc="center",
                  title="dashed: 1 %; reference: " + min(rows, key=lambda r: float(r["dt"]))["dt_fraction"] + " t_R, E x 1")
    backend = rows[0]["backend"]
    fig.suptitle(f"accuracy against cost ({backend} backend{', ' + a.title if a.title else ''})")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
