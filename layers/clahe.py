"""CLAHE on the L channel of CIE LAB (thesis 2.4.1.3, §4.2.1; Zuiderveld 1994)."""

from __future__ import annotations

import cv2
import numpy as np

from loomgraph import Layer, LayerParams, Port, param


def opencv_clip_limit(matlab_clip: float, tile_pixels: int, bins: int = 256) -> float:
    """MATLAB ``adapthisteq``'s normalised ClipLimit as OpenCV's clipLimit.

    MATLAB clips each tile histogram at ``ceil(N/B) + round(c · (N − ceil(N/B)))`` counts
    (N pixels per tile, B bins, c the normalised limit); OpenCV clips at ``clipLimit · N/B``.
    """
    floor_count = np.ceil(tile_pixels / bins)
    counts = floor_count + np.round(matlab_clip * (tile_pixels - floor_count))
    return float(max(counts / (tile_pixels / bins), 1.0))


def clahe_lightness(rgb: np.ndarray, clip_limit: float, tiles: int) -> np.ndarray:
    """Equalise the L channel of LAB with CLAHE; returns float32 RGB 0..255."""
    image = np.clip(np.rint(rgb), 0, 255).astype(np.uint8)
    lab = cv2.cvtColor(image, cv2.COLOR_RGB2LAB)
    h, w = lab.shape[:2]
    tiles_y, tiles_x = min(tiles, h), min(tiles, w)
    tile_pixels = max(1, (h // tiles_y) * (w // tiles_x))
    clahe = cv2.createCLAHE(clipLimit=opencv_clip_limit(clip_limit, tile_pixels),
                            tileGridSize=(tiles_x, tiles_y))
    lab[..., 0] = clahe.apply(np.ascontiguousarray(lab[..., 0]))
    return cv2.cvtColor(lab, cv2.COLOR_LAB2RGB).astype(np.float32)


def clahe_kernel(rgb, enhanced, clip_limit, tiles):
    enhanced[...] = clahe_lightness(rgb, clip_limit, tiles)


class Clahe(Layer):
    """CLAHE low-light enhancement on the lightness channel (thesis 2.4.1.3 and §4.2.1).

    The image goes from RGB to CIE LAB, its L channel is equalised by contrast-limited
    adaptive histogram equalisation (OpenCV's CLAHE: ``tiles × tiles`` tile histograms
    clipped at the limit, the excess redistributed, bilinear blending between tiles), and
    LAB goes back to RGB — the thesis' MATLAB ``adapthisteq`` on L.  ``clip_limit`` is in
    MATLAB's normalised units (default 0.01, ``adapthisteq``'s default; chapter 5 used a
    larger one) and converted to OpenCV's.  A library-calling (plain Python) kernel.
    """

    name = "clahe"
    inputs = {"rgb": Port("rgb", "colour image, 0..255")}
    outputs = {"enhanced": Port("rgb", "enhanced colour image, 0..255")}

    class Params(LayerParams):
        clip_limit: float = param(0.01, ge=0, le=1, choice=True,
                                  doc="MATLAB-normalised contrast limit [choice: 0.01, the "
                                      "adapthisteq default]")
        tiles: int = param(8, ge=1, le=64, doc="tiles per side (adapthisteq NumTiles 8 × 8)")

    @staticmethod
    def constants(params, context):
        return (float(params.clip_limit), int(params.tiles))

    @classmethod
    def scratch_bytes(cls, params, context):
        # the most at once: the rounded and the clipped float32 colour copies (12 + 12 bytes
        # a pixel) before the uint8 image is made; later the uint8 image and LAB (3 + 3) and
        # the float32 result (12); OpenCV's CLAHE keeps only its tiles' tables
        return 24 * context.n_cell

    kernel = clahe_kernel
