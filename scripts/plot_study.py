#!/usr/bin/env python3
"""Plots of a vslsph study (docs/accuracy-vs-time.md) from its CSVs.

usage: plot_study.py OUT_DIR   (the folder holding table1.csv and series.csv)

Writes into OUT_DIR:
  neighbors_variance.png  variance of the neighbour count over time, one line per run (Li et al. 2023, Fig. 4)
  pareto.png              density error and surge-front error against wall seconds per simulated second,
                          every run a point (unstable runs as crosses), the Pareto front of the stable runs drawn
  front.png               surge front Z = x/a against T with the Martin & Moyce 1952 data (if the study has it)
Exit status 3 when matplotlib is missing (the CSVs stay as they are).
"""
import csv
import math
import os
import sys


def read_csv(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    if not rows:
        return []
    return [dict(zip(rows[0], r)) for r in rows[1:]]


def num(text):
    try:
        x = float(text)
        return x if math.isfinite(x) else None
    except (TypeError, ValueError):
        return None


def pareto(points):
    """Points (cost, error) not dominated by another: lower cost and lower error, sorted by cost."""
    front, best = [], None
    for c, e in sorted(points):
        if best is None or e < best:
            front.append((c, e))
            best = e
    return front


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = sys.argv[1]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import matplotlib.ticker
    except ImportError:
        print("plot_study.py: matplotlib is not installed for " + sys.executable +
              " (Debian: apt-get install python3-matplotlib); table1.csv and series.csv are written, "
              "the plots are not", file=sys.stderr)
        return 3
    table = read_csv(os.path.join(out, "table1.csv"))
    series = read_csv(os.path.join(out, "series.csv"))
    cmap = plt.get_cmap("tab20")
    color = {row["run"]: cmap(k % 20) for k, row in enumerate(table)}  # one colour per run in every plot

    # Fig. 4: neighbour-count variance over time.
    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=100)
    for row in table:
        pts = [(num(s["time"]), num(s["neighbors_var"])) for s in series if s["run"] == row["run"]]
        pts = [p for p in pts if p[0] is not None and p[1] is not None]
        if pts:
            ax.plot(*zip(*pts), label=row["run"] + ("" if row["stable"] == "true" else " (unstable)"), lw=1.2,
                    color=color[row["run"]])
    ax.set_xlabel("t (s)")
    ax.set_ylabel("variance of neighbour count")
    ax.set_title("Neighbour-count variance (cf. Li et al. 2023, Fig. 4)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "neighbors_variance.png"))
    plt.close(fig)

    # Pareto: error against wall time per simulated second.
    fig, axes = plt.subplots(1, 2, figsize=(9.6, 4.0), dpi=100)
    for ax, key, label in ((axes[0], "density_err_mean", "mean compression error (% of rho0)"),
                           (axes[1], "front_rms", "surge-front RMS error (Z = x/a)")):
        scale = 100.0 if key == "density_err_mean" else 1.0
        stable = []
        for row in table:
            c, e = num(row["wall_s_per_sim_s"]), num(row[key])
            if c is None or e is None:
                continue
            ok = row["stable"] == "true"
            ax.scatter([c], [e * scale], marker="o" if ok else "x", s=28, color=color[row["run"]], zorder=3)
            ax.annotate(row["run"], (c, e * scale), fontsize=5, xytext=(3, 2), textcoords="offset points")
            if ok:
                stable.append((c, e * scale))
        front = pareto(stable)
        if front:
            ax.step(*zip(*front), where="post", color="black", lw=1, label="Pareto front (stable runs)")
            ax.legend(fontsize=7)
        if stable or any(num(r["wall_s_per_sim_s"]) for r in table):
            ax.set_xscale("log")
            # Plain numbers: under a decade the default labels its minor ticks as 2x10^0, 3x10^0, ...,
            # which overprint each other; over more than 20x only the decades are labelled.
            ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
            lo, hi = ax.get_xlim()
            narrow = hi < 20 * lo
            ax.xaxis.set_minor_formatter(matplotlib.ticker.FormatStrFormatter("%g") if narrow
                                         else matplotlib.ticker.NullFormatter())
            ax.tick_params(axis="x", which="minor", labelsize=6)
        ax.set_xlabel("wall s per simulated s")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3, which="both")
    axes[0].set_title("density error vs time")
    axes[1].set_title("front error vs time")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pareto.png"))
    plt.close(fig)

    data_path = os.path.join(out, "front_data.csv")
    if os.path.exists(data_path):
        data = read_csv(data_path)
        fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=100)
        ax.plot([num(d["T"]) for d in data], [num(d["Z"]) for d in data], "ks", ms=4,
                label="Martin & Moyce 1952")
        for row in table:
            pts = [(num(s["front_T"]), num(s["front_Z"])) for s in series if s["run"] == row["run"]]
            pts = [p for p in pts if p[0] is not None and p[1] is not None]
            if pts:
                ax.plot(*zip(*pts), lw=1, label=row["run"], color=color[row["run"]])
        ax.set_xlabel("T = n t sqrt(g/a)")
        ax.set_ylabel("Z = x/a")
        ax.set_title("Surge front")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=2)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "front.png"))
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
