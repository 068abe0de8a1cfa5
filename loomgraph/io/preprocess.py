"""Turning raw frames into what a graph consumes: checked float32 grey or RGB
images at the requested size.

One conversion path serves a stream of frames (:func:`preprocess`) and an
array converted a block at a time (:func:`preprocess_blocks`): the value checks
are :func:`_check_values` and the recolouring and resizing :func:`_convert_frame`
in both, so the two give the same values, errors and warnings.  Resizing uses
``cv2.INTER_AREA`` when neither dimension grows and ``cv2.INTER_LINEAR`` when
either grows.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Iterator

import numpy as np

from loomgraph.model.errors import InputError

ALLOWED_DTYPES = "uint8 (0..255) or float (0..255)"
_COLOURS = {"grey": "grey", "gray": "grey", "rgb": "rgb"}


def preprocess(frames: Iterable[np.ndarray], *, size: tuple[int, int] | None,
               colour: str = "grey", source_name: str = "input") -> Iterator[np.ndarray]:
    """Validate raw frames and convert them to what a graph consumes.

    Each frame must be a numpy array shaped ``(H, W)`` (grey) or ``(H, W, 3)``
    (RGB) with dtype ``uint8`` or float.  Float frames are taken to be on the
    0..255 scale already and are not rescaled.  Every frame must have the same
    H and W as the first and must not contain NaN or infinity.

    ``colour="grey"`` turns RGB frames into luma (0.299 R + 0.587 G + 0.114 B)
    and yields ``(H, W)`` frames; ``colour="rgb"`` yields ``(H, W, 3)`` frames,
    replicating grey input into three channels.  ``size=(H, W)`` resizes each
    frame (``INTER_AREA`` when neither dimension grows, ``INTER_LINEAR``
    otherwise); None keeps the input size.

    Yields C-contiguous float32 arrays the caller owns, one per input frame.
    ``source_name`` is used in error messages.  Arguments are checked at call
    time; frames are checked as they are consumed.  Any problem raises
    :class:`InputError` naming the input and the frame index.
    """
    target, mode = _conversion(size, colour)
    return _preprocess(frames, target, mode, source_name)


def _conversion(size, colour) -> tuple[tuple[int, int] | None, str]:
    """The checked target size (None: keep) and colour mode ('grey' or 'rgb')."""
    mode = _COLOURS.get(colour.lower() if isinstance(colour, str) else colour)
    if mode is None:
        raise InputError(f"unknown colour mode {colour!r}; use 'grey' or 'rgb'")
    return _check_size(size), mode


def _check_size(size) -> tuple[int, int] | None:
    if size is None:
        return None
    try:
        h, w = size
        ok = all(float(v) == int(v) and int(v) > 0 for v in (h, w))
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise InputError(f"invalid frame size {size!r}; give (height, width) as two positive "
                         f"whole numbers, e.g. 96x128")
    return int(h), int(w)


def _preprocess(frames: Iterable[np.ndarray], target: tuple[int, int] | None, mode: str,
                source_name: str) -> Iterator[np.ndarray]:
    first_shape: tuple[int, int] | None = None
    count = 0
    warned: list[str] = []
    for index, frame in enumerate(frames):
        count += 1
        if not isinstance(frame, np.ndarray):
            raise InputError(f"{source_name}: frame {index} is a {type(frame).__name__}, not a "
                             f"numpy array")
        where = f"{source_name}: frame {index}"
        if frame.ndim not in (2, 3) or (frame.ndim == 3 and frame.shape[2] != 3):
            raise InputError(f"{where} has shape {frame.shape}; frames must be (H, W) grey or "
                             f"(H, W, 3) RGB")
        if frame.dtype != np.uint8 and not (frame.dtype.kind == "f" and frame.dtype.itemsize <= 8):
            raise InputError(f"{where} has unsupported dtype {frame.dtype}; convert the frames "
                             f"to {ALLOWED_DTYPES}")
        if frame.shape[0] == 0 or frame.shape[1] == 0:
            raise InputError(f"{where} is empty (shape {frame.shape}); frames must be at least 1x1")
        shape = (int(frame.shape[0]), int(frame.shape[1]))
        if first_shape is None:
            first_shape = shape
        elif shape != first_shape:
            raise InputError(f"{where} is {shape[0]}x{shape[1]} but frame 0 is "
                             f"{first_shape[0]}x{first_shape[1]}; all frames must have the same size")

        if frame.dtype.kind == "f":
            _check_values(frame[None], index, source_name, warned)
        yield _convert_frame(frame, target, mode)
    if count == 0:
        raise InputError(f"{source_name} contains no frames; give an input with at least one frame")


_FLOAT32_MAX = float(np.finfo(np.float32).max)
_LEVEL_SLACK = 1e-3           # grey levels a float frame may overshoot 0..255 unwarned


def _beyond_float32(frame: np.ndarray) -> bool:
    """True when a finite float64 frame would overflow to inf as float32 (fuzzing found it)."""
    return frame.dtype.itemsize > 4 and bool(np.abs(frame).max() > _FLOAT32_MAX)


def preprocess_blocks(array: np.ndarray, *, size: tuple[int, int] | None, colour: str = "grey",
                      source_name: str = "input", block: int = 256,
                      keep_uint8: bool = False) -> Iterator[np.ndarray]:
    """:func:`preprocess` for a whole array of frames, a block of frames at a time.

    ``array`` is shaped ``(T, H, W)`` or ``(T, H, W, 3)``.  Yields C-contiguous
    float32 arrays of up to ``block`` frames, with exactly the values (and the
    errors and warnings) that :func:`preprocess` gives frame by frame.  Checks
    and conversions run once per block, and a float32 array that needs no
    conversion is passed on as views, without a copy; do not write into the
    yielded blocks.  With ``keep_uint8``, uint8 frames that need no other
    conversion are passed on as uint8 (the caller converts them; the values are
    the same).
    """
    target, mode = _conversion(size, colour)
    if not isinstance(array, np.ndarray) or array.ndim not in (3, 4) or \
            (array.ndim == 4 and array.shape[3] != 3) or array.shape[0] == 0 or \
            array.shape[1] == 0 or array.shape[2] == 0 or not (
                array.dtype == np.uint8 or (array.dtype.kind == "f" and array.dtype.itemsize <= 8)):
        # let the frame-by-frame path raise its exact message
        frames = array if isinstance(array, np.ndarray) and array.ndim >= 1 else []
        for frame in _preprocess(iter(frames), target, mode, source_name):
            yield frame[None]
        return
    return_shape = (int(array.shape[1]), int(array.shape[2]))
    block = max(1, int(block))
    warned: list[str] = []
    for start in range(0, array.shape[0], block):
        chunk = array[start:start + block]
        if chunk.dtype.kind == "f":
            _check_values(chunk, start, source_name, warned)
        recolour = (mode == "grey" and chunk.ndim == 4) or (mode == "rgb" and chunk.ndim == 3)
        resize = target is not None and target != return_shape
        if not recolour and not resize:
            keep = keep_uint8 and chunk.dtype == np.uint8
            yield np.ascontiguousarray(chunk, dtype=None if keep else np.float32)
            continue
        yield _convert_block(chunk, target, mode)


def _convert_block(chunk: np.ndarray, target, mode: str) -> np.ndarray:
    """:func:`_convert_frame` for every frame of a block of checked frames."""
    out = None
    for i, frame in enumerate(chunk):
        image = _convert_frame(frame, target, mode)
        if out is None:
            out = np.empty((len(chunk),) + image.shape, np.float32)
        out[i] = image
    return out


def _check_values(chunk: np.ndarray, start: int, source_name: str, warned: list[str]) -> None:
    """The value checks of float frames ``chunk`` (frames ``start``, ``start + 1`` …):
    NaN or infinity and the float32 range are errors naming the first bad frame; frame 0
    within 0..1 is a warning, and so are levels below 0 or above 255 (once a run: ``warned``
    records the warnings given).  One path for single frames and for blocks."""
    finite = np.isfinite(chunk).reshape(len(chunk), -1).all(axis=1)
    if not finite.all():
        index = start + int(np.flatnonzero(~finite)[0])
        raise InputError(f"{source_name}: frame {index} contains NaN or infinite values; "
                         f"replace them (e.g. numpy.nan_to_num) before running")
    if chunk.dtype.itemsize > 4:
        beyond = [i for i, frame in enumerate(chunk) if _beyond_float32(frame)]
        if beyond:
            raise InputError(f"{source_name}: frame {start + beyond[0]} holds values "
                             f"beyond the float32 range (|x| > {_FLOAT32_MAX:.3g}); "
                             f"frames are grey levels 0..255")
    if start == 0:
        first = chunk[0]
        peak = float(np.max(first))
        if 0.0 < peak <= 1.0 and float(np.min(first)) >= 0.0:
            # stacklevel 3: the caller of the generator that checks (as before the split)
            warnings.warn(f"{source_name}: float frames lie within 0..1 but loomgraph "
                          f"expects 0..255; multiply them by 255 if that was not "
                          f"intended", stacklevel=3)
    if "range" not in warned:
        flat = chunk.reshape(len(chunk), -1)
        low, high = flat.min(axis=1), flat.max(axis=1)
        # a thousandth of a grey level of slack: float rounding in resampling, not content
        outside = (low < -_LEVEL_SLACK) | (high > 255.0 + _LEVEL_SLACK)
        if outside.any():
            warned.append("range")
            first = int(np.flatnonzero(outside)[0])
            warnings.warn(f"{source_name}: frame {start + first} holds grey levels from "
                          f"{float(low[first]):.6g} to {float(high[first]):.6g}, outside the "
                          f"0..255 loomgraph expects; layers that need grey levels (the "
                          f"enhancers, the flow and feature detectors) clip them to 0..255: "
                          f"rescale the frames if that was not intended", stacklevel=3)


def _convert_frame(frame: np.ndarray, target, mode: str) -> np.ndarray:
    """One checked frame as a fresh C-contiguous float32 image: recoloured to ``mode``
    (grey or rgb) and resized to ``target`` (area interpolation, linear to grow)."""
    import cv2

    image = np.array(frame, dtype=np.float32, order="C")  # always a fresh, owned copy
    if mode == "grey" and image.ndim == 3:
        image = cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
    elif mode == "rgb" and image.ndim == 2:
        image = cv2.cvtColor(image, cv2.COLOR_GRAY2RGB)
    shape = (int(frame.shape[0]), int(frame.shape[1]))
    if target is not None and target != shape:
        grows = target[0] > shape[0] or target[1] > shape[1]
        interpolation = cv2.INTER_LINEAR if grows else cv2.INTER_AREA
        image = cv2.resize(image, (target[1], target[0]), interpolation=interpolation)
    return np.ascontiguousarray(image, dtype=np.float32)
