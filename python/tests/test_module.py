"""Tests of the compiled module `import sweep` (python/module.cpp) against the CLI: the same scene,
seed and parameters give the same pixels and numbers bit for bit. Small scenes only (64 x 64,
4 spp). Skipped where the module was not built (no pybind11); an import error where it was is a
failure."""

import glob
import json
import os
import stat
import subprocess
import threading
import time
import warnings
import _thread

import numpy as np
import pytest

from conftest import BUILD_DIR, REPO

_BUILT = glob.glob(os.path.join(BUILD_DIR, "python", "sweep*.so"))
if not _BUILT:
    pytest.skip("the sweep module is not built (" + os.path.join(BUILD_DIR, "python") + ")", allow_module_level=True)

import sweep  # noqa: E402

SWEEP = os.path.join(BUILD_DIR, "sweep")
CORNELL = os.path.join(REPO, "scenes", "cornell_diffuse.json")
POINT = os.path.join(REPO, "scenes", "point_source.json")
SMALL = {"film.resolution": [64, 64]}


def cli(*args, **kw):
    return subprocess.run([SWEEP, *map(str, args)], check=True, capture_output=True, text=True, cwd=REPO, **kw)


def channels_equal(a, b):
    """Same channel names and identical pixels, channels paired by name."""
    assert sorted(a.channels) == sorted(b.channels)
    for name in a.channels:
        assert np.array_equal(a[name], b[name]), name


@pytest.fixture(scope="module")
def small_render(tmp_path_factory):
    d = tmp_path_factory.mktemp("render")
    out = d / "cli.exr"
    cli("render", CORNELL, "-o", out, "--spp", 4, "--seed", 3, "--set", "film.resolution=[64,64]", "--quiet")
    scene = sweep.load_scene(CORNELL, overrides=SMALL)
    return scene, sweep.render(scene, spp=4, seed=3), sweep.read_exr(str(out)), d


def test_render_matches_cli(small_render, tmp_path):
    scene, img, ref, _ = small_render
    assert img.shape == (64, 64, len(img.channels)) and img.channels[:3] == ["R", "G", "B"]
    channels_equal(img, ref)
    md = img.metadata
    assert md["sweep:spp"] == 4 and md["sweep:seed"] == 3
    assert md["sweep:sceneHash"] == ref.metadata["sweep:sceneHash"]
    # sweep:scene is the scene as `info` describes it, with the sampler it was rendered with.
    rendered_as = dict(scene.info(), sampler={"spp": 4, "seed": 3})
    assert md["sweep:scene"] == rendered_as and [o["name"] for o in md["sweep:objects"]] == [
        o["name"] for o in scene.info()["objects"]]
    # .write is `sweep render`'s writer: EXR and preview, and the EXR reads back identical.
    img.write(str(tmp_path / "py.exr"))
    assert (tmp_path / "py.png").exists()
    back = sweep.read_exr(str(tmp_path / "py.exr"))
    channels_equal(back, ref)
    assert {k: v for k, v in back.metadata.items() if k != "sweep:renderSeconds"} == {
        k: v for k, v in ref.metadata.items() if k != "sweep:renderSeconds"}


def test_scene_from_dict_and_info(small_render):
    scene = small_render[0]
    info = scene.info()
    assert info == json.loads(cli("info", CORNELL, "--set", "film.resolution=[64,64]").stdout)
    with open(CORNELL) as f:
        d = json.load(f)
    d["film"]["resolution"] = [64, 64]
    again = sweep.render(sweep.load_scene(d, file=CORNELL), spp=4, seed=3)
    channels_equal(again, small_render[1])


def test_zero_copy(small_render, tmp_path):
    img = sweep.render(small_render[0], spp=1, seed=0)
    a = np.asarray(img)
    assert a.dtype == np.float32 and a.shape == (64, 64, len(img.channels))
    assert a.base is img and img.array.base is img
    assert np.shares_memory(a, img.array) and np.shares_memory(a, img["G"])
    a[5, 7, 1] = 123.0
    assert img["G"][5, 7] == 123.0
    img.write(str(tmp_path / "z.exr"), preview=False)
    assert sweep.read_exr(str(tmp_path / "z.exr"))["G"][5, 7] == 123.0
    del img  # the array keeps the pixels alive
    assert a[5, 7, 1] == 123.0


def test_psf_matches_cli(tmp_path):
    cli("psf", "--bokeh", "bowl", "--s", 0.5, "--m", "0,50", "--size", 65, "-o", tmp_path / "p.exr")
    p = sweep.psf(bokeh="bowl", s=0.5, m=(0, 50), size=65)
    assert isinstance(p.base, sweep.Image)
    assert p.shape == (65, 65) and p.dtype == np.float32
    assert np.array_equal(p, sweep.read_exr(str(tmp_path / "p.exr"))["Y"])
    assert abs(float(sweep.psf(bokeh="bowl", s=0.5, m=(0, 50), size=201).sum(dtype=np.float64)) - 1) < 1e-3
    cli("psf", "--from-scene", POINT, "--object", "point", "--set", "camera.bokeh.type=bowl", "--size", 65,
        "-o", tmp_path / "s.exr")
    scene = sweep.load_scene(POINT, {"camera.bokeh.type": "bowl"})
    q = sweep.psf_from_scene(scene, object="point", size=65)
    assert np.array_equal(q, sweep.read_exr(str(tmp_path / "s.exr"))["Y"])
    assert sweep.psf_from_scene(scene, size=(33, 17)).shape == (17, 33)


def test_post_matches_cli(small_render, tmp_path):
    _, _, ref, d = small_render
    rendered = str(d / "cli.exr")
    psf_path = tmp_path / "p.exr"
    cli("psf", "--bokeh", "disc", "--s", 0.1, "--size", 15, "-o", psf_path)
    psf = sweep.read_exr(str(psf_path))
    cli("convolve", rendered, "--psf", psf_path, "-o", tmp_path / "c.exr")
    blurred = sweep.convolve(ref, psf)
    channels_equal(blurred, sweep.read_exr(str(tmp_path / "c.exr")))
    cli("noise", tmp_path / "c.exr", "-o", tmp_path / "n.exr", "--gaussian", 1e-3, "--seed", 7)
    noisy = sweep.add_noise(blurred, 1e-3, seed=7)
    channels_equal(noisy, sweep.read_exr(str(tmp_path / "n.exr")))
    cli("deconvolve", tmp_path / "n.exr", "--psf", psf_path, "-o", tmp_path / "d.exr", "--noise-sigma", 1e-3)
    sharp = sweep.deconvolve(noisy, psf["Y"], noise_sigma=1e-3)
    channels_equal(sharp, sweep.read_exr(str(tmp_path / "d.exr")))
    # Arrays in, arrays out, the same numbers.
    rgb = np.ascontiguousarray(np.asarray(noisy)[..., :3])
    arr = sweep.deconvolve(rgb, psf["Y"], noise_sigma=1e-3)
    assert isinstance(arr, np.ndarray) and np.array_equal(arr, np.asarray(sharp)[..., :3])
    for extra in ([], ["--register", "--crop", 4]):
        want = json.loads(cli("metrics", tmp_path / "d.exr", rendered, *extra).stdout)
        got = sweep.metrics(sharp, ref, register=bool(extra), crop=extra[-1] if extra else 0)
        assert got == want
    assert sweep.metrics(ref, ref)["psnr"] is None


def test_table1_matches_cli():
    assert sweep.table1() == json.loads(cli("mtf", "--table1", "--json").stdout)
    want = json.loads(cli("mtf", "--bokeh", "disc", "--rho", 0.5, "--n-s", 5, "--n-m", 7, "--json").stdout)
    assert sweep.mtf(bokeh="disc", rho=0.5, n_s=5, n_m=7) == want


def test_scene_errors(tmp_path):
    with pytest.raises(sweep.SceneError) as e:
        sweep.load_scene(CORNELL, overrides={"camera.type": "no_such_camera"})
    assert isinstance(e.value, ValueError)
    assert e.value.file == CORNELL and e.value.path == "camera.type", str(e.value)
    assert str(e.value).startswith(CORNELL + ": camera.type: ") and "\n" not in str(e.value)
    with pytest.raises(sweep.SceneError) as e:
        sweep.load_scene(str(tmp_path / "missing.json"))
    with pytest.raises(sweep.SceneError) as e:
        sweep.load_scene({"film": {"resolution": [64, "x"]}}, file="mine.json")
    assert e.value.file == "mine.json" and e.value.path is not None and e.value.path.startswith("film")


def test_bad_arguments(small_render):
    scene, img, _, _ = small_render
    bad = [
        lambda: sweep.render(scene, spp=0),
        lambda: sweep.render(scene, seed=-1),
        lambda: sweep.render(scene, threads=100000),
        lambda: sweep.psf(A=float("nan")),
        lambda: sweep.psf(bokeh="no_such_bokeh"),
        lambda: sweep.psf(size=0),
        lambda: sweep.psf_from_scene(scene, object="no_such_object"),
        lambda: sweep.deconvolve(img, np.zeros((5, 5), np.float32), noise_sigma=1e-3),
        lambda: sweep.deconvolve(img, np.ones((5, 5), np.float32)),  # powerlaw needs noise_sigma
        lambda: sweep.deconvolve(img, np.ones((5, 5)), noise_sigma=1e-3, boundary="nope"),
        lambda: sweep.deconvolve(np.zeros((2, 2, 2, 2)), np.ones((3, 3)), noise_sigma=1e-3),
        lambda: sweep.convolve(img, np.ones((3, 3)), boundary="taper"),
        lambda: sweep.add_noise(img, -1.0, seed=0),
        lambda: sweep.metrics(img, img, crop=40),
        lambda: sweep.metrics(np.zeros((64, 64)), np.zeros((32, 32))),
        lambda: sweep.table1(A=-1),
        lambda: sweep.write_exr("/nonexistent_dir/x.exr", np.zeros((4, 4), np.float32)),
        lambda: sweep.write_exr("x.exr", np.zeros((4, 4, 2), np.float32), channels=["A"]),
        lambda: img.write("x.png"),
        # The CLI's rules for outputs and inputs, which the module once skipped:
        lambda: sweep.write_exr(str(small_render[3] / "x.png"), np.zeros((4, 4), np.float32)),  # EXR bytes under .png
        lambda: img.write(str(small_render[3] / "y.exr"), preview=str(small_render[3] / "p.exr")),
        lambda: sweep.write_exr(str(small_render[3] / "fifo.exr"), np.zeros((4, 4), np.float32)),  # a FIFO, made below
        lambda: sweep.convolve(np.full((8, 8), np.nan, np.float32), np.ones((3, 3))),
        lambda: sweep.metrics(np.full((16, 16), np.inf, np.float32), np.zeros((16, 16), np.float32)),
        lambda: sweep.add_noise(np.zeros((8, 8), np.float32), 1e300, seed=0),  # overflows to inf
        lambda: sweep.deconvolve(img, np.ones((3, 3)), method="rl", iterations=10001),
        lambda: sweep.write_exr(str(small_render[3] / "rr.exr"), np.zeros((4, 4, 2), np.float32), channels=["R", "R"]),
        lambda: sweep.load_scene(CORNELL + "\0.json"),
        lambda: sweep.psf(size=17.5),  # a type pybind11 cannot cast: ValueError, not RuntimeError
        lambda: sweep.load_scene(CORNELL, [1, 2]),
    ]
    os.mkfifo(small_render[3] / "fifo.exr")
    for f in bad:
        with pytest.raises(ValueError):
            f()
    with pytest.raises(FileNotFoundError):
        sweep.read_exr("/nonexistent_dir/x.exr")
    assert stat.S_ISFIFO(os.lstat(small_render[3] / "fifo.exr").st_mode)  # not replaced by a file
    assert sweep.load_scene(os.fsencode(CORNELL), overrides=SMALL).file == CORNELL  # a bytes path is a path
    # A message quoting bytes that are not UTF-8 is still a SceneError (escaped), not a UnicodeDecodeError.
    bad_utf8 = small_render[3] / "utf.json"
    bad_utf8.write_bytes(b'{"film": {"resolution": [8, 8]}, "camera": {"type": "pinhole"}, "objects": [{"name": "a\xffb"}]}')
    with pytest.raises(sweep.SceneError) as e:
        sweep.load_scene(str(bad_utf8))
    assert "\\xff" in str(e.value)


def test_write_read_exr(tmp_path):
    a = np.arange(4 * 5 * 2, dtype=np.float32).reshape(4, 5, 2)
    sweep.write_exr(str(tmp_path / "a.exr"), a, ["Z", "objectId"], {"note": "hi", "n": 3})
    b = sweep.read_exr(str(tmp_path / "a.exr"))
    assert b.shape == (4, 5, 2) and np.array_equal(b["Z"], a[..., 0]) and np.array_equal(b["objectId"], a[..., 1])
    assert b.metadata["note"] == "hi" and b.metadata["n"] == 3


def test_half_exr_beyond_range_warns_and_stores_the_largest_half(tmp_path):
    a = np.array([[1.0, 7e4, -1e6]], np.float32)
    with pytest.warns(RuntimeWarning, match="2 values beyond half-float's range"):
        sweep.write_exr(str(tmp_path / "h.exr"), a, half=True)
    b = sweep.read_exr(str(tmp_path / "h.exr"))
    assert np.array_equal(b["Y"], np.array([[1.0, 65504.0, -65504.0]], np.float32))
    assert b.metadata["sweep:halfClampedValues"] == 2
    # The warning comes before the write: turned into an error, it leaves no file.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(RuntimeWarning):
            sweep.write_exr(str(tmp_path / "strict.exr"), a, half=True)
    assert not os.path.exists(tmp_path / "strict.exr")


def test_keyboard_interrupt_cancels_render(tmp_path):
    scene = sweep.load_scene(CORNELL)  # 256 x 256: minutes at 4096 spp
    out = tmp_path / "never.exr"
    fired = []

    def interrupt():
        fired.append(time.monotonic())
        _thread.interrupt_main()

    timer = threading.Timer(0.5, interrupt)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            img = sweep.render(scene, spp=4096)
            img.write(str(out))
    finally:
        timer.cancel()
    latency = time.monotonic() - fired[0]
    print(f"KeyboardInterrupt latency {latency * 1000:.0f} ms")
    # A render stops within a tile's work; under scripts/sanitize (SWEEP_SANITIZERS) a tile costs
    # about ten times as much.
    assert latency < (5.0 if os.environ.get("SWEEP_SANITIZERS") else 1.0)
    assert not out.exists() and not list(tmp_path.iterdir())


def test_progress_and_threads(small_render):
    scene, img, _, _ = small_render
    seen = []
    again = sweep.render(scene, spp=4, seed=3, progress=seen.append)
    channels_equal(again, img)
    assert seen and seen[-1] == 1.0 and all(0 <= f <= 1 for f in seen)
    sequential = [np.asarray(sweep.render(scene, spp=4, seed=s)).copy() for s in (1, 2)]
    results = {}

    def work(s):
        results[s] = np.asarray(sweep.render(scene, spp=4, seed=s, threads=1))

    threads = [threading.Thread(target=work, args=(s,)) for s in (1, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert np.array_equal(results[1], sequential[0]) and np.array_equal(results[2], sequential[1])
    # A progress callback that raises stops the render with its exception.
    def boom(f):
        raise RuntimeError("stop")
    with pytest.raises(RuntimeError):
        sweep.render(sweep.load_scene(CORNELL), spp=256, progress=boom)


def test_dataset_reader_exposed():
    import sweep_data
    assert sweep.open_dataset is sweep_data.open_dataset and sweep.dataset is sweep_data
    assert sweep.read_spectral is sweep_data.read_spectral
    with pytest.raises(AttributeError):
        sweep.no_such_name
