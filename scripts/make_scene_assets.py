#!/usr/bin/python3
"""Generate the assets of the bundled test scenes scenes/fish/ and scenes/chart/.

    scripts/make_scene_assets.py [--seed N] [--out SCENES_DIR]

Everything is procedural and deterministic: numpy's default_rng, seeded from --seed (default
20240610) through one SeedSequence child per asset, and a small PNG writer of our own (8-bit, no
ancillary chunks: no time stamp, gamma or text), so two runs write byte-identical files.

All textures hold *linear* values in [0, 1]: the scenes read them with `"encoding": "linear"` on
`unlit` materials, so the linear EXR a render writes shows exactly the texture values (the sRGB
PNG preview looks brighter than the texture files do in an image viewer).

The camera is the paper's (scenes/point_source.json): f = 50 mm, focus swept from 1 m to 0.5 m,
sweep centre D_c = 1.5 diopters, compensated magnification with v_ref = 1/(1/f - D_c) = 1/18.5 m,
10 um pixels. An object at depth z therefore images at v_ref/z/1e-5 px per metre, whatever the
time, and slope s puts it at z = 1/(1.5 + s).

scenes/fish/ (the paper's Fig. 10 scene: fish swimming in front of an ocean floor)
  floor.png        800 x 800 RGB: sand with ripples and grain, pebbles, weed strands. At its depth
                   (s = -0.45, z = 0.952 m) one texel images to one film pixel, so the 800 texel quad
                   covers the 512 px film with 144 px to spare on every side (the bowl's blur at
                   that depth reaches ~50 px). Detail at 1-10 px (grain, ripples of 13 px
                   wavelength, caustic lines, pebbles of 2-11 px radius, weed strands 2-6 px wide),
                   linear mean ~0.33, values softly limited to [0.04, 0.92] (no clipped areas).
  <name>.png       256 x 128 RGB, one per fish: yellow with dark stripes, blue/silver with spots,
                   orange/red with white bands. uv (0,0) is the image's bottom-left corner.
  <name>.obj       the fish outline (a lens-shaped body with a forked tail fin and a dorsal fin),
                   ear-clip triangulated, in the z = 0 plane, normals +z (towards the camera), uvs
                   spanning the outline's bounding box, centred on the object-space origin (what
                   `placement` positions) and written at the world size that images to FISH[...]
                   ["px"] pixels wide at the fish's depth (FISH[...]["s"]): keep fish.json's
                   placement.s equal to the table below, or the fish will image at another size.
scenes/chart/
  chart.png        768 x 768 greyscale (values in [0.05, 0.95]): slanted edges (5 degrees), bar
                   groups of periods 2-16 px in both orientations, a line-pair wedge, a Siemens
                   star, a noise patch; at s = 0 one texel is one film pixel, and the film sees the
                   central 512 x 512, which is also the crop scripts/fig7 takes of it.
"""
import argparse
import os
import struct
import sys
import zlib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

D_C = 1.5            # sweep centre, diopters
V_REF = 1 / 18.5     # m, sensor distance of the sweep centre for f = 50 mm
PIXEL = 1e-5         # m


def z_of_s(s):
    return 1 / (D_C + s)


def metres_per_px(s):
    """World size of one film pixel at the depth of slope s."""
    return z_of_s(s) * PIXEL / V_REF


# The fish of scenes/fish/fish.json: depth slope, image size and facing (+1: head to the right).
FISH = {
    "yellow_fish": {"s": -0.2, "px": 170, "facing": +1},
    "blue_fish": {"s": 0.1, "px": 140, "facing": -1},
    "red_fish": {"s": 0.4, "px": 150, "facing": +1},
}
FISH_TEX = (256, 128)  # w, h; the outline's bounding box has the same 2:1 aspect
FLOOR_S, FLOOR_TEX = -0.45, 800
CHART_TEX = 768


# --------------------------------------------------------------------------------------- PNG ---

def write_png(path, img):
    """8-bit greyscale (H x W) or RGB (H x W x 3) array in [0, 1] -> PNG, deterministic bytes.
    Rows are filtered (None/Sub/Up/Paeth, the one with the least sum of |residual|)."""
    a = np.clip(np.rint(np.asarray(img, np.float64) * 255), 0, 255).astype(np.uint8)
    grey = a.ndim == 2
    if grey:
        a = a[:, :, None]
    h, w, c = a.shape
    x = a.reshape(h, w * c).astype(np.int16)
    left = np.zeros_like(x); left[:, c:] = x[:, :-c]
    up = np.zeros_like(x); up[1:] = x[:-1]
    ul = np.zeros_like(x); ul[1:, c:] = x[:-1, :-c]
    p = left + up - ul
    pa, pb, pc = np.abs(p - left), np.abs(p - up), np.abs(p - ul)
    paeth = np.where((pa <= pb) & (pa <= pc), left, np.where(pb <= pc, up, ul))
    cands = [x, x - left, x - up, x - paeth]
    res = [(r % 256).astype(np.uint8) for r in cands]
    cost = np.stack([np.minimum(r, 256 - r.astype(np.int16)).sum(axis=1) for r in res])
    best = cost.argmin(axis=0)
    raw = bytearray()
    for i in range(h):
        raw.append((0, 1, 2, 4)[best[i]])  # PNG filter types None, Sub, Up, Paeth
        raw += res[best[i]][i].tobytes()

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", w, h, 8, 0 if grey else 2, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(bytes(raw), 9))
                + chunk(b"IEND", b""))


# ----------------------------------------------------------------------------------- helpers ---

def smooth_noise(rng, shape, cell):
    """Value noise: uniform random values on a grid of `cell` texels, bicubically (smoothstep)
    interpolated, periodic; mean ~0, range ~[-1, 1]."""
    h, w = shape
    gh, gw = int(np.ceil(h / cell)) + 1, int(np.ceil(w / cell)) + 1
    g = rng.uniform(-1, 1, (gh, gw))
    y = np.arange(h)[:, None] / cell
    x = np.arange(w)[None, :] / cell
    y0, x0 = np.floor(y).astype(int), np.floor(x).astype(int)
    fy, fx = y - y0, x - x0
    fy, fx = fy * fy * (3 - 2 * fy), fx * fx * (3 - 2 * fx)
    y1, x1 = (y0 + 1) % gh, (x0 + 1) % gw
    return ((g[y0, x0] * (1 - fx) + g[y0, x1] * fx) * (1 - fy) + (g[y1, x0] * (1 - fx) + g[y1, x1] * fx) * fy)


def fractal_noise(rng, shape, cells, weights):
    out = np.zeros(shape)
    for c, wgt in zip(cells, weights):
        out += wgt * smooth_noise(rng, shape, c)
    return out


def blur3(a):
    """Separable [1 2 1]/4 blur (edge-replicated), over the first two axes."""
    p = np.pad(a, [(1, 1), (1, 1)] + [(0, 0)] * (a.ndim - 2), mode="edge")
    a = (p[:-2] + 2 * p[1:-1] + p[2:]) / 4
    return (a[:, :-2] + 2 * a[:, 1:-1] + a[:, 2:]) / 4


def composite(img, cov, colour, x0, y0):
    """Blend `colour` (an RGB triple or an H x W x 3 array) over img[y0:, x0:] with coverage cov."""
    h, w = cov.shape
    H, W = img.shape[:2]
    ya, xa = max(0, -y0), max(0, -x0)
    yb, xb = min(h, H - y0), min(w, W - x0)
    if ya >= yb or xa >= xb:
        return
    c = cov[ya:yb, xa:xb, None]
    col = colour if np.ndim(colour) == 1 else colour[ya:yb, xa:xb]
    region = img[y0 + ya:y0 + yb, x0 + xa:x0 + xb]
    region[...] = region * (1 - c) + np.asarray(col) * c


def seg_distance(px, py, pts):
    """Distance of points (px, py) to the polyline pts (N x 2), and the index t in [0, N-1] of the
    closest point along it."""
    best = np.full(px.shape, np.inf)
    best_t = np.zeros(px.shape)
    for i in range(len(pts) - 1):
        ax, ay = pts[i]
        bx, by = pts[i + 1]
        dx, dy = bx - ax, by - ay
        L2 = dx * dx + dy * dy + 1e-12
        t = np.clip(((px - ax) * dx + (py - ay) * dy) / L2, 0, 1)
        d = np.hypot(px - ax - t * dx, py - ay - t * dy)
        m = d < best
        best = np.where(m, d, best)
        best_t = np.where(m, i + t, best_t)
    return best, best_t


# ------------------------------------------------------------------------------------- floor ---

def make_floor(rng, n):
    y, x = np.mgrid[0:n, 0:n].astype(np.float64)
    # Sand: a base colour varying in large patches, ripples with wandering crests, grain.
    patches = fractal_noise(rng, (n, n), [160, 70, 30], [0.6, 0.3, 0.15])
    warp = fractal_noise(rng, (n, n), [120, 50], [1.0, 0.4])
    theta = np.deg2rad(20)
    wavelength = 13.0
    phase = 2 * np.pi * (x * np.cos(theta) + y * np.sin(theta)) / wavelength + 5.0 * warp
    saw = (phase / (2 * np.pi)) % 1.0
    ripple = np.where(saw < 0.7, saw / 0.7, (1 - saw) / 0.3)  # asymmetric: gentle stoss, steep lee
    ripple = ripple ** 1.5 - 0.45
    ripple_strength = 0.10 * (0.6 + 0.4 * np.clip(smooth_noise(rng, (n, n), 90) + 0.5, 0, 1))
    grain = blur3(rng.normal(0, 1, (n, n))) * 0.05 + rng.normal(0, 1, (n, n)) * 0.02
    # Caustics: a net of thin bright lines where two warped noise fields cross zero.
    c1 = fractal_noise(rng, (n, n), [48, 20], [1.0, 0.35])
    c2 = fractal_noise(rng, (n, n), [40, 17], [1.0, 0.35])
    caustic = np.exp(-(c1 / 0.045) ** 2) + np.exp(-(c2 / 0.045) ** 2)
    lum = 0.40 + 0.07 * patches + ripple_strength * ripple + grain + 0.07 * caustic
    sand = np.array([1.0, 0.90, 0.66])
    tint = fractal_noise(rng, (n, n), [200], [1.0])[..., None] * np.array([-0.03, 0.01, 0.04])
    img = lum[..., None] * sand + tint * lum[..., None]

    # Shell fragments and dark specks (1-3 px).
    for _ in range(1400):
        cx, cy = rng.uniform(0, n, 2)
        r = rng.uniform(0.7, 1.8)
        bright = rng.random() < 0.5
        draw_ellipse(img, cx, cy, r, r * rng.uniform(0.6, 1.0), rng.uniform(0, np.pi),
                     np.array([0.78, 0.74, 0.66]) * rng.uniform(0.8, 1.0) if bright
                     else np.array([0.10, 0.09, 0.08]) * rng.uniform(0.8, 1.5), shade=False)

    # Pebbles: shaded ellipses, 2-11 texels in radius, grey to brown, some speckled.
    for _ in range(1000):
        cx, cy = rng.uniform(-10, n + 10, 2)
        r = np.exp(rng.uniform(np.log(2.0), np.log(11.0)))
        base = rng.choice([np.array([0.30, 0.29, 0.27]), np.array([0.45, 0.38, 0.30]),
                           np.array([0.18, 0.18, 0.19]), np.array([0.55, 0.52, 0.47]),
                           np.array([0.38, 0.24, 0.16])])
        base = base * rng.uniform(0.75, 1.2)
        draw_ellipse(img, cx, cy, r, r * rng.uniform(0.55, 0.95), rng.uniform(0, np.pi), base,
                     shade=True, speckle=rng if rng.random() < 0.4 else None)

    # Weed strands: tapering curved ribbons, dark to mid green, a lighter midrib.
    for _ in range(100):
        draw_weed(img, rng, n)
    # Keep every value off the ends with a soft knee (no flat clipped areas): [0.04, 0.92].
    return soft_limit(img, 0.04, 0.92, 0.04)


def soft_limit(x, lo, hi, k):
    """Identity on [lo + k, hi - k], smoothly (C1) compressed into [lo, hi] beyond."""
    a, b = lo + k, hi - k
    x = np.where(x < a, a - k * (1 - np.exp((x - a) / k)), x)
    return np.where(x > b, b + k * (1 - np.exp(-(x - b) / k)), x)


def draw_ellipse(img, cx, cy, a, b, ang, colour, shade, speckle=None):
    x0, y0 = int(np.floor(cx - a - 3)), int(np.floor(cy - a - 3))
    size = int(2 * a + 7)
    yy, xx = np.mgrid[0:size, 0:size].astype(np.float64)
    ss = 3  # supersampling for a smooth outline
    cov = np.zeros((size, size))
    inside_r = np.zeros((size, size))
    for sy in range(ss):
        for sx in range(ss):
            px = x0 + xx + (sx + 0.5) / ss - cx
            py = y0 + yy + (sy + 0.5) / ss - cy
            u = (px * np.cos(ang) + py * np.sin(ang)) / a
            v = (-px * np.sin(ang) + py * np.cos(ang)) / b
            r = np.hypot(u, v)
            cov += (r < 1)
            inside_r += np.minimum(r, 1)
    cov /= ss * ss
    inside_r /= ss * ss
    if shade:
        # Light from the top-left: a bright cap, a dark rim at the bottom right.
        px = (x0 + xx + 0.5 - cx) / a
        py = (y0 + yy + 0.5 - cy) / a
        lit = 1.0 + 0.35 * np.clip(-(px + py) * 0.7, -1, 1) - 0.25 * inside_r ** 4
        col = colour[None, None, :] * lit[..., None]
        if speckle is not None:
            col = col * (1 + 0.25 * speckle.normal(0, 1, (size, size)))[..., None]
        composite(img, cov, np.clip(col, 0.02, 0.95), x0, y0)
    else:
        composite(img, cov, colour, x0, y0)


def draw_weed(img, rng, n):
    length = rng.uniform(40, 170)
    steps = int(length / 4) + 2
    x, y = rng.uniform(0, n, 2)
    ang = rng.uniform(0, 2 * np.pi)
    curv = rng.uniform(-0.04, 0.04)
    pts = [(x, y)]
    for _ in range(steps):
        ang += curv * 4 + rng.normal(0, 0.08)
        x += 4 * np.cos(ang)
        y += 4 * np.sin(ang)
        pts.append((x, y))
    pts = np.array(pts)
    w0 = rng.uniform(1.2, 3.2)  # half-width at the base
    x0, y0 = int(pts[:, 0].min() - w0 - 3), int(pts[:, 1].min() - w0 - 3)
    x1, y1 = int(pts[:, 0].max() + w0 + 3), int(pts[:, 1].max() + w0 + 3)
    yy, xx = np.mgrid[y0:y1, x0:x1].astype(np.float64) + 0.5
    d, t = seg_distance(xx, yy, pts)
    frac = t / (len(pts) - 1)
    half = w0 * (1 - 0.75 * frac) * (1 + 0.25 * np.sin(frac * 23 + rng.uniform(0, 6)))
    cov = np.clip(half - d + 0.5, 0, 1)
    green = np.array([0.07, 0.16, 0.05]) * rng.uniform(0.7, 1.6) + np.array([0.03, 0.0, 0.0]) * rng.random()
    rib = np.clip(1 - d / np.maximum(half * 0.35, 0.3), 0, 1)
    col = green[None, None, :] * (1 + 1.3 * rib[..., None]) * (0.8 + 0.4 * frac[..., None])
    composite(img, cov, col, x0, y0)
    # Leaflets: short side strands.
    for _ in range(int(length / 30)):
        k = rng.integers(1, len(pts) - 1)
        a2 = np.arctan2(*(pts[k + 1] - pts[k - 1])[::-1]) + rng.choice([-1, 1]) * rng.uniform(0.5, 1.1)
        L = rng.uniform(8, 20)
        lp = np.array([pts[k], pts[k] + L / 2 * np.array([np.cos(a2), np.sin(a2)]),
                       pts[k] + L * np.array([np.cos(a2 + 0.2), np.sin(a2 + 0.2)])])
        lx0, ly0 = int(lp[:, 0].min() - 4), int(lp[:, 1].min() - 4)
        lx1, ly1 = int(lp[:, 0].max() + 4), int(lp[:, 1].max() + 4)
        yy, xx = np.mgrid[ly0:ly1, lx0:lx1].astype(np.float64) + 0.5
        d, t = seg_distance(xx, yy, lp)
        hw = 1.4 * np.sin(np.pi * np.clip(t / 2, 0, 1)) + 0.3
        composite(img, np.clip(hw - d + 0.5, 0, 1), green * 1.4, lx0, ly0)


# -------------------------------------------------------------------------------------- fish ---

def fish_outline(body_h, tail_h, ped_x, ped_h, notch, dorsal, belly=0.85, n=48):
    """Canonical outline, head to the right, normalised to the box [0,1] x [0,1] (which maps to a
    2:1 world box). Returns a counter-clockwise polygon (N x 2) and the body's top/bottom curves."""
    t = np.linspace(0, 1, n)
    X = ped_x + (1 - ped_x) * t
    hb = body_h * np.sin(np.pi * t ** 0.8) ** 0.6
    bump = dorsal[0] * np.clip(np.sin(np.pi * (t - dorsal[1]) / (dorsal[2] - dorsal[1])), 0, None) ** 0.7
    bump[(t < dorsal[1]) | (t > dorsal[2])] = 0
    top = 0.5 + hb + ped_h * (1 - t) ** 3 + bump
    bot = 0.5 - belly * hb - ped_h * (1 - t) ** 3
    top[-1] = bot[-1] = 0.5 + 0.02 * body_h  # the snout
    upper = np.stack([X, top], 1)
    lower = np.stack([X, bot], 1)[::-1]
    # Tail: peduncle bottom -> lower tip -> notch -> upper tip -> peduncle top.
    tt = np.linspace(0, 1, 10)[1:-1]
    lo_tip, up_tip = np.array([0.0, 0.5 - tail_h]), np.array([0.0, 0.5 + tail_h])
    p_lo, p_up = lower[-1], upper[0]
    bow = 0.04
    seg1 = [p_lo + (lo_tip - p_lo) * s + np.array([0, -bow * np.sin(np.pi * s)]) for s in tt]
    nt = np.array([notch, 0.5])
    seg2 = [lo_tip + (nt - lo_tip) * s + np.array([0.02 * np.sin(np.pi * s), 0]) for s in tt]
    seg3 = [nt + (up_tip - nt) * s + np.array([0.02 * np.sin(np.pi * s), 0]) for s in tt]
    seg4 = [up_tip + (p_up - up_tip) * s + np.array([0, bow * np.sin(np.pi * s)]) for s in tt]
    poly = np.concatenate([upper, lower[1:], seg1, [lo_tip], seg2, [nt], seg3, [up_tip], seg4])
    keep = np.hypot(*(poly - np.roll(poly, 1, axis=0)).T) > 1e-9
    poly = poly[keep]
    lo, hi = poly.min(0), poly.max(0)
    scale = lambda p: (p - lo) / (hi - lo)
    poly = scale(poly)
    if signed_area(poly) < 0:
        poly = poly[::-1]
    return poly, scale(upper), scale(lower[::-1])


def signed_area(p):
    x, y = p[:, 0], p[:, 1]
    return 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)


def ear_clip(poly):
    """Triangulate a simple counter-clockwise polygon; returns index triples (CCW)."""
    idx = list(range(len(poly)))
    tris = []

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    guard = 0
    while len(idx) > 3:
        guard += 1
        if guard > 100000:
            raise RuntimeError("ear clipping failed: polygon not simple")
        m = len(idx)
        # Pick the best ear (largest minimum angle proxy) for better-shaped triangles.
        best, best_q = None, -1
        for k in range(m):
            i0, i1, i2 = idx[k - 1], idx[k], idx[(k + 1) % m]
            a, b, c = poly[i0], poly[i1], poly[i2]
            if cross(a, b, c) <= 1e-12:
                continue
            ok = True
            for j in idx:
                if j in (i0, i1, i2):
                    continue
                p = poly[j]
                if cross(a, b, p) >= 0 and cross(b, c, p) >= 0 and cross(c, a, p) >= 0:
                    ok = False
                    break
            if not ok:
                continue
            la, lb, lc = np.linalg.norm(b - c), np.linalg.norm(c - a), np.linalg.norm(a - b)
            q = cross(a, b, c) / (la * la + lb * lb + lc * lc)
            if q > best_q:
                best, best_q = k, q
        if best is None:
            raise RuntimeError("ear clipping failed: no ear")
        k = best
        tris.append((idx[k - 1], idx[k], idx[(k + 1) % m]))
        del idx[k]
    tris.append(tuple(idx))
    return tris


def write_fish_obj(path, name, poly, width_m, facing):
    """The outline in the z = 0 plane, width_m wide and width_m/2 high, centred on the origin."""
    h_m = width_m / 2
    X = poly[:, 0] if facing > 0 else 1 - poly[:, 0]
    pos = np.stack([(X - 0.5) * width_m, (poly[:, 1] - 0.5) * h_m], 1)
    tris = ear_clip(poly)
    lines = [f"# {name}: generated by scripts/make_scene_assets.py; {width_m:.6f} m x {h_m:.6f} m, z = 0, "
             "normals +z, uv = the texture's canonical (head-right) coordinates",
             f"o {name}"]
    lines += [f"v {x:.7f} {y:.7f} 0" for x, y in pos]
    lines += [f"vt {u:.6f} {v:.6f}" for u, v in poly]
    lines.append("vn 0 0 1")
    for a, b, c in tris:
        if facing < 0:  # mirrored: keep the triangles counter-clockwise seen from +z
            b, c = c, b
        lines.append(f"f {a + 1}/{a + 1}/1 {b + 1}/{b + 1}/1 {c + 1}/{c + 1}/1")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return len(tris)


def fish_texture(rng, kind, poly, upper, lower, tex=FISH_TEX, ss=2):
    """RGB texture in the canonical frame (head right): u = X, v = Y, with supersampling."""
    W, H = tex
    acc = np.zeros((H, W, 3))
    ped_x = upper[0, 0]
    spots = rng.uniform([0.35, 0.45], [0.9, 0.85], (26, 2))
    spot_r = rng.uniform(0.010, 0.028, 26)
    light_spots = rng.uniform([0.35, 0.25], [0.85, 0.45], (14, 2))
    scale_jit = rng.uniform(0, 2 * np.pi, 2)
    for sy in range(ss):
        for sx in range(ss):
            j = np.arange(W)[None, :] + (sx + 0.5) / ss
            i = np.arange(H)[:, None] + (sy + 0.5) / ss
            X = np.broadcast_to(j / W, (H, W))
            Y = np.broadcast_to(1 - i / H, (H, W))
            # Aspect-correct coordinates (the box is 2:1): x in [0, 2], y in [0, 1].
            x, y = 2 * X, Y
            top = np.interp(X, upper[:, 0], upper[:, 1])
            bot = np.interp(X, lower[:, 0], lower[:, 1])
            rel = np.clip((Y - bot) / np.maximum(top - bot, 1e-3), 0, 1)  # 0 belly .. 1 back
            body = X >= ped_x
            eye_c = np.array([2 * 0.86, np.interp(0.86, upper[:, 0], upper[:, 1]) * 0.45
                              + np.interp(0.86, lower[:, 0], lower[:, 1]) * 0.55])
            de = np.hypot(x - eye_c[0], y - eye_c[1])
            # Scales: a fine rhombic pattern, ~5 texels period.
            sc = np.cos(2 * np.pi * (x + y) * 24 + scale_jit[0]) * np.cos(2 * np.pi * (x - y) * 24 + scale_jit[1])
            scales = 1 + 0.10 * np.where(body, sc, 0)
            # Fin rays on the tail, radiating from the peduncle.
            ang = np.arctan2(y - 0.5, x - 2 * ped_x - 0.04)
            rays = 1 + 0.22 * np.where(~body, np.cos(ang * 26), 0)
            if kind == "yellow":
                back = np.array([0.70, 0.42, 0.02])
                belly = np.array([0.92, 0.82, 0.30])
                col = belly + (back - belly) * rel[..., None] ** 1.5
                # Dark stripes: slanted, slightly curved, narrow, five of them.
                sp = x + 0.15 * (y - 0.5) ** 2 * 4 - 0.08 * y
                st = np.cos(2 * np.pi * (sp - 0.62) / 0.23)
                stripe = np.clip((st - 0.55) * 6, 0, 1) * (X > ped_x + 0.03) * (X < 0.82)
                col = col * (1 - 0.93 * stripe[..., None])
                band = np.clip(1 - np.abs(x - 2 * 0.865) / 0.07, 0, 1) ** 0.4  # eye band
                col = col * (1 - 0.9 * band[..., None])
                fin = np.array([0.85, 0.55, 0.05])
                col = np.where(body[..., None], col, fin * rays[..., None])
                dark_edge = (~body) & (X < 0.06)
                col = np.where(dark_edge[..., None], col * 0.25, col)
            elif kind == "blue":
                back = np.array([0.04, 0.12, 0.42])
                belly = np.array([0.62, 0.68, 0.74])
                k = np.clip((rel - 0.35) / 0.35, 0, 1)[..., None]
                col = belly + (back - belly) * k ** 1.2
                # Silver sheen along the lateral line.
                lat = np.exp(-((rel - 0.55) / 0.05) ** 2)
                col = col + 0.12 * lat[..., None] * np.array([0.9, 0.95, 1.0])
                for (cx, cy), r in zip(spots, spot_r):
                    cy2 = np.interp(cx, lower[:, 0], lower[:, 1]) + cy * (np.interp(cx, upper[:, 0], upper[:, 1]) - np.interp(cx, lower[:, 0], lower[:, 1]))
                    d = np.hypot(x - 2 * cx, y - cy2)
                    col = col * (1 - 0.85 * np.clip((r - d) / 0.006 + 0.5, 0, 1))[..., None]
                for cx, cy in light_spots:
                    cy2 = np.interp(cx, lower[:, 0], lower[:, 1]) + cy * (np.interp(cx, upper[:, 0], upper[:, 1]) - np.interp(cx, lower[:, 0], lower[:, 1]))
                    d = np.hypot(x - 2 * cx, y - cy2)
                    col = col + 0.3 * np.clip((0.012 - d) / 0.005 + 0.5, 0, 1)[..., None]
                fin = np.array([0.10, 0.22, 0.50])
                col = np.where(body[..., None], col, fin * rays[..., None])
                gill = np.abs(x - 2 * 0.76 - 0.05 * (y - 0.5) ** 2 * 8) < 0.012
                col = np.where((gill & body)[..., None], col * 0.45, col)
            else:  # red/orange, clownfish-like white bands with black edges
                base = np.array([0.88, 0.20, 0.02])
                col = base * (0.8 + 0.2 * (1 - rel[..., None]))
                for cx, hw in ((0.80, 0.045), (0.56, 0.060), (0.36, 0.040)):
                    cxx = 2 * cx + 0.05 * np.sin(np.pi * (y - 0.5) * 2)
                    d = np.abs(x - cxx)
                    white = np.clip((hw - d) / 0.006 + 0.5, 0, 1)
                    edge = np.clip((hw + 0.018 - d) / 0.006 + 0.5, 0, 1) - white
                    col = col * (1 - white[..., None]) + np.array([0.86, 0.86, 0.84]) * white[..., None]
                    col = col * (1 - 0.92 * edge[..., None])
                fin = np.array([0.85, 0.25, 0.03])
                col = np.where(body[..., None], col, fin * rays[..., None])
                fin_edge = (~body) & (X < 0.05)
                col = np.where(fin_edge[..., None], np.array([0.04, 0.03, 0.03]), col)
            col = col * scales[..., None]
            # Rim: darken a few texels inside the outline.
            d_out, _ = seg_distance(X * 2, Y, np.concatenate([poly, poly[:1]]) * np.array([2, 1]))
            rim = np.clip(1 - d_out / 0.03, 0, 1)
            col = col * (1 - 0.45 * rim[..., None])
            # The eye, with a highlight.
            col = np.where((de < 0.048)[..., None], np.array([0.85, 0.85, 0.80]), col)
            col = np.where((de < 0.032)[..., None], np.array([0.02, 0.02, 0.03]), col)
            hl = np.hypot(x - eye_c[0] + 0.010, y - eye_c[1] - 0.010) < 0.009
            col = np.where(hl[..., None], np.array([0.90, 0.90, 0.90]), col)
            # Pectoral fin: a translucent lobe behind the gill.
            pc = np.array([2 * 0.70, np.interp(0.70, lower[:, 0], lower[:, 1]) * 0.6 + np.interp(0.70, upper[:, 0], upper[:, 1]) * 0.4])
            u_ = (x - pc[0]) * np.cos(0.5) + (y - pc[1]) * np.sin(0.5)
            v_ = -(x - pc[0]) * np.sin(0.5) + (y - pc[1]) * np.cos(0.5)
            pec = ((u_ / 0.22) ** 2 + (v_ / 0.06) ** 2 < 1) & (u_ < 0)
            col = np.where(pec[..., None], col * 0.7 + 0.3 * np.array([0.8, 0.8, 0.75]) * (1 + 0.2 * np.cos(np.arctan2(v_, u_) * 18))[..., None], col)
            acc += col
    img = acc / (ss * ss)
    return np.clip(img, 0.02, 0.95)


FISH_SHAPES = {
    # body_h, tail_h, ped_x, ped_h, notch, dorsal (height, t0, t1), belly
    "yellow_fish": dict(kind="yellow", body_h=0.34, tail_h=0.30, ped_x=0.24, ped_h=0.07, notch=0.10,
                        dorsal=(0.10, 0.15, 0.75), belly=0.95),
    "blue_fish": dict(kind="blue", body_h=0.24, tail_h=0.30, ped_x=0.22, ped_h=0.05, notch=0.14,
                      dorsal=(0.09, 0.35, 0.62), belly=0.80),
    "red_fish": dict(kind="red", body_h=0.30, tail_h=0.24, ped_x=0.20, ped_h=0.08, notch=0.05,
                     dorsal=(0.06, 0.20, 0.70), belly=0.90),
}


# ------------------------------------------------------------------------------------- chart ---

def make_chart(rng, n=CHART_TEX, ss=4):
    """Greyscale resolution chart, values in [0.05, 0.95]. The film (at s = 0) sees texels
    [128, 640) of the 768: everything important lies there, laid out in film pixels (fx, fy)
    = texel - 128, y down."""
    lo, hi, mid = 0.10, 0.90, 0.5
    off = (n - 512) // 2
    acc = np.zeros((n, n))
    for sy in range(ss):
        for sx in range(ss):
            fy, fx = np.mgrid[0:n, 0:n].astype(np.float64)
            fx = fx + (sx + 0.5) / ss - off
            fy = fy + (sy + 0.5) / ss - off
            img = np.full((n, n), mid)
            # Siemens star, centre (256, 256), radius 92, 36 cycles.
            r = np.hypot(fx - 256, fy - 256)
            a = np.arctan2(fy - 256, fx - 256)
            star = (r < 92) & (r > 2.5)
            img = np.where(star, np.where(np.cos(36 * a) > 0, hi, lo), img)
            img = np.where(r <= 2.5, mid, img)
            ring = np.abs(r - 95) < 1.0
            img = np.where(ring, lo, img)
            # Slanted edges: four squares rotated by 5 degrees, dark on light and light on dark.
            for cx, cy, inner, outer in ((64, 64, lo + 0.1, hi - 0.1), (448, 64, hi - 0.1, lo + 0.1),
                                         (64, 448, hi - 0.1, lo + 0.1), (448, 448, lo + 0.1, hi - 0.1)):
                t = np.deg2rad(5.0)
                u = (fx - cx) * np.cos(t) + (fy - cy) * np.sin(t)
                v = -(fx - cx) * np.sin(t) + (fy - cy) * np.cos(t)
                box = (np.abs(fx - cx) < 52) & (np.abs(fy - cy) < 52)
                sq = (np.abs(u) < 28) & (np.abs(v) < 28)
                img = np.where(box, np.where(sq, inner, outer), img)
            # Bar groups (4 bars and 4 gaps, 50 % duty): periods 2, 3, 4, 6, 8, 12, 16 px.
            # Vertical bars (horizontal frequency) along the top, horizontal bars along the bottom.
            x = 122
            for p in (2, 3, 4, 6, 8, 12, 16):
                gw = 4 * p  # 4 cycles: 4 bars, 4 gaps
                inb = (fx >= x) & (fx < x + gw)
                bars = ((np.floor((fx - x) / (p / 2)) % 2) == 0)
                img = np.where(inb & (fy >= 14) & (fy < 54), np.where(bars, hi, lo), img)
                inb2 = (fy >= x) & (fy < x + gw)
                bars2 = ((np.floor((fy - x) / (p / 2)) % 2) == 0)
                img = np.where(inb2 & (fx >= 14) & (fx < 54), np.where(bars2, hi, lo), img)
                x += gw + 6
            # The same groups rotated: horizontal bars at the bottom, vertical bars at the right.
            x = 122
            for p in (2, 3, 4, 6, 8, 12, 16):
                gw = 4 * p
                inb = (fx >= x) & (fx < x + gw)
                bars = ((np.floor((fy - 458) / (p / 2)) % 2) == 0)
                img = np.where(inb & (fy >= 458) & (fy < 498), np.where(bars, hi, lo), img)
                inb2 = (fy >= x) & (fy < x + gw)
                bars2 = ((np.floor((fx - 458) / (p / 2)) % 2) == 0)
                img = np.where(inb2 & (fx >= 458) & (fx < 498), np.where(bars2, hi, lo), img)
                x += gw + 6
            # Line-pair wedges: period from 10 px (outer end) down to 2 px, between the star and the
            # slanted edges (left and right of the star), lines converging towards the star.
            for sgn in (-1, 1):
                dx = (fx - 256) * sgn - 112  # 0 at the inner end (by the star), 48 at the outer
                inw = (dx >= 0) & (dx < 48) & (np.abs(fy - 256) < 40)
                # period p(dx) = 2 + 8 dx / 48: phase = integral of 1/p along y, lines along x.
                pr = 2 + 8 * dx / 48
                phase = (fy - 256) / pr
                img = np.where(inw, np.where(np.cos(2 * np.pi * phase) > 0, hi, lo), img)
            # Grey steps: 8 patches from 0.1 to 0.9 above and below the star.
            for k in range(8):
                g = 0.1 + 0.8 * k / 7
                img = np.where((fx >= 160 + 24 * k) & (fx < 184 + 24 * k) & (fy >= 140) & (fy < 152), g, img)
                img = np.where((fx >= 160 + 24 * k) & (fx < 184 + 24 * k) & (fy >= 360) & (fy < 372), 1 - g + 0.0, img)
            acc += img
    img = acc / (ss * ss)
    # Noise patches (natural-image-like 1/f texture) at 4 places between the groups, and a fine
    # random texture in the margin beyond the film (seen only once the chart moves or scales).
    H = n
    f = np.fft.fftfreq(H)
    fr = np.hypot(f[:, None], f[None, :])
    fr[0, 0] = 1
    spec = (rng.normal(size=(H, H)) + 1j * rng.normal(size=(H, H))) / fr
    spec[0, 0] = 0
    tex = np.real(np.fft.ifft2(spec))
    tex = (tex - tex.mean()) / tex.std()
    tex = np.clip(0.5 + 0.15 * tex, lo, hi)
    fy, fx = np.mgrid[0:n, 0:n] - off
    patch = np.zeros((n, n), bool)
    for cx, cy in ((256, 150 - 52), (256, 362 + 52)):
        patch |= (np.abs(fx - cx) < 80) & (np.abs(fy - cy) < 24)
    margin = (fx < -8) | (fx >= 520) | (fy < -8) | (fy >= 520)
    img = np.where(patch | margin, tex, img)
    return np.clip(img, 0.05, 0.95)


# -------------------------------------------------------------------------------------- main ---

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=20240610, help="random seed (default 20240610)")
    ap.add_argument("--out", default=os.path.join(ROOT, "scenes"), help="the scenes directory")
    args = ap.parse_args()
    seeds = np.random.SeedSequence(args.seed).spawn(8)
    rngs = [np.random.default_rng(s) for s in seeds]
    fish_dir = os.path.join(args.out, "fish")
    chart_dir = os.path.join(args.out, "chart")
    os.makedirs(fish_dir, exist_ok=True)
    os.makedirs(chart_dir, exist_ok=True)

    floor = make_floor(rngs[0], FLOOR_TEX)
    write_png(os.path.join(fish_dir, "floor.png"), floor)
    side = FLOOR_TEX * metres_per_px(FLOOR_S)
    print(f"floor.png {FLOOR_TEX}^2, mean {floor.mean():.3f}, min {floor.min():.3f}, max {floor.max():.3f}; "
          f"quad {side:.6f} m at z = {z_of_s(FLOOR_S):.6f} m (s = {FLOOR_S})")

    for k, (name, fish) in enumerate(FISH.items()):
        shp = dict(FISH_SHAPES[name])
        kind = shp.pop("kind")
        poly, upper, lower = fish_outline(**shp)
        tex = fish_texture(rngs[1 + k], kind, poly, upper, lower)
        write_png(os.path.join(fish_dir, name + ".png"), tex)
        width_m = fish["px"] * metres_per_px(fish["s"])
        ntri = write_fish_obj(os.path.join(fish_dir, name + ".obj"), name, poly, width_m, fish["facing"])
        print(f"{name}: s = {fish['s']}, z = {z_of_s(fish['s']):.6f} m, {fish['px']} x {fish['px'] // 2} px, "
              f"{width_m:.6f} x {width_m / 2:.6f} m, {ntri} triangles")

    chart = make_chart(rngs[5])
    write_png(os.path.join(chart_dir, "chart.png"), chart)
    side = CHART_TEX * metres_per_px(0.0)
    print(f"chart.png {CHART_TEX}^2, quad {side:.6f} m at z = {z_of_s(0):.6f} m (s = 0), "
          f"range [{chart.min():.3f}, {chart.max():.3f}]")


if __name__ == "__main__":
    sys.exit(main())
