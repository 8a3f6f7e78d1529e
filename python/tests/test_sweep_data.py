"""Tests of the dataset reader on synthetic datasets laid out as docs/dataset.md says, and (when
SWEEP_TEST_DATASET names one) on a real dataset folder."""

import json
import os

import numpy as np
import OpenImageIO as oiio
import pytest

import sweep_data
from sweep_data import open_dataset, read_exr, read_spectral, spectral_wavelength_nm

SHARDS = 3
PLANNED = 9                       # ids 0..8
COMPLETE = [0, 1, 2, 4, 5, 7]     # 3: folder, no manifest line; 6: manifest line, no folder;
SPECTRAL_ITEM = 5                 # 8: only a .tmp- folder
SPECTRAL_NAMES = ["S0.700,000000nm", "S0.400,000000nm", "S0.552,500000nm", "S0.1000,000000nm"]


def write_exr(path, channels, attrs=None):
    """channels: [(name, HxW array)] in the order given (OpenEXR re-sorts them)."""
    names = [n for n, _ in channels]
    data = np.stack([np.asarray(a, np.float32) for _, a in channels], axis=-1)
    h, w, c = data.shape
    spec = oiio.ImageSpec(w, h, c, oiio.FLOAT)
    spec.channelnames = tuple(names)
    for k, v in (attrs or {}).items():
        spec.attribute(k, v)
    out = oiio.ImageOutput.create(str(path))
    assert out is not None, oiio.geterror()
    assert out.open(str(path), spec), out.geterror()
    assert out.write_image(np.ascontiguousarray(data)), out.geterror()
    out.close()


def size_of(item_id):
    return 4 + item_id, 3 + item_id % 2   # w, h: every item its own shape


def expected_depth(item_id):
    w, h = size_of(item_id)
    y, x = np.mgrid[0:h, 0:w]
    return (10.0 + item_id + x + 100.0 * y).astype(np.float32)


def expected_object_id(item_id):
    w, h = size_of(item_id)
    ids = np.full((h, w), item_id % 4, np.int32)
    ids[0, :] = -1          # a row of misses
    ids[-1, -1] = 1000000   # a big id, exact in float32
    return ids


def expected_psf(item_id):
    centre = np.zeros((257, 257), np.float32)
    centre[128, 128] = 1.0
    fish = np.zeros((257, 257), np.float32)
    fish[128, 120:137] = 1.0 / 17   # a horizontal streak
    return {"centre": centre, "fish": fish}


def labels_of(item_id):
    return {"seed": 1000 + item_id, "bokeh": "disc", "spp": 16,
            "objects": {"fish": {"s": 0.1 * item_id, "m": 0.5, "depth": 3.0,
                                 "bbox": [1, 2, 3, 4]}}}


def write_item(folder, item_id, spectral=False):
    os.makedirs(folder)
    w, h = size_of(item_id)
    const = lambda v: np.full((h, w), v, np.float32)
    blurred = [("B", const(item_id + 0.3)), ("G", const(item_id + 0.2)), ("R", const(item_id + 0.1))]
    if spectral:
        for n in SPECTRAL_NAMES:
            blurred.insert(1, (n, const(spectral_wavelength_nm(n) / 1000.0)))
    write_exr(os.path.join(folder, "blurred.exr"), blurred)
    write_exr(os.path.join(folder, "sharp.exr"),
              [("objectId", expected_object_id(item_id).astype(np.float32)),
               ("Z", expected_depth(item_id)),
               ("B", const(item_id + 0.6)), ("G", const(item_id + 0.5)), ("R", const(item_id + 0.4))])
    psf = expected_psf(item_id)
    write_exr(os.path.join(folder, "psf.exr"), [("fish.Y", psf["fish"]), ("centre.Y", psf["centre"])])
    with open(os.path.join(folder, "labels.json"), "w") as f:
        json.dump(labels_of(item_id), f)
    return {name: {"bytes": os.path.getsize(os.path.join(folder, name)), "xxh64": "0" * 16}
            for name in sweep_data.ITEM_FILES}


def make_dataset(root):
    root = str(root)
    os.makedirs(os.path.join(root, "items"))
    os.makedirs(os.path.join(root, "manifest"))
    info = {"schema": "sweep-dataset/1", "sweep_version": "test", "spec": {"items": PLANNED},
            "spec_hash": "0123", "scene_hash": "4567", "root_seed": 7, "items": PLANNED,
            "shards": SHARDS, "seed_rule": "splitmix64"}
    with open(os.path.join(root, "dataset.json"), "w") as f:
        json.dump(info, f)
    with open(os.path.join(root, "plan.jsonl"), "w") as f:
        for i in range(PLANNED):
            f.write(json.dumps({"id": i, "seed": 1000 + i, "shard": i % SHARDS, "overrides": [],
                                "noise": {"gaussian_sigma": 1e-3}}) + "\n")
    lines = {k: [] for k in range(SHARDS)}
    for i in range(PLANNED):
        folder = os.path.join(root, "items", f"{i:06d}")
        if i == 8:
            write_item(os.path.join(root, "items", f".tmp-{i}-host-123"), i)
            continue
        if i == 6:
            files = {n: {"bytes": 1, "xxh64": "0" * 16} for n in sweep_data.ITEM_FILES}
        else:
            files = write_item(folder, i, spectral=(i == SPECTRAL_ITEM))
        if i == 3:
            continue
        lines[i % SHARDS].append(json.dumps({"id": i, "seed": 1000 + i, "files": files,
                                             "seconds": 1.5, "host": "host"}))
    for k, ls in lines.items():
        with open(os.path.join(root, "manifest", f"shard-{k}.jsonl"), "w") as f:
            f.write("".join(l + "\n" for l in reversed(ls)))  # appended in any order
    return root


@pytest.fixture
def ds_root(tmp_path):
    return make_dataset(tmp_path / "DS")


# --- the collection ----------------------------------------------------------------------------
def test_complete_items_only_sorted(ds_root):
    ds = open_dataset(ds_root)
    assert len(ds) == len(COMPLETE)
    assert ds.item_ids == COMPLETE
    assert ds.info["schema"] == "sweep-dataset/1" and ds.info["items"] == PLANNED


def test_index_negative_and_out_of_range(ds_root):
    ds = open_dataset(ds_root)
    assert ds[0]["id"] == 0
    assert ds[3]["id"] == 4
    assert ds[-1]["id"] == 7
    assert ds[-len(COMPLETE)]["id"] == 0
    assert ds[np.int64(2)]["id"] == 2
    for bad in (len(COMPLETE), -len(COMPLETE) - 1, 100):
        with pytest.raises(IndexError):
            ds[bad]


def test_iteration(ds_root):
    ds = open_dataset(ds_root)
    assert [item["id"] for item in ds] == COMPLETE
    assert list(ds[1:3].item_ids) == [1, 2]


def test_dtypes_and_shapes(ds_root):
    for item in open_dataset(ds_root):
        w, h = size_of(item["id"])
        assert item["blurred"].dtype == np.float32 and item["blurred"].shape == (h, w, 3)
        assert item["sharp"].dtype == np.float32 and item["sharp"].shape == (h, w, 3)
        assert item["depth"].dtype == np.float32 and item["depth"].shape == (h, w)
        assert item["object_id"].dtype == np.int32 and item["object_id"].shape == (h, w)
        assert set(item["psf"]) == {"centre", "fish"}
        for p in item["psf"].values():
            assert p.dtype == np.float32 and p.shape == (257, 257)
        assert isinstance(item["labels"], dict)


def test_channels_by_name(ds_root):
    for item in open_dataset(ds_root):
        i = item["id"]
        for c, off in enumerate((0.1, 0.2, 0.3)):
            assert np.all(item["blurred"][:, :, c] == np.float32(i + off)), ("blurred", c)
        for c, off in enumerate((0.4, 0.5, 0.6)):
            assert np.all(item["sharp"][:, :, c] == np.float32(i + off)), ("sharp", c)
        np.testing.assert_array_equal(item["depth"], expected_depth(i))
        np.testing.assert_array_equal(item["object_id"], expected_object_id(i))
        assert np.all(item["object_id"][0] == -1)
        for name, p in expected_psf(i).items():
            np.testing.assert_array_equal(item["psf"][name], p)
            assert abs(float(item["psf"][name].sum()) - 1.0) < 1e-6
        assert item["psf"]["centre"][128, 128] == 1.0
        assert item["labels"] == labels_of(i)


def test_spectral_item(ds_root):
    for item in open_dataset(ds_root):
        if item["id"] != SPECTRAL_ITEM:
            assert "spectral" not in item
            continue
        nm, cube = item["spectral"]
        assert nm.dtype == np.float64 and list(nm) == [400.0, 552.5, 700.0, 1000.0]
        assert cube.dtype == np.float32 and cube.shape == item["blurred"].shape[:2] + (4,)
        for k, wl in enumerate(nm):
            assert np.all(cube[:, :, k] == np.float32(wl / 1000.0))
        # R, G, B still right beside the spectral channels
        assert np.all(item["blurred"][:, :, 0] == np.float32(SPECTRAL_ITEM + 0.1))


@pytest.mark.parametrize("world", [1, 2, 3, 4, 6, 7])
def test_shards_partition(ds_root, world):
    ds = open_dataset(ds_root)
    shards = [ds.shard(r, world) for r in range(world)]
    seen = [i for s in shards for i in s.item_ids]
    assert sorted(seen) == COMPLETE and len(seen) == len(set(seen))
    for r, s in enumerate(shards):
        assert s.item_ids == [COMPLETE[p] for p in range(len(COMPLETE)) if p % world == r]
        assert [item["id"] for item in s] == s.item_ids
        assert len(s) == len(s.item_ids)
        if len(s):
            assert s[-1]["id"] == s.item_ids[-1]
        assert s.info == ds.info
    # a shard of a shard is a partition of the shard
    inner = ds.shard(0, 2)
    assert sorted(inner.shard(0, 2).item_ids + inner.shard(1, 2).item_ids) == inner.item_ids


def test_shard_validation(ds_root):
    ds = open_dataset(ds_root)
    for rank, world in ((2, 2), (-1, 2), (0, 0), (0, -1)):
        with pytest.raises(ValueError, match="shard"):
            ds.shard(rank, world)
    for rank, world in ((0.0, 2), (0, 2.0), (True, 2), ("0", 2)):
        with pytest.raises(TypeError):
            ds.shard(rank, world)


def test_open_by_dataset_json_and_plan(ds_root):
    ds = open_dataset(os.path.join(ds_root, "dataset.json"))
    assert ds.item_ids == COMPLETE
    assert sorted(ds.plan) == list(range(PLANNED))
    assert ds.plan[4]["shard"] == 4 % SHARDS
    assert ds.manifest_entry(4)["seed"] == 1004


def test_verify_sizes(ds_root):
    assert open_dataset(ds_root, verify=True).item_ids == COMPLETE
    path = os.path.join(ds_root, "items", "000004", "psf.exr")
    with open(path, "ab") as f:
        f.write(b"x")
    with pytest.raises(ValueError, match="000004.psf.exr: .* bytes, the manifest says"):
        open_dataset(ds_root, verify=True)
    os.remove(path)
    with pytest.raises(ValueError, match="000004.psf.exr: missing"):
        open_dataset(ds_root, verify=True)
    # the views check their own items only
    ds = open_dataset(ds_root)
    with pytest.raises(ValueError, match="1 problem"):
        ds.shard(1, 2).verify_sizes()   # positions 1, 3, 5: ids 1, 4, 7
    ds.shard(0, 2).verify_sizes()   # ids 0, 2, 5: fine


# --- errors ------------------------------------------------------------------------------------
def test_missing_dataset(tmp_path):
    with pytest.raises(FileNotFoundError, match="nowhere"):
        open_dataset(tmp_path / "nowhere")
    (tmp_path / "empty").mkdir()
    with pytest.raises(FileNotFoundError, match=r"empty.dataset\.json"):
        open_dataset(tmp_path / "empty")


def test_corrupt_dataset_json(ds_root):
    with open(os.path.join(ds_root, "dataset.json"), "w") as f:
        f.write("{\"schema\": ")
    with pytest.raises(ValueError, match=r"dataset\.json: not valid JSON"):
        open_dataset(ds_root)
    with open(os.path.join(ds_root, "dataset.json"), "w") as f:
        json.dump({"schema": "sweep-dataset/2"}, f)
    with pytest.raises(ValueError, match="sweep-dataset/2"):
        open_dataset(ds_root)


def test_corrupt_manifest_line(ds_root):
    path = os.path.join(ds_root, "manifest", "shard-1.jsonl")
    with open(path) as f:
        lines = f.read().splitlines()
    lines.insert(1, "{\"id\": 4, \"files\"")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match=r"shard-1\.jsonl:2: corrupt line"):
        open_dataset(ds_root)
    lines[1] = "{\"id\": -4}"
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match=r"shard-1\.jsonl:2: \"id\""):
        open_dataset(ds_root)


def test_unfinished_last_manifest_line_is_ignored(ds_root):
    path = os.path.join(ds_root, "manifest", "shard-0.jsonl")
    with open(path, "a") as f:
        f.write("{\"id\": 9, \"se")   # an append cut short: no newline
    with pytest.warns(UserWarning, match="unfinished"):
        ds = open_dataset(ds_root)
    assert ds.item_ids == COMPLETE


def test_missing_item_file_and_channel(ds_root):
    os.remove(os.path.join(ds_root, "items", "000002", "sharp.exr"))
    ds = open_dataset(ds_root)
    with pytest.raises(FileNotFoundError, match=r"000002.sharp\.exr"):
        ds[2]
    path = os.path.join(ds_root, "items", "000004", "psf.exr")
    write_exr(path, [("fish.Y", np.zeros((257, 257)))])
    with pytest.raises(ValueError, match=r"000004.psf\.exr: no channel centre\.Y"):
        ds[3]
    path = os.path.join(ds_root, "items", "000001", "blurred.exr")
    write_exr(path, [("R", np.zeros((3, 5))), ("G", np.zeros((3, 5)))])
    with pytest.raises(ValueError, match=r"000001.blurred\.exr: no channel B"):
        ds[1]
    with open(os.path.join(ds_root, "items", "000000", "labels.json"), "w") as f:
        f.write("{")
    with pytest.raises(ValueError, match=r"000000.labels\.json: not valid JSON"):
        ds[0]


def test_not_an_exr(tmp_path):
    path = tmp_path / "junk.exr"
    path.write_bytes(b"not an image")
    with pytest.raises(ValueError, match="junk.exr"):
        read_exr(path)
    with pytest.raises(FileNotFoundError, match="absent.exr"):
        read_exr(tmp_path / "absent.exr")


# --- read_exr / read_spectral ------------------------------------------------------------------
def test_read_exr_by_name_and_attributes(tmp_path):
    path = tmp_path / "a.exr"
    names = ["objectId", "Z", "B", "G", "R", "centre.Y", "A"]
    write_exr(path, [(n, np.full((2, 3), k + 1.0)) for k, n in enumerate(names)],
              attrs={"sweepSeed": "12345", "spectralLayoutVersion": "1.0"})
    channels, attrs = read_exr(path)
    assert sorted(channels) == sorted(names)
    for k, n in enumerate(names):
        assert channels[n].dtype == np.float32 and channels[n].shape == (2, 3)
        assert np.all(channels[n] == k + 1.0), n
    assert attrs["sweepSeed"] == "12345" and attrs["spectralLayoutVersion"] == "1.0"


def test_read_spectral_sorts_and_ignores_other_channels(tmp_path):
    path = tmp_path / "s.exr"
    nm = {"S0.830,000000nm": 830.0, "S0.360,000000nm": 360.0, "S0.1200,5nm": 1200.5,
          "S0.501.25nm": 501.25, "S0.0,95um": 950.0, "S0.412,125000nm": 412.125}
    other = ["R", "G", "B", "A", "S1.500,000000nm", "T.500,000000nm", "S0.foo"]
    y, x = np.mgrid[0:4, 0:5]
    chans = [(n, np.full((4, 5), v) + x + 10 * y) for n, v in nm.items()]
    chans += [(n, np.full((4, 5), -7.0)) for n in other]
    write_exr(path, chans[::-1])
    wl, cube = read_spectral(path)
    assert wl.dtype == np.float64 and cube.dtype == np.float32
    assert list(wl) == sorted(nm.values())
    assert cube.shape == (4, 5, len(nm))
    for k, w in enumerate(wl):
        np.testing.assert_allclose(cube[:, :, k], w + x + 10 * y, rtol=0, atol=1e-3)


def test_read_spectral_none(tmp_path):
    path = tmp_path / "rgb.exr"
    write_exr(path, [(n, np.zeros((2, 2))) for n in "RGBA"])
    with pytest.raises(ValueError, match=r"rgb\.exr: no spectral channel"):
        read_spectral(path)


def test_spectral_channel_names():
    assert spectral_wavelength_nm("S0.552,500000nm") == 552.5
    assert spectral_wavelength_nm("S0.552.5nm") == 552.5
    assert spectral_wavelength_nm("S0.400nm") == 400.0
    assert spectral_wavelength_nm("S0.0,5um") == 500.0
    assert abs(spectral_wavelength_nm("S0.5,99584916e14Hz") - 500.0) < 1e-6
    for n in ("R", "A", "S1.500,0nm", "S0.nm", "S0.500,0", "xS0.500nm", "S0.500,0nm.Y"):
        assert spectral_wavelength_nm(n) is None, n


# --- a real dataset ----------------------------------------------------------------------------
@pytest.mark.skipif(not os.environ.get("SWEEP_TEST_DATASET"),
                    reason="set SWEEP_TEST_DATASET to a dataset folder to test it")
def test_real_dataset():
    ds = open_dataset(os.environ["SWEEP_TEST_DATASET"], verify=True)
    assert len(ds) > 0, f"{ds.root}: no complete item"
    assert ds.info.get("schema", "sweep-dataset/1") == "sweep-dataset/1"
    n_spectral = None
    for k, item in enumerate(ds):
        i = item["id"]
        assert i == ds.item_ids[k]
        h, w, c = item["blurred"].shape
        assert c == 3 and item["sharp"].shape == (h, w, 3), i
        assert item["depth"].shape == (h, w) and item["object_id"].shape == (h, w), i
        assert item["object_id"].min() >= -1, i
        assert np.all(np.isfinite(item["blurred"])) and np.all(np.isfinite(item["sharp"])), i
        assert "centre" in item["psf"], i
        for name, p in item["psf"].items():
            assert p.shape == (257, 257), (i, name)
            assert abs(float(p.sum(dtype=np.float64)) - 1.0) < 1e-3, (i, name)
        assert isinstance(item["labels"], dict), i
        if "spectral" in item:
            nm, cube = item["spectral"]
            assert cube.shape[:2] == (h, w) and cube.shape[2] == len(nm), i
            assert np.all(np.diff(nm) > 0), i
            n_spectral = len(nm) if n_spectral is None else n_spectral
            assert len(nm) == n_spectral, i
