"""Ground-truth motion-cue maps of a synthetic sequence (thesis 5.2.4, Fig. 5.11).

The thesis takes the ground truth of the dim and very dim sequences from the same motion under
normal light: the real motion trajectory over a five-frame interval (at 120 fps).  Here a
pixel is a true motion cue at frame t when the noise-free normal-light sequence changed there
(by more than ``threshold`` grey levels between consecutive frames) in any of the ``window``
frame steps ending at t:

    G_t(x) = OR_{k=0}^{window−1} |L(t−k) − L(t−k−1)|(x) > threshold,   with t − k ≥ 1.
"""

from __future__ import annotations

import numpy as np


def motion_ground_truth(normal: np.ndarray, window: int = 5, threshold: float = 1.0) -> np.ndarray:
    """(T, H, W) bool motion-cue maps of the (T, H, W) normal-light sequence ``normal``."""
    frames = np.asarray(normal, np.float32)
    if frames.ndim != 3:
        raise ValueError(f"need a (T, H, W) sequence, got shape {frames.shape}")
    if window < 1:
        raise ValueError(f"window must be at least 1 frame, got {window}")
    moved = np.zeros(frames.shape, bool)
    moved[1:] = np.abs(np.diff(frames, axis=0)) > threshold
    truth = moved.copy()
    for k in range(1, window):
        truth[k:] |= moved[:-k]
    return truth
