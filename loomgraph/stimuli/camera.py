"""A physical camera model for dim light: photon shot noise, read noise, quantisation.

A clean image (a stimulus, a photograph, a real clip) gives the scene's radiance as grey
levels.  The camera turns it into what a sensor would record in dim light:

1. expected photo-electrons per pixel ``λ = photons · L / white`` (``photons`` is the mean
   count collected where the clean image is at grey level ``white``);
2. shot noise: the count is ``Poisson(λ)``, independent per pixel, channel and frame;
3. read noise: ``+ Normal(0, read_noise)`` electrons;
4. the output stays on the input's scale, ``electrons · white / photons`` (so its mean is the
   clean image), then is rounded to whole levels and clipped to ``0 .. 2^bits − 1``
   (quantisation).

Fewer photons mean a noisier picture: the signal-to-noise ratio at ``white`` is about
``sqrt(photons)``.  Darken the clean image first (:func:`loomgraph.stimuli.dim_light`, the
thesis' gamma curve) to model a dim scene recorded without extra gain.  Every draw comes from
``seed``, so a result is reproducible.
"""

from __future__ import annotations

import numpy as np

from .gamma import dim_light


def camera(frames: np.ndarray, *, photons: float, read_noise: float = 1.0,
           white: float = 255.0, bits: int = 8, seed: int = 0) -> np.ndarray:
    """Record ``frames`` (any shape, grey levels) with the camera model; float32 whole levels.

    ``photons``: mean photo-electrons at grey level ``white`` (> 0); ``read_noise``: standard
    deviation of the Gaussian read noise in electrons (>= 0); ``bits``: output bit depth
    (levels ``0 .. 2^bits − 1``).
    """
    if not np.isfinite(photons) or photons <= 0:
        raise ValueError(f"photons must be a positive number, got {photons!r}")
    if not np.isfinite(read_noise) or read_noise < 0:
        raise ValueError(f"read_noise must be a number >= 0 electrons, got {read_noise!r}")
    if not np.isfinite(white) or white <= 0:
        raise ValueError(f"white must be a positive grey level, got {white!r}")
    if not isinstance(bits, (int, np.integer)) or not 1 <= bits <= 16:
        raise ValueError(f"bits must be a whole number 1..16, got {bits!r}")
    clean = np.clip(np.asarray(frames, np.float64), 0.0, None)
    rng = np.random.default_rng(seed)
    expected = clean * (photons / white)
    electrons = rng.poisson(expected).astype(np.float64)
    if read_noise > 0:
        electrons += rng.normal(0.0, read_noise, size=electrons.shape)
    levels = np.floor(electrons * (white / photons) + 0.5)
    np.clip(levels, 0.0, float(2 ** bits - 1), out=levels)
    return np.ascontiguousarray(levels, dtype=np.float32)


def darken_and_record(frames: np.ndarray, *, peak: float, gamma: float = 1.0,
                      photons: float | None = None, read_noise: float = 1.0,
                      seed: int = 0) -> np.ndarray:
    """The thesis' gamma darkening to ``peak`` (5.2.4), then, if ``photons`` is given, the
    camera with ``photons`` photo-electrons at that peak."""
    dark = dim_light(frames, peak, gamma)
    if photons is None:
        return dark
    return camera(dark, photons=photons, read_noise=read_noise, white=peak, seed=seed)
