#!/usr/bin/python3
"""Fig. 2: squared MTF of the focus-sweep PSF along the speed axis, disc (Eq. 6) against bowl
(Eq. 13), at the paper's A = 100 px, w = 1/s, |f| = 0.1 cycles/px, s = 0.

Plots the T → ∞ closed forms and the continuous finite-exposure OTF (`sweep mtf`) at T = 1 and 16,
all as |OTF|²·w²|f|²/A² (the disc's peak is 1, the bowl's plateau π²/16). Writes
fig2_mtf_speed.png and .csv into $OUT (default out/figures/).
"""
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from sweep_common import out_dir, run_sweep, save_figure

A, W, F = 100.0, 1.0, 0.1


def curves(bokeh, T):
    j = json.loads(run_sweep("mtf", "--bokeh", bokeh, "--A", A, "--w", W, "--T", T, "--S", T, "--M", 100,
                             "--f", F, "--json", capture=True))
    c = j["curves"][0]  # s = 0
    scale = W * W * F * F / (A * A)
    return c["m_par"], [v * scale for v in c["mtf2"]], [v * scale for v in c.get("mtf2_closed_form", [])]


def main():
    out = out_dir()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    rows = []
    for bokeh, colour in (("disc", "tab:red"), ("bowl", "tab:blue")):
        for T, style in ((1, ":"), (16, "-")):
            m, v, closed = curves(bokeh, T)
            ax.plot(m, v, style, color=colour, lw=1, label="%s, T = %g s" % (bokeh, T))
            rows += [(bokeh, T, a, b, c) for a, b, c in zip(m, v, closed)]
        ax.plot(m, closed, "--", color=colour, lw=2, alpha=0.6, label="%s, Eq. %s (T → ∞)" % (bokeh, "6" if bokeh == "disc" else "13"))
    ax.set_xlabel("object speed along f, m·f/|f| (px/s)")
    ax.set_ylabel("|OTF|² · w²|f|² / A²")
    ax.set_title("Fig. 2: squared MTF against speed (A = 100, w = 1, |f| = 0.1, s = 0)")
    ax.legend(fontsize=8)
    save_figure(fig, out, "fig2_mtf_speed", ["bokeh", "T", "m_par", "mtf2_scaled", "closed_form_scaled"], rows)


if __name__ == "__main__":
    main()
