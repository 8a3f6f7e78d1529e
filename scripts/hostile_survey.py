#!/usr/bin/python3
"""Runs hostile inputs of every class of issue #13 against a `sweep` binary and prints, per case,
the exit status, the number of stderr lines, the wall time, the peak resident memory and whether
anything was left in the output folder: the figures docs/hostile-input.md and the closing notes
quote.

  scripts/hostile_survey.py [SWEEP]      (default build/sweep)

Each case runs in a fresh folder, under a 60 s time limit (a hang shows as 'killed') and a 4 GiB
address-space limit. A case passes when it exits 2 with one line and leaves nothing, or, for the
cases marked 'ok', when it exits 0 (and for 'any', either: a huge but finite object is a scene).
"""
import os
import resource
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

GOOD = """{
  "film": {"resolution": [8, 8]},
  "camera": {"type": "thin_lens", "fov": 40, "aperture_radius": 0.01, "focus_distance": 2},
  "materials": {"grey": {"type": "diffuse", "reflectance": [0.5, 0.5, 0.5]}},
  "objects": [
    {"name": "ball", "shape": {"type": "sphere", "center": [0, 0, -2], "radius": 0.5}, "material": "grey"},
    {"name": "lamp", "shape": {"type": "quad", "corner": [-1, 2, -3], "edge1": [2, 0, 0], "edge2": [0, 0, 2]},
     "emission": {"radiance": [5, 5, 5]}}
  ]
}"""
BALL = '{"type": "sphere", "center": [0, 0, -2], "radius": 0.5}'
GREY = '"reflectance": [0.5, 0.5, 0.5]'


def png_file(w, h, raw):
    """An 8-bit RGB PNG whose header says w x h and whose IDAT holds the deflated `raw` rows."""
    ihdr = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def png_claiming(w, h):
    """A PNG header claiming w x h over 64 bytes of data (a header that lies)."""
    return png_file(w, h, b"\0" * 64)


def exr_claiming(sweep, folder, n):
    """A real 8x8 EXR whose data window is rewritten to n x n (the header lies)."""
    path = os.path.join(folder, "small.exr")
    subprocess.run([sweep, "psf", "--bokeh", "disc", "--A", "4", "--size", "8", "-o", path], capture_output=True, cwd=folder)
    data = bytearray(open(path, "rb").read())
    i = data.find(b"dataWindow\0box2i\0") + len(b"dataWindow\0box2i\0") + 4
    data[i:i + 16] = struct.pack("<iiii", 0, 0, n - 1, n - 1)
    os.remove(path)
    return bytes(data)


def cases(sweep):
    """(name, class, files {name: bytes|str}, argv after `sweep`, expect 'bad' or 'ok')"""
    g = GOOD
    out = [
        ("aperture 1e30 (finite values, non-finite rays)", 1, {"s.json": g}, "render s.json -o o.exr --set camera.aperture_radius=1e30", "bad"),
        ("object matrix of 1e38 entries", 1, {"s.json": g.replace('"material": "grey"}', '"material": "grey", "transform": [{"matrix": [1e38,0,0,0, 0,1e38,0,0, 0,0,1e38,0, 0,0,0,1]}]}')}, "render s.json -o o.exr", "any"),
        ("ten chained translates of 1e38", 1, {"s.json": g.replace('"material": "grey"}', '"material": "grey", "transform": [' + ", ".join(['{"translate": [1e38, 0, 0]}'] * 10) + "]}")}, "render s.json -o o.exr", "bad"),
        ("sphere of radius 3e38", 1, {"s.json": g.replace('"radius": 0.5', '"radius": 3e38')}, "render s.json -o o.exr", "any"),
        ("JSON nested 100000 deep", 1, {"s.json": "[" * 100000 + "]" * 100000}, "render s.json -o o.exr", "bad"),
        ("deep nesting through --set", 1, {"s.json": g}, "render s.json -o o.exr --set camera.fov=" + "[" * 3000 + "]" * 3000, "bad"),
        ("--threads 100000", 1, {"s.json": g}, "render s.json -o o.exr --threads 100000", "bad"),
        ("1e400 in the scene", 2, {"s.json": g.replace('"fov": 40', '"fov": 1e400')}, "render s.json -o o.exr", "bad"),
        ("1e400 through --set", 2, {"s.json": g}, "render s.json -o o.exr --set camera.fov=1e400", "bad"),
        ("/proc/kmsg as a texture", 3, {"s.json": g.replace(GREY, '"reflectance": {"texture": "image", "file": "/proc/kmsg"}')}, "render s.json -o o.exr", "bad"),
        ("/dev/zero as the scene", 3, {}, "render /dev/zero -o o.exr", "bad"),
        ("/dev/zero as an OBJ's mtllib", 3, {"m.obj": "mtllib /dev/zero\nv -1 -1 -3\nv 1 -1 -3\nv 0 1 -3\nf 1 2 3\n",
                                             "s.json": g.replace(BALL, '{"type": "obj", "file": "m.obj"}')}, "render s.json -o o.exr", "ok"),
        ("PNG texture claiming 20000x20000", 3, {"t.png": png_claiming(20000, 20000), "s.json": g.replace(GREY, '"reflectance": {"texture": "image", "file": "t.png"}')}, "render s.json -o o.exr", "bad"),
        ("EXR claiming 16384x16384 to convolve", 3, {"big.exr": None}, "convolve big.exr --psf big.exr -o o.exr", "bad"),
        ("16384^2 film with every AOV", 3, {"s.json": g.replace("[8, 8]", "[16384, 16384]").replace('"objects"', '"integrator": {"type": "path", "aovs": ["Z", "N", "albedo", "objectId", "motion"]}, "objects"')}, "render s.json -o o.exr", "bad"),
        ("newline inside a key", 4, {"s.json": g.replace('"film"', '"fi\\nlm": {}, "film"')}, "render s.json -o o.exr", "bad"),
        ("libpng error on a corrupt texture", 4, {"t.png": b"\x89PNG\r\n\x1a\n garbage", "s.json": g.replace(GREY, '"reflectance": {"texture": "image", "file": "t.png"}')}, "render s.json -o o.exr", "bad"),
        ("NaN pixel into convolve", 5, {"nan.pfm": b"Pf\n2 2\n-1.0\n" + struct.pack("<4f", 0.5, float("nan"), 0.5, 0.5)}, "convolve nan.pfm --psf nan.pfm -o o.exr", "bad"),
        ("emitter RGB 1e30 times scale 1e30", 1, {"s.json": g.replace('"radiance": [5, 5, 5]', '"radiance": {"rgb": [1e30, 1, 1], "scale": 1e30}')}, "render s.json -o o.exr", "bad"),
        ("zero-area emitter", 5, {"s.json": g.replace('"edge2": [0, 0, 2]', '"edge2": [0, 0, 0]')}, "render s.json -o o.exr", "bad"),
        ("rl --iterations 1e8", 5, {"i.pfm": b"Pf\n2 2\n-1.0\n" + struct.pack("<4f", 0.5, 0.5, 0.5, 0.5)}, "deconvolve i.pfm --psf i.pfm --method rl --iterations 100000000 -o o.exr", "bad"),
        ("seed beyond 2^53", 5, {"s.json": g}, "render s.json -o o.exr --seed 9007199254740993", "bad"),
        ("render -o out.EXR (upper case)", 7, {"s.json": g}, "render s.json -o out.EXR --no-preview", "ok"),
        ("convolve -o x.png (EXR data in a .png)", 7, {"nan.pfm": b"Pf\n2 2\n-1.0\n" + struct.pack("<4f", 0.5, 0.5, 0.5, 0.5)}, "convolve nan.pfm --psf nan.pfm -o x.png", "bad"),
        ("render under 512 MiB of address space", 8, {"s.json": g}, "PRLIMIT=536870912 render s.json -o o.exr", "bad"),
    ]
    return out


def run(sweep, argv, folder, limit_bytes, time_limit=60):
    """Exit status (or None when killed at time_limit s), stderr, seconds and peak RSS in MiB of one run."""
    err_path = os.path.join(folder, ".stderr")
    t0 = time.time()
    pid = os.fork()
    if pid == 0:
        try:
            resource.setrlimit(resource.RLIMIT_AS, (limit_bytes, limit_bytes))
            os.chdir(folder)
            fd = os.open(err_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC)
            os.dup2(fd, 2)
            null = os.open("/dev/null", os.O_RDWR)
            os.dup2(null, 0)
            os.dup2(null, 1)
            os.execv(sweep, [sweep] + argv)
        finally:
            os._exit(127)
    code = None
    while True:
        done, status, usage = os.wait4(pid, os.WNOHANG)
        if done:
            code = os.waitstatus_to_exitcode(status)
            break
        if time.time() - t0 > time_limit:
            os.kill(pid, 9)
            _, status, usage = os.wait4(pid, 0)
            break
        time.sleep(0.02)
    err = open(err_path, errors="replace").read()
    os.remove(err_path)
    return code, err, time.time() - t0, usage.ru_maxrss / 1024


def main():
    sweep = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build/sweep")
    print("| class | case | exit | stderr lines | seconds | peak RSS MiB | left behind | verdict |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    failures = 0
    for name, cls, files, args, expect in cases(sweep):
        folder = tempfile.mkdtemp(prefix="sweep_hostile_")
        for fname, content in files.items():
            if content is None:
                content = exr_claiming(sweep, folder, 16384)
            with open(os.path.join(folder, fname), "wb") as f:
                f.write(content.encode() if isinstance(content, str) else content)
        before = set(os.listdir(folder))
        argv = args.split(" ")
        limit = 4 << 30
        if argv[0].startswith("PRLIMIT="):
            limit = int(argv[0].split("=")[1])
            argv = argv[1:]
        code, err, secs, rss = run(sweep, argv, folder, limit)
        killed = code is None
        left = sorted(set(os.listdir(folder)) - before)
        lines = err.count("\n")
        clean_error = code == 2 and lines == 1 and not left
        ok = {"ok": code == 0, "bad": clean_error, "any": code == 0 or clean_error}[expect]
        failures += not ok
        shown = "killed (60 s)" if killed else str(code)
        print(f"| {cls} | {name} | {shown} | {lines} | {secs:.1f} | {rss:.0f} | {' '.join(left) if expect == 'bad' and left else '-'} | {'pass' if ok else 'FAIL'} |")
        shutil.rmtree(folder)
    print(f"\n{failures} of {len(cases(sweep))} cases fail the contract")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
