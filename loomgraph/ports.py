"""Typed ports.

A port carries one value per frame.  Its *kind* fixes its dtype and the shape
of that value; shapes are written with symbols (``"H"``, ``"W"``) that the graph
unifies across every edge and binds from the graph's frame size.

==========  ============  ===================  ==================================
kind        dtype         shape                value
==========  ============  ===================  ==================================
``frame``   float32       ``(H, W)``           a grey-level or neural map
``rgb``     float32       ``(H, W, 3)``        a colour image, 0..255 per channel
``scalar``  float64       ``(1,)``             one number per frame
``flag``    bool          ``(1,)``             one truth value per frame
==========  ============  ===================  ==================================

Scalars and flags are stored as one-element arrays so that a kernel can write
them in place, exactly like a frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Union

import numpy as np

Dim = Union[str, int]

KINDS: dict[str, tuple[np.dtype, tuple[Dim, ...]]] = {
    "frame": (np.dtype(np.float32), ("H", "W")),
    "rgb": (np.dtype(np.float32), ("H", "W", 3)),
    "scalar": (np.dtype(np.float64), (1,)),
    "flag": (np.dtype(np.bool_), (1,)),
}

# A window may be a fixed int, the name of an int parameter, or a function of
# (params, context) -> int.
Window = Union[int, str, Callable[..., int]]


@dataclass(frozen=True)
class Port:
    """Declaration of one input or output port of a layer type.

    ``window`` (inputs only): the number of consecutive frames the kernel
    receives, newest first, as an array of shape ``(window, *shape)``.  With the
    default ``window=None`` the kernel receives the current value only.  The
    frames come from the scheduler's ring buffer; layers never keep copies of
    old frames themselves.

    ``optional`` (inputs only): the port may be left unconnected; the kernel
    then receives zeros (``False`` for flags).
    """

    kind: str
    doc: str = ""
    shape: tuple[Dim, ...] | None = None
    window: Window | None = None
    optional: bool = False

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"unknown port kind {self.kind!r}; choose from {sorted(KINDS)}")

    @property
    def dtype(self) -> np.dtype:
        return KINDS[self.kind][0]

    @property
    def symbolic_shape(self) -> tuple[Dim, ...]:
        return self.shape if self.shape is not None else KINDS[self.kind][1]

    def describe(self) -> str:
        shape = "×".join(str(d) for d in self.symbolic_shape)
        text = f"{self.kind} [{self.dtype.name} {shape}]"
        if self.window is not None:
            text += f" window={self.window}"
        if self.optional:
            text += " optional"
        return text
