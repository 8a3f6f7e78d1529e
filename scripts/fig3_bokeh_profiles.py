#!/usr/bin/python3
"""Fig. 3: radial profiles of the bokehs disc, bowl and clipped bowl (α = ½).

Each profile is measured from `sweep.psf` (the module's `sweep psf`) with a near-instantaneous
exposure (T = 1e-4 s, s = 1: a single bokeh of diameter A = 200 px, area-integrated per pixel),
scaled to transmittance by the bokeh's area and efficiency: τ(r) = value · π(A/2)² · η. The
paper's formulas are drawn dashed on top of the measured per-pixel histograms (pale steps).
Writes fig3_bokeh_profiles.png and .csv into $OUT.
"""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sweep_common import COLOURS, LABELS, figure_style, out_dir, save_figure, sweep_module

A, SIZE = 200.0, 221
EFFICIENCY = {"disc": 1.0, "bowl": 1.0, "clipped_bowl": 0.4375}


def analytic(name, r):
    b = 1 / (2 * np.sqrt(np.maximum(1 - r * r, 1e-12)))
    if name == "disc":
        return np.where(r < 1, 1.0, 0.0)
    if name == "bowl":
        return np.where(r < 1, b, 0.0)
    return np.where(r < 1, np.minimum(0.5 * b, 1.0), 0.0)


def main():
    figure_style()
    out = out_dir()
    fig, ax = plt.subplots(figsize=(7.5, 5), layout="constrained")
    rows = []
    formula = {"disc": "R(|u|/A) = 1", "bowl": "B_A(u), Eq. 11", "clipped_bowl": "min{½ B_A, R}, Eq. 14"}
    for name in ("disc", "bowl", "clipped_bowl"):
        colour = COLOURS[name]
        img = sweep_module().psf(bokeh=name, A=A, w=1, T=1e-4, s=1, m=(0, 0), size=SIZE).astype(np.float64)
        c = SIZE // 2
        row = img[c, c:]
        r = np.arange(len(row)) / (A / 2)
        tau = row * math.pi * (A / 2) ** 2 * EFFICIENCY[name]
        # Measured: pale, wide steps (one per pixel) under the theory line.
        ax.step(r, tau, where="mid", color=colour, lw=4, alpha=0.3, zorder=2, solid_joinstyle="miter",
                label="%s: sweep psf (per pixel)" % LABELS[name])
        # Theory: the closed form, sampled densely, dashed and on top.
        rr = np.concatenate([np.linspace(0, 1 - 1e-9, 4000), [1 + 1e-9, 1.1]])
        ax.plot(rr, analytic(name, rr), ls=(0, (4, 2)), color=colour, lw=1.6, zorder=4,
                label="%s: theory %s" % (LABELS[name], formula[name]))
        rows += [(name, a, b, float(analytic(name, np.array(a)))) for a, b in zip(r, tau)]
    ax.axvline(1, color="0.5", lw=0.8, ls=":", zorder=0)
    ax.annotate("B_A(u) = A / (2√(A² − 4|u|²))\nis singular at the rim |u| = A/2", xy=(0.995, 1.9), xytext=(0.5, 1.9),
                fontsize=9, va="center",
                arrowprops=dict(arrowstyle="->", color="0.3"))
    ax.set_xlim(0, 1.1)
    ax.set_ylim(0, 3)
    ax.set_xlabel("radius |u| / (A/2)   (dimensionless; A = %g px)" % A)
    ax.set_ylabel("transmittance τ (open aperture = 1)")
    top = ax.secondary_xaxis("top", functions=(lambda v: v * A / 2, lambda v: v / (A / 2)))
    top.set_xlabel("radius |u| (px)")
    ax.set_title("Fig. 3: radial profiles of the bokehs (instantaneous PSFs)")
    ax.grid(alpha=0.25)
    ax.legend(loc="upper left", fontsize=9)
    save_figure(fig, out, "fig3_bokeh_profiles", ["bokeh", "r_over_R", "tau_measured", "tau_formula"], rows)


if __name__ == "__main__":
    main()
