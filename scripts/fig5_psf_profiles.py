#!/usr/bin/python3
"""Fig. 5: vertical and horizontal profiles through the centre of the focus-sweep PSF of a
vertically moving point (m = (0, 30) px/s, s = 0; A = 100 px, w = 1/s, T = 1 s) for the disc, the
bowl and the clipped bowl (α = ½). With the disc the vertical profile is wider (the PSF stretches
along the motion); with the bowls the two nearly coincide where both have light (|x| up to about
15 px; past the horizontal profile's end, 20 px here, only the vertical one has light, whatever the
bokeh). Log intensity, as the paper: one panel per bokeh with both profiles overlaid, and under it
their ratio where both have light.
Writes fig5_psf_profiles.png and .csv into $OUT.
"""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sweep_common import COLOURS, LABELS, figure_style, out_dir, save_figure, sweep_module

SIZE = 257
M = (0, 30)
A, W, T, SPEED = 100.0, 1.0, 1.0, 30.0
# Supports along the two profiles: at time t the bokeh is a disc of radius A·w·|t|/2 centred 30·t px
# below the point, so the horizontal line through the centre ends at (T/2)·√((Aw/2)² − |m|²) and the
# vertical one at (T/2)·(Aw/2 + |m|). Past the horizontal end only the vertical profile has light.
H_END = T / 2 * math.sqrt((A * W / 2) ** 2 - SPEED ** 2)
V_END = T / 2 * (A * W / 2 + SPEED)


def main():
    figure_style()
    out = out_dir()
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.4), sharex=True, sharey="row", layout="constrained",
                             gridspec_kw={"height_ratios": [2.2, 1]})
    rows = []
    for k, name in enumerate(("disc", "bowl", "clipped_bowl")):
        ax, axr = axes[0, k], axes[1, k]
        img = sweep_module().psf(bokeh=name, A=100, w=1, T=1, s=0, m=M, size=SIZE).astype(np.float64)
        c = SIZE // 2
        x = np.arange(SIZE) - c
        vertical, horizontal = img[:, c], img[c, :]
        # As the paper: red vertical under green horizontal, so a match hides the red line.
        ax.semilogy(x, np.maximum(vertical, 1e-9), color="tab:red", lw=3, alpha=0.85, zorder=2,
                    label="vertical (along the motion)")
        ax.semilogy(x, np.maximum(horizontal, 1e-9), color="tab:green", lw=1.6, ls=(0, (5, 2)), zorder=3,
                    label="horizontal (across the motion)")
        for a in (ax, axr):
            a.axvspan(-H_END, H_END, color="0.93", zorder=0)
            a.grid(alpha=0.3)
        ax.set_title(LABELS[name], color=COLOURS[name], fontweight="bold")
        ax.set_ylim(1e-6, 1)
        ax.legend(loc="upper right", fontsize=9)
        if k == 0:
            ax.text(0, 2e-6, "horizontal support\n|x| ≤ %.0f px" % H_END, ha="center", va="bottom", fontsize=9, color="0.3")
        # Vertical over horizontal where both have light: 1 = the same profile.
        inside = np.abs(x) < H_END - 1
        ratio = np.where(inside & (horizontal > 0), vertical / np.where(horizontal > 0, horizontal, 1), np.nan)
        axr.axhline(1, color="k", lw=0.8, ls=":")
        axr.plot(x, ratio, color=COLOURS[name], lw=1.8, marker="o", ms=2.5)
        axr.set_xlabel("offset from the PSF centre (px)")
        rows += [(name, int(a), float(v), float(h)) for a, v, h in zip(x, vertical, horizontal)]
    axes[0, 0].set_xlim(-V_END - 15, V_END + 15)
    axes[1, 0].set_ylim(0.5, 3)
    axes[0, 0].set_ylabel("PSF (fraction of the energy per px)")
    axes[1, 0].set_ylabel("vertical / horizontal")
    fig.suptitle("Fig. 5: profiles through the centre of the focus-sweep PSF of a vertically moving point\n"
                 "m = (0, 30) px/s, s = 0, A = 100 px, w = 1 /s, T = 1 s (log scale; grey: where both profiles have light)")
    save_figure(fig, out, "fig5_psf_profiles", ["bokeh", "offset_px", "vertical", "horizontal"], rows)


if __name__ == "__main__":
    main()
