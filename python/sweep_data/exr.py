"""EXR reading for Sweep datasets, through OpenImageIO.

Channels are always looked up by name: OpenEXR stores channels sorted by name and OpenImageIO
reorders some of them (R, G, B, A first), so a channel's index says nothing.
"""

import os
import re

import numpy as np
import OpenImageIO as oiio

__all__ = ["read_exr", "read_spectral", "spectral_wavelength_nm"]

# Fichet, Pacanowski and Wilkie, "An OpenEXR Layout for Spectral Images", JCGT 10(3), 2021:
# emissive Stokes component 0 is "S0." + wavelength + unit. The decimal mark is a comma (OpenEXR
# reads the last '.' of a name as a layer separator); a dot is accepted too.
_SPECTRAL = re.compile(
    r"^S0\.(?P<value>[0-9]+(?:[.,][0-9]*)?(?:[eE][+-]?[0-9]+)?)(?P<unit>nm|um|Hz)$")
_SPEED_OF_LIGHT = 299792458.0  # m/s


def spectral_wavelength_nm(name):
    """The wavelength in nm of an emissive spectral channel name ('S0.552,500000nm' -> 552.5),
    or None when the name is not one (R, G, B, A, Z, S1.*, T.*, ...)."""
    m = _SPECTRAL.match(name)
    if m is None:
        return None
    value = float(m.group("value").replace(",", "."))
    unit = m.group("unit")
    if unit == "nm":
        return value
    if unit == "um":
        return value * 1e3
    if value <= 0.0:  # Hz
        return None
    return _SPEED_OF_LIGHT / value * 1e9


def _open(path):
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{path}: no such file")
    inp = oiio.ImageInput.open(path)
    if inp is None:
        raise ValueError(f"{path}: cannot read as an image: {oiio.geterror()}")
    return path, inp


def _attributes(spec):
    attrs = {}
    for a in spec.extra_attribs:
        value = a.value
        if isinstance(value, np.ndarray):
            value = value.tolist()
        attrs[a.name] = value
    return attrs


def _read(path):
    """(channel names, float32 HxWxC array, header attributes)."""
    path, inp = _open(path)
    try:
        spec = inp.spec()
        names = list(spec.channelnames)
        pixels = inp.read_image(0, 0, 0, spec.nchannels, oiio.FLOAT)
        if pixels is None:
            raise ValueError(f"{path}: cannot read the pixels: {inp.geterror() or oiio.geterror()}")
        attrs = _attributes(spec)
    finally:
        inp.close()
    pixels = np.asarray(pixels, dtype=np.float32)
    if pixels.ndim == 2:  # one channel
        pixels = pixels[:, :, None]
    if pixels.shape != (spec.height, spec.width, spec.nchannels):
        raise ValueError(f"{path}: unexpected pixel array of shape {pixels.shape} for a "
                         f"{spec.width} x {spec.height} image of {spec.nchannels} channels")
    if len(set(names)) != len(names):
        raise ValueError(f"{path}: duplicate channel names {names}")
    return names, pixels, attrs


def read_exr(path):
    """Read an EXR file (first part): ({channel name: float32 HxW array}, {attribute: value}).

    Every channel is converted to float32 (half and uint channels included). The attributes are
    the header's extra attributes as OpenImageIO names them (e.g. 'compression',
    'spectralLayoutVersion', custom ones under their own names)."""
    names, pixels, attrs = _read(path)
    channels = {n: np.ascontiguousarray(pixels[:, :, i]) for i, n in enumerate(names)}
    return channels, attrs


def _spectral_from(path, names, pixels):
    found = []
    for i, n in enumerate(names):
        nm = spectral_wavelength_nm(n)
        if nm is not None:
            found.append((nm, i, n))
    if not found:
        raise ValueError(f"{os.fspath(path)}: no spectral channel (S0.<wavelength>nm) among "
                         f"{names}")
    found.sort()
    for (a, _, na), (b, _, nb) in zip(found, found[1:]):
        if a == b:
            raise ValueError(f"{os.fspath(path)}: channels {na!r} and {nb!r} are the same "
                             f"wavelength {a} nm")
    wavelengths = np.array([f[0] for f in found], dtype=np.float64)
    cube = np.ascontiguousarray(pixels[:, :, [f[1] for f in found]], dtype=np.float32)
    return wavelengths, cube


def read_spectral(path):
    """The emissive spectral channels of an EXR file (Fichet et al. 2021 layout, 'S0.' channels):
    (wavelengths in nm, float64, ascending; float32 HxWxN array in the same order).
    Non-spectral channels (R, G, B, A, ...) are ignored; ValueError if there is no spectral
    channel."""
    names, pixels, _ = _read(path)
    return _spectral_from(path, names, pixels)
