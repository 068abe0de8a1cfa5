"""OpenCV's CLAHE on the L channel of LAB: the side-by-side rival of dark adaptation; and one
``cv2.LUT`` pass, its floor (one read and one write of the image's bytes).

MODELS.md §8: "CLAHE on the L channel of LAB".  The clip limit and tile grid
are OpenCV's usual 2.0 and 8 × 8.  It works on uint8 RGB images, its natural
input; the dark-adaptation graph is given the same uint8 images.
"""

from __future__ import annotations

import numpy as np


def enhance(rgb: np.ndarray, clip_limit: float = 2.0, tiles: int = 8) -> np.ndarray:
    """CLAHE-enhance one uint8 RGB image (H, W, 3)."""
    import cv2

    lab = cv2.cvtColor(rgb, cv2.COLOR_RGB2LAB)
    lightness, a, b = cv2.split(lab)
    lightness = cv2.createCLAHE(clipLimit=clip_limit, tileGridSize=(tiles, tiles)).apply(lightness)
    return cv2.cvtColor(cv2.merge((lightness, a, b)), cv2.COLOR_LAB2RGB)


def run(images: np.ndarray) -> list[np.ndarray]:
    """Enhance every image of a (T, H, W, 3) uint8 array."""
    return [enhance(np.ascontiguousarray(image)) for image in images]


_IDENTITY = np.arange(256, dtype=np.uint8)


def lut_pass(images: np.ndarray) -> list[np.ndarray]:
    """One ``cv2.LUT`` pass over every image of a (T, H, W, 3) uint8 array: what one
    256-entry lookup per byte costs, the least any per-pixel enhancer can take."""
    import cv2

    return [cv2.LUT(np.ascontiguousarray(image), _IDENTITY) for image in images]
