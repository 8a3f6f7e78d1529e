#!/usr/bin/python3
"""Compare Sweep's render of an imported pbrt-v4 scene with pbrt-v4's own render (issue #14).

  scripts/pbrt_compare.py SWEEP_A.exr SWEEP_B.exr PBRT.exr [--ratio R] [--block 8] [--light 3]

SWEEP_A is Sweep's render at pbrt's settings (1024 spp); SWEEP_B a second render with another seed
(`--seed 1`) and R = spp(A)/spp(B) (e.g. 4 for 256 spp): their per-pixel difference measures
Sweep's Monte Carlo noise without a model, block by block (var(A − B) = σ_A²(1 + R)). pbrt's render
is taken to have the same noise per block as A (same spp, same estimator; pbrt's README in
pbrt-v4's renders have ~1 % per pixel on the walls at 1024 spp).

Prints the mean RGB of A and of pbrt's render and their relative difference, then for 8×8-pixel
blocks the z-score of each block mean, (A − pbrt) / σ with σ² = 2 σ_A,block². Blocks within one block of a pixel brighter than
--light (the emitter, seen directly: pbrt's Gaussian filter differs from Sweep's there, see
docs/pbrt-import.md) are left out. Exit status 0 when the means agree within 0.25 % per channel
and at most 1 % of the kept blocks have |z| > 3.5 (expected ≈ 0.05 % for Gaussian noise).

The same statistics are printed a second time with Sweep's image divided, per channel, by the ratio
of the two renderers' emitters as seen directly (the light's interior pixels, 2 px in from its
edge): what is left once the RGB-to-spectrum upsampling of the light (issue #16) is divided out.
"""
import argparse
import sys

import numpy as np
import OpenImageIO as oiio


def load(path):
    buf = oiio.ImageBuf(path)
    if buf.has_error:
        sys.exit(f"{path}: {buf.geterror()}")
    return buf.get_pixels(oiio.FLOAT)[:, :, :3].astype(np.float64)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("sweep_a")
    ap.add_argument("sweep_b")
    ap.add_argument("pbrt")
    ap.add_argument("--ratio", type=float, default=1.0)
    ap.add_argument("--block", type=int, default=8)
    ap.add_argument("--light", type=float, default=3.0)
    o = ap.parse_args()
    a, b, p = load(o.sweep_a), load(o.sweep_b), load(o.pbrt)
    if a.shape != p.shape or b.shape != p.shape:
        sys.exit(f"resolutions differ: {a.shape} {b.shape} {p.shape}")
    s = a
    ms, mp = s.mean((0, 1)), p.mean((0, 1))
    rel = ms / mp - 1
    print("mean RGB  sweep %.5f %.5f %.5f" % tuple(ms))
    print("mean RGB  pbrt  %.5f %.5f %.5f" % tuple(mp))
    print("relative difference %+.3f %% %+.3f %% %+.3f %%" % tuple(100 * rel))
    light = p.sum(axis=2) > 3 * o.light
    inner = light.copy()
    for dy in range(-2, 3):
        for dx in range(-2, 3):
            inner &= np.roll(np.roll(light, dy, 0), dx, 1)
    emitter = s[inner].mean(axis=0) / p[inner].mean(axis=0)
    print("emitter seen directly (%d px): sweep %.4f %.4f %.4f, pbrt %.4f %.4f %.4f, ratio %+.3f %% %+.3f %% %+.3f %%"
          % ((inner.sum(),) + tuple(s[inner].mean(axis=0)) + tuple(p[inner].mean(axis=0)) + tuple(100 * (emitter - 1))))
    ok = blocks_check(s, a, b, p, o, rel, "as rendered")
    rel_c = ms / emitter / mp - 1
    print("divided by the emitter ratio: relative difference %+.3f %% %+.3f %% %+.3f %%" % tuple(100 * rel_c))
    blocks_check(s / emitter, a / emitter, b / emitter, p, o, rel_c, "divided by the emitter ratio")
    print("PASS" if ok else "FAIL")
    return 0 if ok else 1


def blocks_check(s, a, b, p, o, rel, label):
    k = o.block
    h, w = p.shape[0] // k, p.shape[1] // k

    def blocks(x):
        return x[: h * k, : w * k].reshape(h, k, w, k, 3)

    bs, bp = blocks(s).mean((1, 3)), blocks(p).mean((1, 3))
    d = blocks(a - b)
    # A's block-mean variance: var(A − B) per pixel is σ_A²(1 + R), the block mean has 1/k² of it.
    var_block = d.var(axis=(1, 3)) / (1 + o.ratio) / (k * k)
    sigma = np.sqrt(2 * var_block)
    z = (bs - bp) / np.maximum(sigma, 1e-12)
    bright = blocks(p).max(axis=(1, 3, 4)) > o.light
    near = bright.copy()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            near |= np.roll(np.roll(bright, dy, 0), dx, 1)
    keep = ~near
    zk = z[keep]
    frac = (np.abs(zk) > 3.5).mean(axis=0)
    print(f"  {label}: {k}x{k} blocks, {keep.sum()} of {keep.size} kept (left out: next to the light)")
    print("  block z-scores: rms %.2f %.2f %.2f, |z| > 3.5 in %.2f %% %.2f %% %.2f %% of blocks"
          % (tuple(np.sqrt((zk ** 2).mean(axis=0))) + tuple(100 * frac)))
    print("  block noise σ (relative to the block mean, median): %.3f %%" % (100 * np.median(sigma[keep] / np.maximum(bp[keep], 1e-9))))
    return bool(np.all(np.abs(rel) <= 0.0025)) and bool(np.all(frac <= 0.01))


if __name__ == "__main__":
    sys.exit(main())
