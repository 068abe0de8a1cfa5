"""A synthetic zoom of a photograph: the known answer for the expansion detectors."""

import cv2
import numpy as np
from skimage import data


def photo(h=96, w=128) -> np.ndarray:
    return cv2.resize(data.camera(), (w, h), interpolation=cv2.INTER_AREA).astype(np.float32)


def zoom(image: np.ndarray, s: float) -> np.ndarray:
    """``image`` magnified by ``s`` about its centre (what an approach by 1 − 1/s looks like)."""
    h, w = image.shape
    m = cv2.getRotationMatrix2D(((w - 1) / 2, (h - 1) / 2), 0, s)
    return cv2.warpAffine(image, m, (w, h), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT)
