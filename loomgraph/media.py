"""Opening inputs as a stream of frames.

:func:`open_source` turns whatever the user named on the command line (or passed
from Python) into a :class:`FrameSource`: an iterable of raw frames plus the few
facts known about them up front (name, native frame rate, frame count).
:func:`preprocess` then validates each raw frame and turns it into the float32
greyscale (or RGB) image, at the requested size, that a graph consumes.

Supported inputs
----------------
* a video file (``.mp4 .avi .mov .mkv .webm``), decoded with PyAV into RGB
  ``uint8`` frames; the frame rate is the video stream's ``average_rate``
  (falling back to FFmpeg's guessed rate when the container gives none);
* a folder of images (``.png .jpg .jpeg .tif .tiff .bmp``), read in file-name
  order (plain string order, so number the files with leading zeros:
  ``f0001.png``, ``f0002.png`` ...).  Colour images become RGB ``uint8``, grey
  images stay 2-D; 16-bit images are reduced to 8 bits by OpenCV;
* a ``.npy`` file (memory-mapped, never loaded whole) or a ``.npz`` file (its
  only array, or the one named ``frames``; read one frame at a time from the
  archive), shaped ``(T, H, W)`` or ``(T, H, W, 3)``;
* a numpy array already in memory, shaped the same way;
* ``stimulus:NAME``, a built-in stimulus from :mod:`loomgraph.stimuli`.

Videos, folders and arrays on disk are read lazily, one frame at a time, so a
long clip never has to fit in memory.  A :class:`FrameSource` can be iterated
more than once; each pass reads the input again from the start.

Choices worth knowing
---------------------
* Inside an image folder, a file whose extension is not a supported image type
  (a ``notes.txt``, a ``Thumbs.db``) and any sub-folder is skipped with a
  :func:`warnings.warn` naming it, so that stray files do not stop a run.
  Hidden entries (names starting with ``.``, such as ``.DS_Store``) are skipped
  silently.  An image file that cannot be decoded is an error, because
  silently dropping a frame would shift every later frame in time.
* Float frames are taken to be on the same 0..255 scale as ``uint8`` frames;
  they are not rescaled.  Because a 0..1 float clip is a common mistake,
  :func:`preprocess` warns when the first float frame lies within 0..1.
* Resizing uses ``cv2.INTER_AREA`` when neither dimension grows (shrinking
  averages pixels, which avoids aliasing) and ``cv2.INTER_LINEAR`` when either
  dimension grows.

Every problem with an input raises :class:`loomgraph.errors.InputError` with a
one-line message that names the input and says how to fix it.
"""

from __future__ import annotations

import os
import stat
import warnings
import zipfile
import zlib
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from loomgraph.errors import InputError

VIDEO_EXTENSIONS = (".mp4", ".avi", ".mov", ".mkv", ".webm")
IMAGE_EXTENSIONS = (".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp")
ARRAY_EXTENSIONS = (".npy", ".npz")
STIMULUS_PREFIX = "stimulus:"

_ALLOWED_DTYPES = "uint8 (0..255) or float (0..255)"
_COLOURS = {"grey": "grey", "gray": "grey", "rgb": "rgb"}


@dataclass
class FrameSource:
    """A named, re-iterable stream of raw frames.

    ``name`` identifies the input in messages and results (a path, ``"array"``,
    or ``"stimulus:NAME"``).  ``fps`` is the native frame rate when the input
    records one (video metadata, or the rate a stimulus was generated at) and
    None otherwise.  ``n_frames`` is the number of frames when it is known
    without decoding the input, else None.

    Iterating yields raw frames one at a time, each shaped ``(H, W)`` or
    ``(H, W, 3)`` as read (``uint8`` or float); pass them through
    :func:`preprocess` before giving them to a graph.  Each iteration starts
    again from the first frame.  An input that turns out to hold no frames
    raises :class:`InputError` when the stream ends.
    """

    name: str
    fps: float | None
    n_frames: int | None
    opener: Callable[[], Iterable[np.ndarray]] = field(repr=False, compare=False)
    array: np.ndarray | None = field(default=None, repr=False, compare=False)
    """The (T, H, W[, 3]) array behind the frames, when there is one (arrays,
    ``.npy`` files, stimuli): :func:`preprocess_blocks` then converts whole
    blocks of frames at a time."""

    def __iter__(self) -> Iterator[np.ndarray]:
        """Yield the raw frames from the start of the input."""
        count = 0
        for frame in self.opener():
            count += 1
            yield frame
        if count == 0:
            raise InputError(f"{self.name} contains no frames; give an input with at least one frame")


# --------------------------------------------------------------------------- open


def open_source(spec: str | os.PathLike | np.ndarray, *, stimulus_size=(96, 128),
                stimulus_fps: float = 30.0, stimulus_overrides=None) -> FrameSource:
    """Open a video, image folder, array file, in-memory array or stimulus.

    ``spec`` is a path (see the module docstring for the supported kinds), a
    numpy array shaped ``(T, H, W)`` or ``(T, H, W, 3)``, or the string
    ``"stimulus:NAME"``.  For a stimulus, ``stimulus_size`` (H, W),
    ``stimulus_fps`` and ``stimulus_overrides`` (a mapping of stimulus
    parameters, or None) are passed to :func:`loomgraph.stimuli.generate`.

    The input is checked as far as that is cheap (it exists, is readable, has a
    supported type, array shapes and dtypes are valid); frames are only read
    when the returned :class:`FrameSource` is iterated.  Raises
    :class:`InputError` for any problem.
    """
    if isinstance(spec, np.ndarray):
        return _array_source(spec, "array")
    if isinstance(spec, str) and spec.startswith(STIMULUS_PREFIX):
        return _stimulus_source(spec, stimulus_size, stimulus_fps, stimulus_overrides)
    if not isinstance(spec, (str, os.PathLike)):
        raise InputError(f"cannot use an input of type {type(spec).__name__}; give a path, "
                         f"a numpy array or '{STIMULUS_PREFIX}NAME'")

    path = Path(spec)
    if not path.exists():
        hint = ""
        if isinstance(spec, str) and spec.startswith("stimulus") and not spec.startswith(STIMULUS_PREFIX):
            hint = f" (for a built-in stimulus write '{STIMULUS_PREFIX}NAME')"
        raise InputError(f"{path}: no such file or folder; check the path{hint}")
    if path.is_dir():
        return _folder_source(path)

    suffix = path.suffix.lower()
    if suffix not in VIDEO_EXTENSIONS + ARRAY_EXTENSIONS:
        hint = ""
        if suffix in IMAGE_EXTENSIONS:
            hint = "; for a sequence of images, give the folder that holds them"
        raise InputError(
            f"{path}: unsupported input type '{suffix or '(no extension)'}'; use a video "
            f"({' '.join(VIDEO_EXTENSIONS)}), a folder of images ({' '.join(IMAGE_EXTENSIONS)}), "
            f"an array file (.npy .npz) or '{STIMULUS_PREFIX}NAME'{hint}")
    _check_regular(path)
    _check_readable(path)
    if suffix == ".npy":
        return _npy_source(path)
    if suffix == ".npz":
        return _npz_source(path)
    return _video_source(path)


def video_fps(path: str | os.PathLike) -> float | None:
    """Return the native frame rate of a video file, or None.

    None means the input is not a video file (an image folder, an array file,
    a stimulus name) or the video records no usable frame rate.  A video that
    is missing or cannot be opened raises :class:`InputError`.
    """
    if not isinstance(path, (str, os.PathLike)) or (isinstance(path, str) and path.startswith(STIMULUS_PREFIX)):
        return None
    p = Path(path)
    if p.suffix.lower() not in VIDEO_EXTENSIONS or p.is_dir():
        return None
    if not p.exists():
        raise InputError(f"{p}: no such file or folder; check the path")
    _check_regular(p)
    _check_readable(p)
    fps, _ = _probe_video(p)
    return fps


def _check_regular(path: Path) -> None:
    """Refuse FIFOs, sockets and devices: opening a FIFO blocks until a writer appears, and a
    stream cannot be read twice (probe, then decode).  Fuzzing found the hang."""
    try:
        mode = path.stat().st_mode
    except OSError as exc:
        raise InputError(f"{path}: cannot open ({exc.strerror or exc}); check the path") from None
    if not stat.S_ISREG(mode):
        kind = "a FIFO" if stat.S_ISFIFO(mode) else "a socket" if stat.S_ISSOCK(mode) else \
            "a device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else "not a regular file"
        raise InputError(f"{path}: is {kind}, not a regular file; save the frames to a video, "
                         f"an image folder or an .npy/.npz file first")


def _check_readable(path: Path) -> None:
    """Raise InputError unless the file can be opened for reading."""
    try:
        with open(path, "rb"):
            pass
    except PermissionError:
        raise InputError(f"{path}: permission denied; make the file readable (chmod +r) "
                         f"or copy it somewhere you can read") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot open ({exc.strerror or exc}); check the path") from None


# --------------------------------------------------------------------------- video


def _probe_video(path: Path) -> tuple[float | None, int | None]:
    """Open a video once to check it decodes and read its rate and frame count."""
    import av

    try:
        with av.open(str(path)) as container:
            if not container.streams.video:
                raise InputError(f"{path}: the file has no video stream; give a video file")
            stream = container.streams.video[0]
            rate = stream.average_rate or stream.guessed_rate
            fps = float(rate) if rate else None
            n_frames = int(stream.frames) if stream.frames else None
    except av.FFmpegError as exc:
        raise InputError(f"{path}: not a decodable video ({_av_reason(exc)}); the file may be "
                         f"truncated or corrupt, re-encode or re-download it") from None
    return fps, n_frames


def _av_reason(exc: Exception) -> str:
    """A short reason from a PyAV error, without the repeated file name."""
    reason = getattr(exc, "strerror", None) or str(exc)
    return str(reason).split(":")[0].strip() or type(exc).__name__


def _video_source(path: Path) -> FrameSource:
    fps, n_frames = _probe_video(path)

    def frames() -> Iterator[np.ndarray]:
        import av

        index = 0
        try:
            with av.open(str(path)) as container:
                stream = container.streams.video[0]
                stream.thread_type = "AUTO"
                for frame in container.decode(stream):
                    yield frame.to_ndarray(format="rgb24")
                    index += 1
        except av.FFmpegError as exc:
            raise InputError(f"{path}: decoding failed at frame {index} ({_av_reason(exc)}); the "
                             f"file may be truncated or corrupt, re-encode or re-download it") from None
        if n_frames and index < n_frames:
            # a file cut short after its index (e.g. an interrupted download of a "faststart"
            # MP4) decodes cleanly up to the cut: run on those frames, but say so
            warnings.warn(f"{path}: decoded {index} of the {n_frames} frames the container "
                          f"records; the file may be truncated", stacklevel=2)

    return FrameSource(str(path), fps, n_frames, frames)


# --------------------------------------------------------------------------- images


def _folder_source(folder: Path) -> FrameSource:
    try:
        entries = sorted(os.scandir(folder), key=lambda e: e.name)
    except PermissionError:
        raise InputError(f"{folder}: permission denied; make the folder readable (chmod +rx)") from None
    except OSError as exc:
        raise InputError(f"{folder}: cannot list the folder ({exc.strerror or exc})") from None

    images: list[Path] = []
    for entry in entries:
        if entry.name.startswith("."):
            continue
        entry_path = Path(entry.path)
        if entry.is_dir():
            warnings.warn(f"{entry_path}: skipping sub-folder of the image folder", stacklevel=3)
        elif entry_path.suffix.lower() in IMAGE_EXTENSIONS:
            images.append(entry_path)
        else:
            warnings.warn(f"{entry_path}: skipping file that is not an image "
                          f"(supported: {' '.join(IMAGE_EXTENSIONS)})", stacklevel=3)
    if not images:
        raise InputError(f"{folder}: the folder contains no images; add image files "
                         f"({' '.join(IMAGE_EXTENSIONS)}) or give a video instead")

    def frames() -> Iterator[np.ndarray]:
        for image in images:
            yield _read_image(image)

    return FrameSource(str(folder), None, len(images), frames)


def _read_image(path: Path) -> np.ndarray:
    """Read one image as RGB (colour) or 2-D (grey) uint8."""
    import cv2

    _check_regular(path)
    image = cv2.imread(str(path), cv2.IMREAD_ANYCOLOR)
    if image is None:
        _check_readable(path)
        raise InputError(f"{path}: cannot decode this image (corrupt or not really "
                         f"{path.suffix.lower()}); replace or remove it")
    if image.ndim == 3 and image.shape[2] == 3:
        image = cv2.cvtColor(image, cv2.COLOR_BGR2RGB)
    elif image.ndim == 3 and image.shape[2] == 1:
        image = image[:, :, 0]
    return image


# --------------------------------------------------------------------------- arrays


def _check_dtype(dtype: np.dtype, where: str) -> None:
    if dtype == np.uint8 or (dtype.kind == "f" and dtype.itemsize <= 8):
        return
    raise InputError(f"{where}: unsupported dtype {dtype}; convert the frames to "
                     f"{_ALLOWED_DTYPES}")


def _check_shape(shape: tuple[int, ...], where: str) -> None:
    if len(shape) not in (3, 4):
        raise InputError(f"{where}: array has shape {tuple(shape)} ({len(shape)} dimensions); "
                         f"frames must be shaped (T, H, W) or (T, H, W, 3)")
    if len(shape) == 4 and shape[3] != 3:
        raise InputError(f"{where}: array has shape {tuple(shape)} with {shape[3]} channels; "
                         f"colour frames must have 3 (RGB), shaped (T, H, W, 3)")
    if shape[0] == 0:
        raise InputError(f"{where} contains no frames; give an array with at least one frame")
    if shape[1] == 0 or shape[2] == 0:
        raise InputError(f"{where}: array has shape {tuple(shape)}; frames must be at least 1x1")


def _array_source(array: np.ndarray, name: str) -> FrameSource:
    _check_shape(array.shape, name)
    _check_dtype(array.dtype, name)

    def frames() -> Iterator[np.ndarray]:
        for index in range(array.shape[0]):
            yield array[index]

    return FrameSource(name, None, int(array.shape[0]), frames, array=array)


def _npy_source(path: Path) -> FrameSource:
    try:
        array = np.load(path, mmap_mode="r", allow_pickle=False)
    except (ValueError, OSError, EOFError) as exc:
        raise InputError(f"{path}: not a readable .npy array ({_short(exc)}); save it with "
                         f"numpy.save") from None
    return _array_source(array, str(path))


def _npz_source(path: Path) -> FrameSource:
    try:
        with zipfile.ZipFile(path) as archive:
            members = [n for n in archive.namelist() if n.endswith(".npy")]
    except (zipfile.BadZipFile, OSError, EOFError) as exc:
        raise InputError(f"{path}: not a readable .npz archive ({_short(exc)}); save it with "
                         f"numpy.savez") from None
    names = [m[:-4] for m in members]
    if not members:
        raise InputError(f"{path}: the archive holds no arrays; save the frames with "
                         f"numpy.savez(path, frames=...)")
    if len(members) == 1:
        member = members[0]
    elif "frames" in names:
        member = "frames.npy"
    else:
        raise InputError(f"{path}: the archive holds several arrays ({', '.join(names)}) and none "
                         f"is named 'frames'; name the frame array 'frames' or keep only one")
    where = f"{path}[{member[:-4]}]"

    header = _npz_header(path, member, where)
    if header is None:  # Fortran order or an unusual header version: load it whole
        try:
            with np.load(path, allow_pickle=False) as data:
                array = data[member[:-4]]
        except (ValueError, OSError, EOFError, zipfile.BadZipFile) as exc:
            raise InputError(f"{where}: cannot read the array ({_short(exc)})") from None
        return _array_source(array, where)

    shape, dtype = header
    _check_shape(shape, where)
    _check_dtype(dtype, where)
    frame_shape = tuple(shape[1:])
    frame_bytes = int(np.prod(frame_shape)) * dtype.itemsize

    def frames() -> Iterator[np.ndarray]:
        index = 0
        try:
            with zipfile.ZipFile(path) as archive, archive.open(member) as fp:
                _read_header(fp)
                for index in range(shape[0]):
                    data = fp.read(frame_bytes)
                    if len(data) != frame_bytes:
                        raise InputError(f"{where}: the archive ends at frame {index} of "
                                         f"{shape[0]}; it is truncated, save it again")
                    yield np.frombuffer(data, dtype=dtype).reshape(frame_shape)
        except (zipfile.BadZipFile, zlib.error, OSError, EOFError) as exc:
            raise InputError(f"{where}: cannot read frame {index} ({_short(exc)}); the archive "
                             f"is corrupt, save it again") from None

    return FrameSource(where, None, int(shape[0]), frames)


def _read_header(fp) -> tuple[tuple[int, ...], bool, np.dtype] | None:
    """Read an npy magic string and header; None for an unsupported version."""
    version = np.lib.format.read_magic(fp)
    if version == (1, 0):
        return np.lib.format.read_array_header_1_0(fp)
    if version == (2, 0):
        return np.lib.format.read_array_header_2_0(fp)
    return None


def _npz_header(path: Path, member: str, where: str) -> tuple[tuple[int, ...], np.dtype] | None:
    """Shape and dtype of one archive member, or None if it must be loaded whole."""
    try:
        with zipfile.ZipFile(path) as archive, archive.open(member) as fp:
            header = _read_header(fp)
    except (zipfile.BadZipFile, zlib.error, ValueError, OSError, EOFError) as exc:
        raise InputError(f"{where}: not a readable array ({_short(exc)}); save it with "
                         f"numpy.savez") from None
    if header is None:
        return None
    shape, fortran_order, dtype = header
    if fortran_order and len(shape) > 1:
        return None
    return tuple(int(s) for s in shape), np.dtype(dtype)


def _short(exc: BaseException) -> str:
    """The first line of an exception message, for one-line errors."""
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__


# --------------------------------------------------------------------------- stimuli


def _stimulus_source(spec: str, size, fps: float, overrides) -> FrameSource:
    name = spec[len(STIMULUS_PREFIX):].strip()
    if not name:
        raise InputError(f"'{spec}': name a stimulus after '{STIMULUS_PREFIX}', "
                         f"e.g. '{STIMULUS_PREFIX}NAME'")
    try:
        from loomgraph.stimuli import generate
    except ImportError as exc:
        if exc.name is not None and not exc.name.startswith("loomgraph"):
            raise
        raise InputError(f"'{spec}': built-in stimuli are not available in this installation "
                         f"({_short(exc)})") from None

    def make():
        return generate(name, overrides, size=size, fps=fps)

    first = make()
    if isinstance(first, np.ndarray):
        source = _array_source(first, spec)
        source.fps = float(fps)
        return source

    n_frames = len(first) if hasattr(first, "__len__") else None
    reusable = hasattr(first, "__len__") and not isinstance(first, Iterator)
    pending = [first]

    def frames() -> Iterable[np.ndarray]:
        if reusable:
            return first
        if pending:
            return pending.pop()
        return make()

    return FrameSource(spec, float(fps), n_frames, frames)


# --------------------------------------------------------------------------- preprocess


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
    mode = _COLOURS.get(colour.lower() if isinstance(colour, str) else colour)
    if mode is None:
        raise InputError(f"unknown colour mode {colour!r}; use 'grey' or 'rgb'")
    target = _check_size(size)
    return _preprocess(frames, target, mode, source_name)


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
    import cv2

    first_shape: tuple[int, int] | None = None
    count = 0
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
                             f"to {_ALLOWED_DTYPES}")
        if frame.shape[0] == 0 or frame.shape[1] == 0:
            raise InputError(f"{where} is empty (shape {frame.shape}); frames must be at least 1x1")
        shape = (int(frame.shape[0]), int(frame.shape[1]))
        if first_shape is None:
            first_shape = shape
        elif shape != first_shape:
            raise InputError(f"{where} is {shape[0]}x{shape[1]} but frame 0 is "
                             f"{first_shape[0]}x{first_shape[1]}; all frames must have the same size")

        if frame.dtype.kind == "f":
            if not np.isfinite(frame).all():
                raise InputError(f"{where} contains NaN or infinite values; replace them "
                                 f"(e.g. numpy.nan_to_num) before running")
            if _beyond_float32(frame):
                raise InputError(f"{where} holds values beyond the float32 range "
                                 f"(|x| > {_FLOAT32_MAX:.3g}); frames are grey levels 0..255")
            if index == 0:
                peak = float(np.max(frame))
                if 0.0 < peak <= 1.0 and float(np.min(frame)) >= 0.0:
                    warnings.warn(f"{source_name}: float frames lie within 0..1 but loomgraph "
                                  f"expects 0..255; multiply them by 255 if that was not "
                                  f"intended", stacklevel=2)

        image = np.array(frame, dtype=np.float32, order="C")  # always a fresh, owned copy
        if mode == "grey" and image.ndim == 3:
            image = cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
        elif mode == "rgb" and image.ndim == 2:
            image = cv2.cvtColor(image, cv2.COLOR_GRAY2RGB)

        if target is not None and target != shape:
            grows = target[0] > shape[0] or target[1] > shape[1]
            interpolation = cv2.INTER_LINEAR if grows else cv2.INTER_AREA
            image = cv2.resize(image, (target[1], target[0]), interpolation=interpolation)
        yield np.ascontiguousarray(image, dtype=np.float32)
    if count == 0:
        raise InputError(f"{source_name} contains no frames; give an input with at least one frame")


_FLOAT32_MAX = float(np.finfo(np.float32).max)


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
    mode = _COLOURS.get(colour.lower() if isinstance(colour, str) else colour)
    if mode is None:
        raise InputError(f"unknown colour mode {colour!r}; use 'grey' or 'rgb'")
    target = _check_size(size)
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
    for start in range(0, array.shape[0], block):
        chunk = array[start:start + block]
        if chunk.dtype.kind == "f":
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
                    warnings.warn(f"{source_name}: float frames lie within 0..1 but loomgraph "
                                  f"expects 0..255; multiply them by 255 if that was not "
                                  f"intended", stacklevel=2)
        recolour = (mode == "grey" and chunk.ndim == 4) or (mode == "rgb" and chunk.ndim == 3)
        resize = target is not None and target != return_shape
        if not recolour and not resize:
            keep = keep_uint8 and chunk.dtype == np.uint8
            yield np.ascontiguousarray(chunk, dtype=None if keep else np.float32)
            continue
        yield _convert_block(chunk, target, mode)


def _convert_block(chunk: np.ndarray, target, mode: str) -> np.ndarray:
    """The per-frame conversions of :func:`_preprocess` for a block of checked frames."""
    import cv2

    out = None
    for i, frame in enumerate(chunk):
        image = np.array(frame, dtype=np.float32, order="C")
        if mode == "grey" and image.ndim == 3:
            image = cv2.cvtColor(image, cv2.COLOR_RGB2GRAY)
        elif mode == "rgb" and image.ndim == 2:
            image = cv2.cvtColor(image, cv2.COLOR_GRAY2RGB)
        shape = (int(frame.shape[0]), int(frame.shape[1]))
        if target is not None and target != shape:
            grows = target[0] > shape[0] or target[1] > shape[1]
            interpolation = cv2.INTER_LINEAR if grows else cv2.INTER_AREA
            image = cv2.resize(image, (target[1], target[0]), interpolation=interpolation)
        if out is None:
            out = np.empty((len(chunk),) + image.shape, np.float32)
        out[i] = image
    return out
