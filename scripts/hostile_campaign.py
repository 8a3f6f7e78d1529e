#!/usr/bin/python3
"""A generated hostile-input campaign against a `sweep` binary, the kind issue #13 was found with:
random mutations of a small scene (numbers that overflow alone or combined, deep nesting, wrong
types, special files and odd paths where a file is named, truncated or corrupted text) and of the
command lines of render, psf, convolve, deconvolve, noise and metrics (extreme flags, lying or
corrupt images, /dev/full as the output: a full disk). Every case is judged by the README's
contract:

  exit 0, or exit 2 with exactly one stderr line;  never a signal, never exit 1 ("internal error");
  on failure no output file and no temporary left; on success no temporary left;
  at most 20 s and 2 GiB resident (run under a 4 GiB address-space limit).

  scripts/hostile_campaign.py [--cases N] [--seed S] [--jobs J] [SWEEP]   (default 1000, 1, 2, build/sweep)

Prints the counts per outcome and every case that breaks the contract (with what it ran), and
exits 1 if any does. The same seed gives the same cases.
"""
import argparse
import copy
import importlib.util
import json
import os
import random
import shutil
import struct
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

here = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("hostile_survey", os.path.join(here, "hostile_survey.py"))
survey = importlib.util.module_from_spec(spec)
spec.loader.exec_module(survey)

TIME_LIMIT = 20
RSS_LIMIT_MIB = 2048

NUMBERS = [0, -0.0, -1, 1e-45, 1e-30, 1e-300, 0.5, 1e6, 1e30, -1e30, 3e38, -3e38, 1e308, 2**31, 2**32 + 1, 2**53 + 1,
           2**63, 10**30, 65536, 16384]
ODD_VALUES = ["nan", "inf", "", "x" * 5000, None, True, [], {}, [1e38] * 16, {"rgb": [1e30, 1e30, 1e30], "scale": 1e30}]
PATHS = ["/dev/zero", "/dev/null", "/dev/full", "/proc/kmsg", "/proc/self/mem", "/", ".", "fifo", "missing.png",
         "a\nb.png", "x" * 5000 + ".png", "lying.png", "corrupt.png", "lying.exr", "empty.png"]


def leaves(node, path=()):
    """(path, value) of every leaf and of every container below the root."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else []
    for k, v in items:
        yield path + (k,), v
        yield from leaves(v, path + (k,))


def set_at(node, path, value):
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value


def delete_at(node, path):
    for k in path[:-1]:
        node = node[k]
    del node[path[-1]]


def mutate_scene(rng, scene):
    """A JSON text: the scene with up to three structured mutations (none in a third of the cases,
    so that the flags and the output paths are reached), or a textual corruption."""
    s = copy.deepcopy(scene)
    for _ in range(rng.choice([0, 0, 1, 1, 2, 3])):
        all_leaves = list(leaves(s))
        path, value = rng.choice(all_leaves)
        kind = rng.random()
        if isinstance(value, (int, float)) and not isinstance(value, bool) and kind < 0.6:
            set_at(s, path, rng.choice(NUMBERS) * rng.choice([1, 1, -1]))
        elif isinstance(value, str) and kind < 0.5:
            set_at(s, path, rng.choice(PATHS))
        elif kind < 0.7:
            # A copy: the shared [] and {} would otherwise be mutated by later steps (and cases),
            # or end up inside themselves.
            set_at(s, path, copy.deepcopy(rng.choice(ODD_VALUES)))
        elif kind < 0.8 and len(path) > 0:
            delete_at(s, path)
        elif kind < 0.9:
            set_at(s, path, "DEEP")
        else:
            set_at(s, path + ("unknown_key",) if isinstance(value, dict) else path, {"unknown_key": 1})
    text = json.dumps(s)
    depth = rng.choice([100, 3000, 100000])
    text = text.replace('"DEEP"', "[" * depth + "]" * depth)
    r = rng.random()
    if r < 0.06:
        text = text[: rng.randint(0, len(text))]  # truncated
    elif r < 0.12:
        i = rng.randrange(len(text))
        text = text[:i] + chr(rng.choice([0, 1, 10, 27, 127, 0xE9, 0xFFFD])) + text[i + 1:]
    return text


def textured(scene):
    """The survey's scene with an image texture on the ball, so file paths are mutated too."""
    s = json.loads(scene)
    s["materials"]["grey"]["reflectance"] = {"texture": "image", "file": "tex.png"}
    s["objects"][0]["transform"] = [{"translate": [0.1, 0, 0]}]
    s["objects"][0]["motion"] = {"velocity": [0.2, 0, 0]}
    s["sampler"] = {"type": "sobol", "spp": 4, "seed": 3}
    return s


def small_png(w=4, h=4):
    rows = b"".join(b"\0" + b"".join(bytes([(x * 50) % 256, (y * 70) % 256, 100]) for x in range(w)) for y in range(h))
    return survey.png_file(w, h, rows)


def corrupt(rng, data):
    data = bytearray(data)
    for _ in range(rng.randint(1, 8)):
        data[rng.randrange(len(data))] = rng.randrange(256)
    if rng.random() < 0.3:
        data = data[: rng.randint(0, len(data))]
    return bytes(data)


def pfm(w, h, values):
    return b"Pf\n%d %d\n-1.0\n" % (w, h) + struct.pack("<%df" % (w * h), *values)


def fixtures(rng, sweep, folder):
    """Files every case may name: a good texture, lying and corrupt images, a FIFO."""
    good = small_png()
    files = {"tex.png": good, "lying.png": survey.png_claiming(rng.choice([20000, 65535, 1 << 30]), rng.choice([20000, 3])),
             "corrupt.png": corrupt(rng, good), "empty.png": b"",
             "img.pfm": pfm(4, 4, [rng.choice([0.5, 0.25, 1.0]) for _ in range(16)]),
             "nan.pfm": pfm(2, 2, [0.5, rng.choice([float("nan"), float("inf"), -1e30, 3e38]), 0.5, 0.5]),
             "bad.pfm": corrupt(rng, pfm(4, 4, [0.5] * 16))}
    for name, data in files.items():
        with open(os.path.join(folder, name), "wb") as f:
            f.write(data)
    try:
        lying_exr = survey.exr_claiming(sweep, folder, rng.choice([16384, 1 << 20, 46341]))
    except (OSError, ValueError):  # the binary under test could not write the 8x8 EXR it starts from
        lying_exr = b"\x76\x2f\x31\x01" + bytes(64)
    with open(os.path.join(folder, "lying.exr"), "wb") as f:
        f.write(lying_exr)
    os.mkfifo(os.path.join(folder, "fifo"))
    return set(os.listdir(folder))


def cli_case(rng):
    """An argv (list) for a post or tool command with extreme or odd arguments, and its output."""
    img = lambda: rng.choice(["img.pfm", "nan.pfm", "bad.pfm", "lying.exr", "lying.png", "corrupt.png", "tex.png",
                              "/dev/zero", "fifo", "missing.exr", "/"])
    num = lambda: str(rng.choice([0, -1, 1, 3, 1e9, 1e400, 2**31, 1e-30, "nan", "inf", "x", 16384, 100000]))
    out = rng.choice(["o.exr", "o.exr", "o.png", "O.EXR", "/dev/full", "nodir/o.exr", ".", "o.txt"])
    cmd = rng.choice(["psf", "convolve", "deconvolve", "noise", "metrics", "mtf"])
    if cmd == "psf":
        argv = ["psf", "--bokeh", rng.choice(["disc", "bowl", "clipped_bowl", "polygon:6", "x"]), "--A", num(), "--size", num(), "-o", out]
    elif cmd == "convolve":
        argv = ["convolve", img(), "--psf", img(), "-o", out]
    elif cmd == "deconvolve":
        argv = ["deconvolve", img(), "--psf", img(), "--method", rng.choice(["wiener", "rl"]), "--iterations", num(), "-o", out]
    elif cmd == "noise":
        argv = ["noise", img(), "--sigma", num(), "--seed", num(), "-o", out]
    elif cmd == "metrics":
        argv = ["metrics", img(), img()] + (["--register"] if rng.random() < 0.5 else [])
        out = None
    else:
        out = rng.choice(["m.json", "/dev/full", "m.txt"])
        argv = ["mtf", "--bokeh", rng.choice(["disc", "bowl", "clipped_bowl", "polygon:5", "image:tex.png", "image:lying.png"]),
                "--A", num(), "--f", rng.choice(["0.1", "0.5", "1e-9", "3"]), "-o", out] + (["--dft"] if rng.random() < 0.2 else [])
    return argv, out


def render_case(rng, base):
    """An argv for `render` of a mutated scene (written to s.json), with odd flags now and then."""
    argv = ["render", "s.json", "-o", rng.choice(["o.exr"] * 6 + ["/dev/full", "nodir/o.exr", "O.EXR", "o.png"])]
    if rng.random() < 0.7:
        argv.append("--no-preview")
    elif rng.random() < 0.3:
        argv += ["--preview", rng.choice(["/dev/full", "p.png", "p.exr"])]
    flags = [["--spp", rng.choice(["-1", "0", "1e9", "2", "nan", "99999999999"])],
             ["--threads", rng.choice(["0", "-1", "100000", "1", "x"])],
             ["--seed", rng.choice(["-1", "18446744073709551616", "1e20", "7"])],
             ["--set", rng.choice(["film.resolution=[100000,100000]", "camera.fov=1e400", "camera.fov=nan",
                                   "objects.0.shape.radius=3e38", "a.b.c.d=1", "camera=" + "[" * 5000 + "]" * 5000,
                                   "sampler.spp=1e9", "film.resolution=[0,4]", "materials.grey.reflectance=[1e30,1,1]",
                                   "camera.aperture_radius=1e30", "objects.1.shape.edge2=[0,0,0]"])]]
    for f in rng.sample(flags, rng.randint(0, 2)):
        argv += f
    return argv, argv[3]


def one_case(sweep, base, index, seed):
    rng = random.Random(seed * 1000003 + index)
    folder = tempfile.mkdtemp(prefix="sweep_campaign_")
    try:
        before = fixtures(rng, sweep, folder)
        if rng.random() < 0.65:
            text = mutate_scene(rng, base)
            with open(os.path.join(folder, "s.json"), "w", encoding="utf-8", errors="surrogatepass") as f:
                f.write(text)
            before.add("s.json")
            argv, out = render_case(rng, base)
            kind = "render"
        else:
            argv, out = cli_case(rng)
            text = None
            kind = argv[0]
        code, err, secs, rss = survey.run(sweep, argv, folder, 4 << 30, TIME_LIMIT)
        left = sorted(set(os.listdir(folder)) - before)
        temporaries = [f for f in left if ".tmp" in f or f.startswith(".")]
        lines = err.count("\n")
        problems = []
        if code is None:
            problems.append(f"killed after {TIME_LIMIT} s")
        elif code < 0 or code >= 128:
            problems.append(f"signal/exit {code}")
        elif code == 1:
            problems.append("exit 1")
        elif code not in (0, 2):
            problems.append(f"exit {code}")
        if code == 2 and lines != 1:
            problems.append(f"{lines} stderr lines")
        if code not in (0, None) and [f for f in left if f not in temporaries]:
            problems.append("left " + " ".join(left))
        if temporaries:
            problems.append("temporaries " + " ".join(temporaries))
        if rss > RSS_LIMIT_MIB:
            problems.append(f"{rss:.0f} MiB resident")
        outcome = "killed" if code is None else str(code)
        return {"index": index, "kind": kind, "argv": argv, "scene": text, "outcome": outcome, "problems": problems,
                "seconds": secs, "rss": rss, "stderr": err.strip()[:300]}
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sweep", nargs="?", default="build/sweep")
    ap.add_argument("--cases", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    if a.cases < 1 or a.jobs < 1:
        ap.error("--cases and --jobs must be at least 1")
    sweep = os.path.abspath(a.sweep)
    base = textured(survey.GOOD)
    with ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(lambda i: one_case(sweep, base, i, a.seed), range(a.cases)))
    outcomes, kinds = {}, {}
    for r in results:
        outcomes[r["outcome"]] = outcomes.get(r["outcome"], 0) + 1
        kinds[r["kind"]] = kinds.get(r["kind"], 0) + 1
    bad = [r for r in results if r["problems"]]
    print(f"{a.cases} cases (seed {a.seed}): " + ", ".join(f"{k} {v}" for k, v in sorted(kinds.items())))
    print("exit status: " + ", ".join(f"{k}: {v}" for k, v in sorted(outcomes.items())))
    print(f"slowest {max(r['seconds'] for r in results):.1f} s, peak resident {max(r['rss'] for r in results):.0f} MiB")
    print(f"{len(bad)} break the contract")
    for r in bad:
        print(f"\ncase {r['index']}: {'; '.join(r['problems'])}\n  sweep {' '.join(x[:80] for x in r['argv'])}\n  stderr: {r['stderr']!r}")
        if r["scene"] is not None:
            print(f"  scene: {r['scene'][:400]!r}")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
