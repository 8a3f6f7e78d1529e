#!/usr/bin/python3
"""Test-only stand-in for `sweep psf` (another engineer's command), with the same CLI:

    standin_psf.py psf --bokeh disc|bowl|clipped_bowl[:ALPHA] --A 100 --w 1 --T 1 --s 0.5 --m 50,0
                       --size 257 [--supersample K] -o psf.exr

It exists only so that scripts/fig7 can be developed and exercised before the real generator is
merged (scripts/fig7 --psf-tool 'tests/post/tools/standin_psf.py'); nothing in the product uses it.
The focus-sweep PSF phi_{s,m}(x) = (1/T) int psi_{A|wt - s|}(x - m t) dt is integrated by
quadrature: midpoint times, and for each time a deterministic set of lens points (golden-angle
spiral, radii from the bokeh's radial CDF), splatted bilinearly into pixels with the origin at
(size/2, size/2). Unit sum, single channel "Y" float EXR (PFM written here, converted by oiiotool).
Bilinear splatting is a triangle filter rather than an exact pixel-area integral: good enough to
show the trends of Fig. 7, not to test a PSF generator against.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np


def radial_inverse_cdf(bokeh, alpha, xi):
    """Radius in the unit disc (R = 1) at radial-CDF value xi for the bokeh's transmittance."""
    if bokeh == "disc":
        return np.sqrt(xi)
    if bokeh == "bowl":  # density ~ 1/sqrt(1 - r^2): CDF 1 - sqrt(1 - r^2)
        return np.sqrt(xi * (2 - xi))
    # clipped bowl: tau(r) = min(alpha / (2 sqrt(1 - r^2)), 1), bowl part inside r_c
    rc = np.sqrt(1 - alpha * alpha / 4)
    inner = alpha * np.pi * (1 - np.sqrt(1 - rc * rc))  # = alpha pi (1 - alpha/2)
    total = inner + np.pi * (1 - rc * rc)  # = pi (alpha - alpha^2/4) = pi eta
    v = xi * total
    r_in = np.sqrt(np.clip(1 - (1 - v / (alpha * np.pi)) ** 2, 0, 1))
    r_out = np.sqrt(np.clip(rc * rc + (v - inner) / np.pi, 0, 1))
    return np.where(v <= inner, r_in, r_out)


def focus_sweep_psf(bokeh, alpha, A, w, T, s, m, size, nt=256, nu=4096):
    t = (np.arange(nt) + 0.5) / nt * T - T / 2
    j = np.arange(nu)
    r = radial_inverse_cdf(bokeh, alpha, (j + 0.5) / nu)
    theta = j * np.pi * (3 - np.sqrt(5))  # golden angle
    ux, uy = r * np.cos(theta), r * np.sin(theta)
    radius = 0.5 * A * np.abs(w * t - s)  # bokeh radius at each time
    c = size // 2
    x = (c + m[0] * t)[:, None] + radius[:, None] * ux[None, :]
    y = (c + m[1] * t)[:, None] + radius[:, None] * uy[None, :]
    x, y = x.ravel(), y.ravel()
    x0, y0 = np.floor(x).astype(np.int64), np.floor(y).astype(np.int64)
    fx, fy = x - x0, y - y0
    img = np.zeros(size * size)
    for dx, dy, wgt in ((0, 0, (1 - fx) * (1 - fy)), (1, 0, fx * (1 - fy)), (0, 1, (1 - fx) * fy), (1, 1, fx * fy)):
        xi, yi = x0 + dx, y0 + dy
        ok = (xi >= 0) & (xi < size) & (yi >= 0) & (yi < size)
        img += np.bincount(yi[ok] * size + xi[ok], weights=wgt[ok], minlength=size * size)
    img = img.reshape(size, size)
    return img / img.sum()


def write_pfm(path, a):
    a = np.asarray(a, dtype="<f4")
    with open(path, "wb") as f:
        f.write(b"Pf\n%d %d\n-1.0\n" % (a.shape[1], a.shape[0]))
        f.write(np.flipud(a).tobytes())  # PFM rows run bottom to top


def main():
    if len(sys.argv) < 2 or sys.argv[1] != "psf":
        sys.exit("usage: standin_psf.py psf --bokeh B --A A --w W --T T --s S --m MX,MY --size N -o OUT.exr")
    p = argparse.ArgumentParser(prog="standin_psf.py psf")
    p.add_argument("--bokeh", required=True)
    p.add_argument("--A", type=float, default=100)
    p.add_argument("--w", type=float, default=1)
    p.add_argument("--T", type=float, default=1)
    p.add_argument("--s", type=float, default=0)
    p.add_argument("--m", default="0,0")
    p.add_argument("--size", type=int, default=257)
    p.add_argument("--supersample", type=int, default=1)
    p.add_argument("-o", "--output", required=True)
    a = p.parse_args(sys.argv[2:])
    name, _, alpha = a.bokeh.partition(":")
    if name not in ("disc", "bowl", "clipped_bowl"):
        sys.exit(f"--bokeh: unknown bokeh {name!r}")
    m = [float(v) for v in a.m.split(",")]
    psf = focus_sweep_psf(name, float(alpha or 0.5), a.A, a.w, a.T, a.s, m, a.size)
    with tempfile.TemporaryDirectory() as d:
        pfm = os.path.join(d, "psf.pfm")
        write_pfm(pfm, psf)
        subprocess.run(["oiiotool", pfm, "--chnames", "Y", "-d", "float", "-o", a.output], check=True)


if __name__ == "__main__":
    main()
