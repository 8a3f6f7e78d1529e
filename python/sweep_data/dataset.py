"""Reader of the blur datasets written by `sweep dataset` (layout: docs/dataset.md)."""

import json
import operator
import os
import re
import warnings

import numpy as np

from .exr import _read, _spectral_from, spectral_wavelength_nm

__all__ = ["Dataset", "open_dataset", "ITEM_FILES"]

SCHEMA = "sweep-dataset/1"
ITEM_FILES = ("blurred.exr", "sharp.exr", "psf.exr", "labels.json")
_SHARD_FILE = re.compile(r"^shard-([0-9]+)\.jsonl$")


def _item_folder_name(item_id):
    return f"{item_id:06d}"


def _read_json(path):
    try:
        with open(path, "r", encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: missing") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise ValueError(f"{path}: not valid JSON: {e}") from None


def _read_jsonl(path):
    """[(line number, object)] of a JSON-lines file. Blank lines are skipped. A corrupt line is a
    ValueError naming the file and line, except a last line without its newline (an append in
    progress or cut by a crash), which is skipped with a warning."""
    with open(path, "rb") as f:
        data = f.read()
    lines = data.split(b"\n")
    out = []
    for n, raw in enumerate(lines, start=1):
        if not raw.strip():
            continue
        try:
            obj = json.loads(raw.decode("utf-8"))
            if not isinstance(obj, dict):
                raise ValueError("not a JSON object")
        except (ValueError, UnicodeDecodeError) as e:
            if n == len(lines):  # no newline after it: unfinished
                warnings.warn(f"{path}:{n}: ignoring an unfinished last line ({e})")
                continue
            raise ValueError(f"{path}:{n}: corrupt line: {e}") from None
        out.append((n, obj))
    return out


def _int_id(value, where):
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ValueError(f"{where}: \"id\" must be a non-negative integer, got {value!r}")
    return value


class Dataset:
    """The complete items of a Sweep dataset (or a view of them: `shard`, slices), sorted by id.

    `ds[i]` loads the i-th item as a dict (see `load`); `len(ds)`, iteration, `ds.item_ids`,
    `ds.info` (dataset.json), `ds.shard(rank, world)`."""

    def __init__(self, root, info, manifest, item_ids):
        self.root = root
        self.info = info
        self._manifest = manifest  # id -> manifest line (shared by views)
        self._ids = list(item_ids)
        self._plan = None

    # --- the collection -------------------------------------------------------------------------
    def __len__(self):
        return len(self._ids)

    def __getitem__(self, index):
        if isinstance(index, slice):
            return Dataset(self.root, self.info, self._manifest, self._ids[index])
        i = operator.index(index)
        n = len(self._ids)
        if i < -n or i >= n:
            raise IndexError(f"item index {i} out of range for a dataset of {n} items")
        return self.load(self._ids[i])

    def __iter__(self):
        for item_id in self._ids:
            yield self.load(item_id)

    def __repr__(self):
        return f"<sweep_data.Dataset {self.root!r}: {len(self._ids)} complete items>"

    @property
    def item_ids(self):
        """The ids of the items of this dataset (view), ascending."""
        return list(self._ids)

    def shard(self, rank, world):
        """The view of the items at positions p with p % world == rank (data-parallel training:
        the `world` shards are disjoint and together hold every item)."""
        for name, v in (("rank", rank), ("world", world)):
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
                raise TypeError(f"shard: {name} must be an integer, got {v!r}")
        rank, world = int(rank), int(world)
        if world < 1:
            raise ValueError(f"shard: world must be at least 1, got {world}")
        if not 0 <= rank < world:
            raise ValueError(f"shard: rank must be in [0, {world}), got {rank}")
        return Dataset(self.root, self.info, self._manifest, self._ids[rank::world])

    # --- one item -------------------------------------------------------------------------------
    def item_dir(self, item_id):
        return os.path.join(self.root, "items", _item_folder_name(item_id))

    def manifest_entry(self, item_id):
        """The manifest line of a complete item (dict: id, seed, files, seconds, host)."""
        return self._manifest[item_id]

    def load(self, item_id):
        """Load a complete item by id:
        {"id", "blurred" (float32 HxWx3 R,G,B), "sharp" (float32 HxWx3), "depth" (float32 HxW, Z of
        sharp.exr), "object_id" (int32 HxW, -1 on a miss), "psf" ({name: float32 257x257}, "centre"
        included), "labels" (labels.json), and "spectral" (wavelengths in nm ascending, float32
        HxWxN) when blurred.exr has spectral channels}."""
        if item_id not in self._manifest:
            raise KeyError(f"{self.root}: item {item_id} is not a complete item")
        d = self.item_dir(item_id)
        item = {"id": item_id}

        path = os.path.join(d, "blurred.exr")
        names, px, _ = _read(path)
        item["blurred"] = _stack(path, names, px, ("R", "G", "B"))
        if any(spectral_wavelength_nm(n) is not None for n in names):
            item["spectral"] = _spectral_from(path, names, px)

        path = os.path.join(d, "sharp.exr")
        names, px, _ = _read(path)
        item["sharp"] = _stack(path, names, px, ("R", "G", "B"))
        item["depth"] = _stack(path, names, px, ("Z",))[:, :, 0].copy()
        ids = _stack(path, names, px, ("objectId",))[:, :, 0]
        rounded = np.rint(ids)
        if not np.all(rounded == ids) or np.any(rounded < -1) or np.any(rounded > 2**31 - 1):
            raise ValueError(f"{path}: channel objectId holds values that are not object ids "
                             f"(integers >= -1)")
        item["object_id"] = rounded.astype(np.int32)

        path = os.path.join(d, "psf.exr")
        names, px, _ = _read(path)
        psf = {n[:-2]: np.ascontiguousarray(px[:, :, i])
               for i, n in enumerate(names) if n.endswith(".Y") and len(n) > 2}
        if "centre" not in psf:
            raise ValueError(f"{path}: no channel centre.Y (channels: {', '.join(names)})")
        item["psf"] = psf

        path = os.path.join(d, "labels.json")
        labels = _read_json(path)
        if not isinstance(labels, dict):
            raise ValueError(f"{path}: expected a JSON object")
        item["labels"] = labels
        return item

    # --- the rest of the folder -----------------------------------------------------------------
    @property
    def plan(self):
        """plan.jsonl as {id: line} (every planned item, finished or not); read on first use."""
        if self._plan is None:
            path = os.path.join(self.root, "plan.jsonl")
            if not os.path.isfile(path):
                raise FileNotFoundError(f"{path}: missing")
            plan = {}
            for n, obj in _read_jsonl(path):
                plan[_int_id(obj.get("id"), f"{path}:{n}")] = obj
            self._plan = plan
        return self._plan

    def verify_sizes(self):
        """Check that every file of every item of this view is present with the byte size its
        manifest line gives (no checksums: `sweep dataset verify` checks xxh64). Raises ValueError
        listing the problems."""
        problems = []
        for item_id in self._ids:
            d = self.item_dir(item_id)
            files = self._manifest[item_id].get("files")
            if not isinstance(files, dict):
                problems.append(f"manifest line of item {item_id}: no \"files\" object")
                continue
            for name in ITEM_FILES:
                if name not in files:
                    problems.append(f"manifest line of item {item_id}: {name} not listed")
            for name, entry in files.items():
                parts = name.replace("\\", "/").split("/")
                if os.path.isabs(name) or ".." in parts:
                    problems.append(f"manifest line of item {item_id}: bad file name {name!r}")
                    continue
                path = os.path.join(d, name)
                size = entry.get("bytes") if isinstance(entry, dict) else None
                if isinstance(size, bool) or not isinstance(size, int):
                    problems.append(f"manifest line of item {item_id}: {name}: no integer "
                                    f"\"bytes\"")
                elif not os.path.isfile(path):
                    problems.append(f"{path}: missing")
                elif os.path.getsize(path) != size:
                    problems.append(f"{path}: {os.path.getsize(path)} bytes, the manifest says "
                                    f"{size}")
        if problems:
            shown = "\n  ".join(problems[:20])
            more = f"\n  ... and {len(problems) - 20} more" if len(problems) > 20 else ""
            raise ValueError(f"{self.root}: {len(problems)} problem(s) against the manifest:\n  "
                             f"{shown}{more}")


def _stack(path, names, px, wanted):
    index = {n: i for i, n in enumerate(names)}
    missing = [w for w in wanted if w not in index]
    if missing:
        raise ValueError(f"{path}: no channel {', '.join(missing)} "
                         f"(channels: {', '.join(names)})")
    return np.ascontiguousarray(px[:, :, [index[w] for w in wanted]], dtype=np.float32)


def open_dataset(path, verify=False):
    """Open a Sweep dataset folder (or its dataset.json). The items are the complete ones: a line
    in some manifest/shard-*.jsonl and a folder items/<id:06d>/, sorted by id. With verify=True,
    every file's byte size is checked against the manifest (ValueError listing mismatches)."""
    root = os.fspath(path)
    if os.path.basename(root) == "dataset.json" and os.path.isfile(root):
        root = os.path.dirname(root) or "."
    if not os.path.isdir(root):
        raise FileNotFoundError(f"{root}: no such dataset folder")
    info_path = os.path.join(root, "dataset.json")
    if not os.path.isfile(info_path):
        raise FileNotFoundError(f"{info_path}: missing (not a sweep dataset folder?)")
    info = _read_json(info_path)
    if not isinstance(info, dict):
        raise ValueError(f"{info_path}: expected a JSON object")
    schema = info.get("schema")
    if schema is not None and schema != SCHEMA:
        raise ValueError(f"{info_path}: schema {schema!r}, this reader reads {SCHEMA!r}")

    manifest = {}
    mdir = os.path.join(root, "manifest")
    if os.path.isdir(mdir):
        for fname in sorted(os.listdir(mdir)):
            if not _SHARD_FILE.match(fname):
                continue
            mpath = os.path.join(mdir, fname)
            for n, obj in _read_jsonl(mpath):
                item_id = _int_id(obj.get("id"), f"{mpath}:{n}")
                manifest[item_id] = obj  # a repeated line: the last one
    idir = os.path.join(root, "items")
    folders = set(os.listdir(idir)) if os.path.isdir(idir) else set()
    ids = sorted(i for i in manifest
                 if _item_folder_name(i) in folders
                 and os.path.isdir(os.path.join(idir, _item_folder_name(i))))
    ds = Dataset(root, info, {i: manifest[i] for i in ids}, ids)
    if verify:
        ds.verify_sizes()
    return ds
