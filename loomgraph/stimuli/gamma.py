"""The thesis' gamma darkening of grey levels (thesis 5.2.4): ``peak * (L / 255) ** gamma``.

Used by the dim-light stimuli (:mod:`loomgraph.stimuli.dim`) and the camera model
(:mod:`loomgraph.stimuli.camera`).
"""

from __future__ import annotations

import numpy as np


def dim_light(frames: np.ndarray, peak: float, gamma: float = 1.0) -> np.ndarray:
    """Map grey levels 0..255 to 0..peak through a gamma curve: peak * (L / 255) ** gamma."""
    if not (0 < peak <= 255) or not (gamma > 0):
        raise ValueError(f"need 0 < peak <= 255 and gamma > 0, got peak={peak!r}, "
                         f"gamma={gamma!r}")
    frames = np.clip(np.asarray(frames, dtype=np.float32), 0.0, 255.0)
    out = np.float32(peak) * (frames / np.float32(255.0)) ** np.float32(gamma)
    return np.ascontiguousarray(out, dtype=np.float32)


def fade_light(frames: np.ndarray, start_peak: float = 255.0, end_peak: float = 12.0,
               gamma: float = 1.0) -> np.ndarray:
    """Dusk: darken frame t with the gamma curve to a peak that moves linearly from
    ``start_peak`` (first frame) to ``end_peak`` (last frame) — a day clip fading into night."""
    frames = np.asarray(frames, dtype=np.float32)
    peaks = np.linspace(start_peak, end_peak, len(frames))
    return np.ascontiguousarray(np.stack([dim_light(f, p, gamma) for f, p in zip(frames, peaks)]),
                                dtype=np.float32)
