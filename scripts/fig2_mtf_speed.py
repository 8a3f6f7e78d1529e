#!/usr/bin/python3
"""Fig. 2: squared MTF of the focus-sweep PSF along the speed axis, disc (Eq. 6) against bowl
(Eq. 13), at the paper's A = 100 px, w = 1/s, |f| = 0.1 cycles/px, s = 0.

Plots the T → ∞ closed forms and the continuous finite-exposure OTF (`sweep mtf`) at T = 1 and 16,
all as |OTF|²·w²|f|²/A² (the disc's peak is 1, the bowl's plateau π²/16). Writes
fig2_mtf_speed.png and .csv into $OUT (default out/figures/).
"""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from sweep_common import COLOURS, figure_style, out_dir, save_figure, sweep_module

A, W, F = 100.0, 1.0, 0.1


def curves(bokeh, T):
    j = sweep_module().mtf(bokeh=bokeh, A=A, w=W, T=T, S=T, M=100, f=F)
    c = j["curves"][0]  # s = 0
    scale = W * W * F * F / (A * A)
    return c["m_par"], [v * scale for v in c["mtf2"]], [v * scale for v in c.get("mtf2_closed_form", [])]


def main():
    figure_style()
    out = out_dir()
    fig, ax = plt.subplots(figsize=(8, 5.2), layout="constrained")
    rows = []
    for bokeh in ("disc", "bowl"):
        colour = COLOURS[bokeh]
        for T, style, lw, alpha in ((1, (0, (1.5, 1.5)), 1.3, 0.9), (16, "-", 1.1, 1.0)):
            m, v, closed = curves(bokeh, T)
            ax.plot(m, v, ls=style, color=colour, lw=lw, alpha=alpha, zorder=3,
                    label="%s, T = %g s (sweep mtf)" % (bokeh, T))
            rows += [(bokeh, T, a, b, c) for a, b, c in zip(m, v, closed)]
        # Theory: a wide pale band under the finite-T curves (the T = 16 s curve runs inside it).
        ax.plot(m, closed, "-", color=colour, lw=7, alpha=0.25, zorder=2, solid_capstyle="butt",
                label="%s, theory Eq. %s (T → ∞)" % (bokeh, "6" if bokeh == "disc" else "13"))
    ax.axhline(math.pi ** 2 / 16, color="tab:blue", lw=0.7, ls=":", zorder=1)
    ax.annotate("π²/16", xy=(-55, math.pi ** 2 / 16), xytext=(-55, math.pi ** 2 / 16 + 0.04), fontsize=9, color="tab:blue")
    for edge in (-A * W / 2, A * W / 2):
        ax.axvline(edge, color="0.5", lw=0.7, ls=":", zorder=1)
    ax.text(A * W / 2 - 1, 1.14, "±Aw/2 = ±%g px/s" % (A * W / 2), fontsize=9, color="0.35", ha="right", va="top")
    ax.set_xlabel("object speed along f, m·f/|f| (px/s)")
    ax.set_ylabel("|OTF|² · w²|f|² / A²  (dimensionless)")
    ax.set_title("Fig. 2: squared MTF against object speed\n(A = 100 px, w = 1 /s, |f| = 0.1 cycles/px, s = 0)")
    ax.set_ylim(-0.02, 1.18)
    ax.grid(alpha=0.25)
    ax.legend(loc="lower center", ncol=2, fontsize=9)
    save_figure(fig, out, "fig2_mtf_speed", ["bokeh", "T", "m_par", "mtf2_scaled", "closed_form_scaled"], rows)


if __name__ == "__main__":
    main()
