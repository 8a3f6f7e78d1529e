"""Helpers shared by the figure scripts: locating the sweep binary and the `sweep` Python module,
running the CLI, reading EXRs (through the module), figure style.

Debian's numpy/matplotlib import only under /usr/bin/python3, which the module is built for.
"""
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def sweep_binary():
    return os.environ.get("SWEEP", os.path.join(ROOT, "build", "sweep"))


def run_sweep(*args, capture=False):
    cmd = [sweep_binary()] + [str(a) for a in args]
    r = subprocess.run(cmd, check=False, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("command failed (%d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr))
    return r.stdout if capture else None


def sweep_module():
    """The compiled module `import sweep` (python/module.cpp), found as the CLI is: in $SWEEP_PYTHON (a
    folder), beside $SWEEP's binary (build/python), in <repo>/build/python, in an install tree's
    lib/python3.X/dist-packages (this script run from share/sweep/scripts), or on sys.path."""
    if "sweep" in sys.modules:
        return sys.modules["sweep"]
    here_install = os.path.join(ROOT, os.pardir, os.pardir, "lib",
                                "python%d.%d" % sys.version_info[:2], "dist-packages")
    candidates = [os.environ.get("SWEEP_PYTHON"), os.path.join(os.path.dirname(sweep_binary()), "python"),
                  os.path.join(ROOT, "build", "python"), os.path.normpath(here_install)]
    for d in candidates:
        if d and os.path.isdir(d) and d not in sys.path:
            sys.path.insert(0, d)
            break
    try:
        import sweep
    except ImportError as e:
        sys.exit("the Python module `sweep` is not built or not found (%s); build it with scripts/setup "
                 "(needs pybind11-dev) or set SWEEP_PYTHON to the folder that holds it" % e)
    return sweep


def read_exr_y(path):
    """The Y channel of an EXR as a (rows, columns) float64 array, top row first."""
    img = sweep_module().read_exr(path)
    return np.asarray(img[:, :, img.channels.index("Y")], dtype=np.float64)


def out_dir(default=os.path.join("out", "figures")):  # out/ is git-ignored
    d = os.environ.get("OUT", os.path.join(ROOT, default))
    os.makedirs(d, exist_ok=True)
    return d


# Colours shared by the figures, as the paper's: disc red, bowl blue, clipped bowl green.
COLOURS = {"disc": "tab:red", "bowl": "tab:blue", "clipped_bowl": "tab:green"}
LABELS = {"disc": "disc", "bowl": "bowl", "clipped_bowl": "clipped bowl (α = ½)"}
DPI = 110


def figure_style():
    """Font sizes that stay legible at the PNGs' size (DPI 110): 10 pt text, 9 pt legends and ticks."""
    import matplotlib

    matplotlib.rcParams.update({"font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10,
                                "figure.titlesize": 12, "legend.fontsize": 9, "xtick.labelsize": 9,
                                "ytick.labelsize": 9, "legend.framealpha": 0.9})


def save_figure(fig, out, name, header, rows):
    """Writes OUT/NAME.png and OUT/NAME.csv (the plotted numbers, with `header`). Figures made with
    layout="constrained" keep it; others are tight-laid out."""
    import csv

    if fig.get_layout_engine() is None:
        fig.tight_layout()
    fig.savefig(os.path.join(out, name + ".png"), dpi=DPI)
    with open(os.path.join(out, name + ".csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
