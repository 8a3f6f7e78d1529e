"""Pure-Python reader of Sweep's EXR blur datasets (`sweep dataset`, layout in docs/dataset.md).

    import sweep_data
    ds = sweep_data.open_dataset("DS")
    item = ds[0]            # dict: id, blurred, sharp, depth, object_id, psf, labels (+ spectral)
    mine = ds.shard(rank, world)
"""

from .dataset import ITEM_FILES, Dataset, open_dataset
from .exr import read_exr, read_spectral, spectral_wavelength_nm

__all__ = ["Dataset", "ITEM_FILES", "open_dataset", "read_exr", "read_spectral",
           "spectral_wavelength_nm"]
