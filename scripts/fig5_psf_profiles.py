#!/usr/bin/python3
"""Fig. 5: vertical and horizontal profiles through the centre of the focus-sweep PSF of a
vertically moving point (m = (0, 30) px/s, s = 0; A = 100 px, w = 1/s, T = 1 s) for the disc, the
bowl and the clipped bowl (α = ½). With the disc the vertical profile is wider (the PSF stretches
along the motion); with the bowls the two nearly coincide. Log intensity, as the paper.
Writes fig5_psf_profiles.png and .csv into $OUT.
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sweep_common import out_dir, read_exr_y, run_sweep, save_figure

SIZE = 257
M = "0,30"


def main():
    out = out_dir()
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharey=True)
    rows = []
    for ax, name in zip(axes, ("disc", "bowl", "clipped_bowl")):
        exr = os.path.join(out, "fig5_%s.exr" % name)
        run_sweep("psf", "--bokeh", name, "--A", 100, "--w", 1, "--T", 1, "--s", 0, "--m", M, "--size", SIZE, "-o", exr)
        img = read_exr_y(exr)
        c = SIZE // 2
        x = np.arange(SIZE) - c
        vertical, horizontal = img[:, c], img[c, :]
        ax.semilogy(x, np.maximum(vertical, 1e-9), color="tab:red", label="vertical (along motion)")
        ax.semilogy(x, np.maximum(horizontal, 1e-9), color="tab:green", ls="--", label="horizontal")
        ax.set_title(name)
        ax.set_xlabel("offset from the centre (px)")
        ax.set_ylim(1e-6, 1)
        ax.legend(fontsize=8)
        rows += [(name, int(a), float(v), float(h)) for a, v, h in zip(x, vertical, horizontal)]
        os.remove(exr)
    axes[0].set_ylabel("PSF (unit sum)")
    fig.suptitle("Fig. 5: PSF profiles of a vertically moving point (m = (0, 30) px/s, s = 0, A = 100, T = 1)")
    save_figure(fig, out, "fig5_psf_profiles", ["bokeh", "offset_px", "vertical", "horizontal"], rows)


if __name__ == "__main__":
    main()
