#!/usr/bin/python3
"""Draws the JSON of `sweep mtf` (called by `sweep mtf --plot out.png`).

    plot_mtf.py [--table1] IN.json OUT.png

The format is OUT's extension, PNG without one: `sweep mtf --plot` hands over its temporary as
/dev/fd/3.

Normal mode: squared MTF along the speed axis (m·f/|f|) for each depth s, divided by the Table 1
bound 2A³T/(3SM|f|²), with the T → ∞ closed form where the paper has one; and against |f|. --table1: measured
(finite T, per sub-range rho) against the theoretical percentages.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


COLOURS = {"disc": "tab:red", "bowl": "tab:blue", "clipped_bowl": "tab:green"}  # as the paper's figures
DPI = 110


def style():
    """Font sizes legible at the PNG's size (DPI 110): 10 pt text, 9 pt legends and ticks."""
    matplotlib.rcParams.update({"font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10,
                                "figure.titlesize": 12, "legend.fontsize": 9, "xtick.labelsize": 9,
                                "ytick.labelsize": 9, "legend.framealpha": 0.9})


def save(fig, out):
    """Writes the figure through one open() of `out` (given a name without an extension, such as
    /dev/fd/3, savefig would append ".png" to it)."""
    name = out.rsplit("/", 1)[-1]
    ext = name.rpartition(".")[2] if "." in name else "png"
    with open(out, "wb") as f:
        fig.savefig(f, format=ext, dpi=DPI)


def plot_curves(j, out):
    style()
    fig, (ax, axf) = plt.subplots(1, 2, figsize=(13, 5.8), layout="constrained")
    bound = j["bound"]
    for c in j["curves"]:
        ax.plot(c["m_par"], [v / bound for v in c["mtf2"]], lw=1.5, zorder=3,
                label="s = %g (T = %g s, sweep mtf)" % (c["s"], j["T"]))
    c = j["curves"][0]
    if "mtf2_closed_form" in c:
        ax.plot(c["m_par"], [v / bound for v in c["mtf2_closed_form"]], "k--", lw=1.6, zorder=4,
                label="closed form, T → ∞ (any |s| ≤ Tw/2)")
    ax.axvspan(-j["M"] / 2, j["M"] / 2, color="0.92", zorder=0, label="|m| ≤ M/2 = %.4g px/s" % (j["M"] / 2))
    ax.set_xlabel("object speed along f, m·f/|f| (px/s)")
    ax.set_ylabel("|OTF|² / bound 2A³T/(3SM|f|²)  (dimensionless)")
    ax.set_title("along the speed axis (|f| = %g cycles/px)" % j["f"])
    ax.grid(alpha=0.25)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    for c in j.get("frequency_curves", []):
        axf.semilogy(c["f"], c["mtf2"], lw=1.5, label="s = %g, m·f/|f| = %.3g px/s" % (c["s"], c["m_par"]))
    axf.set_xlabel("spatial frequency |f| (cycles/px)")
    axf.set_ylabel("|OTF|²  (un-normalised kernel, as Eq. 6/13)")
    axf.set_title("along the frequency axis (T = %g s)" % j["T"])
    axf.grid(alpha=0.25, which="both")
    if j.get("frequency_curves"):
        axf.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    b = j["bokeh"]
    name = b.get("type", "?") if isinstance(b, dict) else str(b)
    fig.suptitle("Squared MTF of the focus-sweep PSF, %s bokeh: A = %g px, w = %g /s, T = %g s, S = %g, M = %.4g px/s"
                 % (name, j["A"], j["w"], j["T"], j["S"], j["M"]))
    save(fig, out)


def plot_table1(t, out):
    style()
    fig, axes = plt.subplots(1, 2, figsize=(11.5, 5), layout="constrained")
    panels = ((axes[0], "hf_preservation_percent", "high-frequency preservation", "worst-case |OTF|² (% of the upper bound)"),
              (axes[1], "invariance_percent", "PSF invariance", "worst / best |OTF|² (%)"))
    for ax, key, title, ylabel in panels:
        for name, v in t.items():
            colour = COLOURS.get(name)
            rhos = [m["rho"] for m in v["measured"]]
            ax.plot(rhos, [m[key] for m in v["measured"]], "o-", color=colour, lw=1.8, ms=6, zorder=3,
                    label="%s measured (T = %g s)" % (name, v["T"]))
            if all("theory_on_subrange" in m for m in v["measured"]):
                ax.plot(rhos, [m["theory_on_subrange"][key] for m in v["measured"]], "x:", color=colour, ms=8,
                        mew=2, lw=1.2, zorder=4, label="%s theory on the sub-range (T → ∞)" % name)
            ax.axhline(v["theory"][key], color=colour, ls="--", lw=1.2, zorder=2,
                       label="%s theory, paper's Table 1 (%.1f %%)" % (name, v["theory"][key]))
        ax.set_xlabel("sub-range ρ  (|s| ≤ ρS/2, |m| ≤ ρM/2; dimensionless)")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.set_ylim(0, 105)
        ax.grid(alpha=0.25)
        ax.legend(loc="lower left")
    any_v = next(iter(t.values()))
    ms = ", ".join("M = %.4g px/s (%s)" % (v["M"], n) for n, v in t.items())
    fig.suptitle("Table 1: figures of merit of the focus-sweep PSF\nA = %g px, w = %g /s, T = %g s, S = %g, |f| = %g cycles/px, %s"
                 % (any_v["A"], any_v["w"], any_v["T"], any_v["S"], any_v["f"], ms))
    save(fig, out)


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
