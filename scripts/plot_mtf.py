#!/usr/bin/python3
"""Draws the JSON of `sweep mtf` (called by `sweep mtf --plot out.png`).

    plot_mtf.py [--table1] IN.json OUT.png

Normal mode: squared MTF along the speed axis (m·f/|f|) for each depth s, divided by the Table 1
bound 2A³T/(3SM|f|²), with the T → ∞ closed form where the paper has one; and against |f|. --table1: measured
(finite T, per sub-range rho) against the theoretical percentages.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot_curves(j, out):
    fig, (ax, axf) = plt.subplots(1, 2, figsize=(12, 4.5))
    bound = j["bound"]
    for c in j["curves"]:
        line, = ax.plot(c["m_par"], [v / bound for v in c["mtf2"]], label="s = %g (T = %g)" % (c["s"], j["T"]))
    c = j["curves"][0]
    if "mtf2_closed_form" in c:
        ax.plot(c["m_par"], [v / bound for v in c["mtf2_closed_form"]], "k--", label="closed form, T → ∞")
    ax.axvspan(-j["M"] / 2, j["M"] / 2, color="0.9", zorder=0, label="|m| ≤ M/2")
    ax.set_xlabel("speed along f, m·f/|f| (px/s)")
    ax.set_ylabel("|OTF|² / bound 2A³T/(3SM|f|²)")
    ax.set_title("%s: A=%g, w=%g, S=%g, M=%.4g, |f|=%g" % (j["bokeh"]["type"], j["A"], j["w"], j["S"], j["M"], j["f"]))
    ax.legend(fontsize=8)
    for c in j.get("frequency_curves", []):
        axf.semilogy(c["f"], c["mtf2"], label="s = %g, m·f/|f| = %g" % (c["s"], c["m_par"]))
    axf.set_xlabel("|f| (cycles/px)")
    axf.set_ylabel("|OTF|² (paper units)")
    axf.set_title("along the frequency axis (T = %g)" % j["T"])
    axf.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def plot_table1(t, out):
    fig, axes = plt.subplots(1, 2, figsize=(9, 4))
    for ax, key, title in ((axes[0], "hf_preservation_percent", "high-frequency preservation (% of bound)"),
                           (axes[1], "invariance_percent", "PSF invariance (%)")):
        for name, colour in (("disc", "tab:red"), ("bowl", "tab:blue")):
            v = t[name]
            rhos = [m["rho"] for m in v["measured"]]
            ax.plot(rhos, [m[key] for m in v["measured"]], "o-", color=colour, label="%s measured (T=%g)" % (name, v["T"]))
            ax.axhline(v["theory"][key], color=colour, ls="--", label="%s theory (T → ∞)" % name)
        ax.set_xlabel("sub-range rho (|s| ≤ rho S/2, |m| ≤ rho M/2)")
        ax.set_title(title, fontsize=10)
        ax.set_ylim(0, 105)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    args = sys.argv[1:]
    table1 = "--table1" in args
    args = [a for a in args if a != "--table1"]
    if len(args) != 2:
        sys.exit(__doc__)
    with open(args[0]) as f:
        j = json.load(f)
    (plot_table1 if table1 else plot_curves)(j, args[1])


if __name__ == "__main__":
    main()
