"""Helpers shared by the figure scripts: locating the sweep binary, running it, reading EXRs.

Debian's numpy/matplotlib import only under /usr/bin/python3. EXRs are read by converting them to
FITS with oiiotool (openimageio-tools, already a build dependency): a trivial float format.
"""
import os
import subprocess
import sys
import tempfile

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


def read_fits(path):
    """Single-image FITS as OIIO writes it: 80-byte header cards, big-endian float32 data at the end
    of the file (OIIO does not pad its header to the standard 2880-byte blocks, so the data offset
    is taken from the end)."""
    with open(path, "rb") as f:
        raw = f.read()
    cards, pos = {}, 0
    while True:
        block = raw[pos:pos + 2880].decode("ascii")
        pos += 2880
        done = False
        for i in range(0, 2880, 80):
            card = block[i:i + 80]
            key = card[:8].strip()
            if key == "END":
                done = True
                break
            if card[8:10] == "= ":
                cards[key] = card[10:].split("/")[0].strip()
        if done:
            break
    w, h, bitpix = int(cards["NAXIS1"]), int(cards["NAXIS2"]), int(cards["BITPIX"])
    assert bitpix == -32, "expected float32 FITS"
    data = np.frombuffer(raw, dtype=">f4", count=w * h, offset=len(raw) - 4 * w * h).reshape(h, w)
    return data.astype(np.float64)


def read_exr_y(path):
    """The Y channel of an EXR as a (rows, columns) array, top row first."""
    with tempfile.TemporaryDirectory() as d:
        fits = os.path.join(d, "y.fits")
        subprocess.run(["oiiotool", path, "--ch", "Y", "-d", "float", "-o", fits], check=True)
        img = read_fits(fits)
    return img if FITS_TOP_ROW_FIRST else np.flipud(img)


# OIIO's FITS writer stores rows bottom-up, as FITS convention has it (checked against a PSF whose
# sharp end lies below the centre).
FITS_TOP_ROW_FIRST = False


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
