#!/usr/bin/python3
"""Fig. 3: radial profiles of the bokehs disc, bowl and clipped bowl (α = ½).

Each profile is measured from `sweep psf` with a near-instantaneous exposure (T = 1e-4 s, s = 1:
a single bokeh of diameter A = 200 px, area-integrated per pixel), scaled to transmittance by the
bokeh's area and efficiency from the EXR header's parameters: τ(r) = value · π(A/2)² · η. The
paper's formulas are drawn for reference. Writes fig3_bokeh_profiles.png and .csv into $OUT.
"""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sweep_common import out_dir, read_exr_y, run_sweep, save_figure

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
    out = out_dir()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    rows = []
    for name, colour in (("disc", "tab:red"), ("bowl", "tab:blue"), ("clipped_bowl", "tab:green")):
        exr = os.path.join(out, "fig3_%s.exr" % name)
        run_sweep("psf", "--bokeh", name, "--A", A, "--w", 1, "--T", 1e-4, "--s", 1, "--m", "0,0", "--size", SIZE, "-o", exr)
        img = read_exr_y(exr)
        c = SIZE // 2
        row = img[c, c:]
        r = np.arange(len(row)) / (A / 2)
        tau = row * math.pi * (A / 2) ** 2 * EFFICIENCY[name]
        ax.step(r, tau, where="mid", color=colour, label="%s (sweep psf, pixel areas)" % name)
        rr = np.linspace(0, 1.1, 1000)
        ax.plot(rr, analytic(name, rr), ":", color=colour, lw=1)
        rows += [(name, a, b, float(analytic(name, np.array(a)))) for a, b in zip(r, tau)]
        os.remove(exr)
    ax.set_ylim(0, 3)
    ax.set_xlabel("radius |u| / (A/2)")
    ax.set_ylabel("transmittance τ (open disc = 1)")
    ax.set_title("Fig. 3: bokeh profiles (dotted: Eq. 11 / 14; the bowl's rim is singular)")
    ax.legend(fontsize=8)
    save_figure(fig, out, "fig3_bokeh_profiles", ["bokeh", "r_over_R", "tau_measured", "tau_formula"], rows)


if __name__ == "__main__":
    main()
