"""The layer interface that every neuron type implements.

A layer type is a small class that *declares* things; the scheduler and the
executors do the work.  It declares

* ``name`` — the registry name used in graph files (``layer: photoreceptor``);
* ``inputs`` and ``outputs`` — :class:`~loomgraph.model.ports.Port` declarations, in
  kernel-argument order;
* ``Params`` — a pydantic model of its parameters with bounds and units
  (use :func:`param`); unknown keys are rejected;
* ``state`` — names of arrays the kernel keeps across frames (an alarm's
  latch, a spike counter), created by :meth:`Layer.initial_state`.  Old frames
  are never state: ask for them with an input ``window`` or a delay edge.
  State that grows with the frame size is declared by :meth:`Layer.state_shapes`
  (the zeros of those shapes are then the initial state), so that the memory
  budget counts it without making it.  A few numbers kept across frames are one
  *state record* (:func:`~loomgraph.model.state.state_record`): named, typed
  fields that the kernel reads and writes by name (``memory.typical_change``),
  not an array indexed by position;
* ``scratch_bytes`` and ``kept_bytes`` (optional) — what a kernel allocates for
  itself beyond its ports and state: its temporaries during one call, and what a
  library keeps between calls (OpenCV's optical-flow pyramids), for the budget;
* ``constants(params, context)`` — the derived numbers the kernel needs
  (weights computed from ``fps``, a 3×3 kernel matrix …);
* ``switch`` (optional) — ``(NAME, PARAM)``: the graph edit ``NAME: on|off``
  sets the boolean parameter ``PARAM`` of every node of this type;
* ``kernel`` — a Numba ``@njit`` function.  It is called once per frame as::

      kernel(*inputs, *outputs, *state, [t,] *constants)

  where each input is the current value (or, with a window, an array of the
  last ``window`` values, newest first), each output is an array to be
  overwritten completely, each state is its array (a state record: its record),
  ``t`` is the frame index (only when ``uses_frame_index = True``) and
  ``constants`` is the tuple returned by :meth:`Layer.constants`.  A kernel
  returns nothing.

A kernel may also be a plain Python function (for example one that calls
OpenCV), assigned as it is (``kernel = my_kernel``, no ``staticmethod``); such
a graph runs on the step-by-step executor.

Optionally a layer also declares a *row form*, ``rows``: one or more
:class:`RowPass` es that compute the same outputs a band of rows at a time.
The compiled executor then fuses consecutive row passes of different layers
into one loop over row bands (so a band stays in cache from one stage to the
next) and runs the bands in parallel on large frames.  ``kernel`` stays the
reference: the step-by-step executors call it, and the row form must give the
same numbers bit for bit (:func:`loomgraph.testing.check_row_form`).  A layer
states its arithmetic once: its kernel runs its own row passes over all rows.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field
from typing import Any, ClassVar, Mapping

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from .ports import Port
from .state import kernel_value


def _declares(layer: type, method: str) -> bool:
    """True if ``layer`` overrides :class:`Layer`'s ``method``."""
    return getattr(layer, method).__func__ is not getattr(Layer, method).__func__


class LayerParams(BaseModel):
    """Base of every layer's parameter model: strict keys, validated on assignment."""

    # allow_inf_nan: "1e400" parses to inf, which result.json would record as null
    model_config = ConfigDict(extra="forbid", validate_assignment=True, frozen=True,
                              allow_inf_nan=False)


def param(default: Any, *, unit: str = "", doc: str = "", choice: bool = False, **bounds: Any):
    """Declare a layer parameter.

    ``unit`` is shown by ``loomgraph layers``; ``choice=True`` marks a value that
    MODELS.md records as a [choice] where the thesis is ambiguous; ``bounds``
    are pydantic constraints (``gt``, ``ge``, ``lt``, ``le``).
    """
    extra = {"unit": unit, "choice": choice}
    return Field(default, description=doc, json_schema_extra=extra, **bounds)


def kernel_args(layer: type["Layer"], inputs, outputs, state: Mapping[str, Any], t,
                constants, python: bool = False) -> list:
    """The arguments of ``layer.kernel`` in calling order — the one statement of the
    calling convention: ``*inputs, *outputs, *state (in layer.state's order), [t,]
    *constants``.  A row pass takes ``(y0, y1, part, *these)`` and a finish
    ``(part, *these)``.  ``state`` maps each state name to its value; ``t`` is
    passed only when the layer uses the frame index; a state record (an array of shape
    ``()`` with named fields, :mod:`loomgraph.model.state`) is passed as its record (its
    plain-Python view when ``python``: the kernel called is not a Numba dispatcher)."""
    args = [*inputs, *outputs, *(kernel_value(state[name], python) for name in layer.state)]
    if layer.uses_frame_index:
        args.append(t)
    args += list(constants)
    return args


def kernel_arity(layer: type["Layer"], constants) -> int:
    """How many arguments the calling convention passes to ``layer.kernel``."""
    return len(kernel_args(layer, layer.inputs, layer.outputs, dict.fromkeys(layer.state), None,
                           constants))


@dataclass(frozen=True)
class RowPass:
    """One pass of a layer's row form over the rows of a frame.

    ``kernel(y0, y1, part, *inputs, *outputs, *state, [t,] *constants)`` computes
    rows ``y0 <= y < y1`` of the layer's frame outputs (H × … ports); it may
    keep an intermediate in an output that a later pass overwrites.  ``part``
    is a float64 array of shape ``(H + 1, Layer.row_partials)``: a pass may
    write per-row partial results into ``part[y]`` for its own rows only (so
    that bands can run in parallel).

    ``finish(part, *inputs, *outputs, *state, [t,] *constants)``, if given, runs
    once after every row of the pass is done.  It combines ``part[0:H]`` **in
    row order** (so the result does not depend on how rows were split into
    bands), writes the scalar and flag outputs, and may leave values in
    ``part[H]`` for a later pass.  Scalar and flag outputs are written only by a
    finish.

    ``reach`` maps an input port to how many rows above and below row y the
    pass reads of its *current* value (1 for a 3×3 stencil; default 0, a
    pointwise read).  Inputs read through a delay edge or a window of past
    frames are complete before the frame starts and need no entry.
    """

    kernel: Any
    finish: Any = None
    reach: Mapping[str, int] = field(default_factory=dict)


@dataclass(frozen=True)
class Context:
    """What a layer may know of the run it is bound to."""

    fps: float
    height: int
    width: int

    @property
    def dt_ms(self) -> float:
        """The frame interval Δt in milliseconds."""
        return 1000.0 / self.fps

    @property
    def n_cell(self) -> int:
        """Number of cells (pixels) in a frame, H · W."""
        return self.height * self.width

    def frames_for(self, ms: float) -> int:
        """The number of frames a window of ``ms`` milliseconds covers: round(T / Δt)."""
        return int(round(ms / self.dt_ms))


class Layer:
    """Base class of layer types.  Subclasses only declare; see the module docs."""

    name: ClassVar[str] = ""
    inputs: ClassVar[dict[str, Port]] = {}
    outputs: ClassVar[dict[str, Port]] = {}
    Params: ClassVar[type[LayerParams]] = LayerParams
    state: ClassVar[tuple[str, ...]] = ()
    uses_frame_index: ClassVar[bool] = False
    kernel: ClassVar[Any] = None
    rows: ClassVar[tuple[RowPass, ...]] = ()   # optional row form (see RowPass)
    row_partials: ClassVar[int] = 0            # columns of the row form's `part` array
    # optional on/off switch for graph edits: (NAME, PARAM) makes the edit `NAME: on|off`
    # set the boolean parameter PARAM of every node of this layer type
    switch: ClassVar[tuple[str, str] | None] = None

    @staticmethod
    def constants(params: LayerParams, context: Context) -> tuple:
        """Derived kernel constants, passed after the ports and state."""
        return ()

    @classmethod
    def initial_state(cls, params: LayerParams, context: Context) -> dict[str, np.ndarray]:
        """Initial arrays for each name in ``state``: zeros of :meth:`state_shapes` when the
        layer declares them, else the layer's own override."""
        if _declares(cls, "state_shapes"):
            return {name: np.zeros(shape, dtype)
                    for name, (shape, dtype) in cls.state_shapes(params, context).items()}
        if cls.state:
            raise NotImplementedError(f"layer {cls.name!r} declares state but no initial_state()")
        return {}

    @classmethod
    def state_shapes(cls, params: LayerParams, context: Context
                     ) -> dict[str, tuple[tuple[int, ...], np.dtype]]:
        """The shape and dtype of each state array, for the memory budget.  A layer whose
        state grows with the frame size declares them (the budget must not make the arrays
        to measure them); the default reads them off :meth:`initial_state`, for state of a
        few numbers."""
        return {name: (tuple(value.shape), np.dtype(value.dtype))
                for name, value in cls.initial_state(params, context).items()}

    @classmethod
    def scratch_bytes(cls, params: LayerParams, context: Context) -> int:
        """The most bytes one kernel call allocates for itself at once, beyond its ports and
        state (temporary arrays, a library's working buffers), at ``context``'s size.
        Kernels run one at a time, so the budget counts the largest of a graph's."""
        return 0

    @classmethod
    def kept_bytes(cls, params: LayerParams, context: Context) -> int:
        """Bytes a library keeps between kernel calls outside the state arrays (an OpenCV
        object's buffers), at ``context``'s size; the budget adds up every node's."""
        return 0

    @classmethod
    def window_of(cls, port: str, params: LayerParams, context: Context) -> int | None:
        """The resolved window length of input ``port`` (None: current value only)."""
        w = cls.inputs[port].window
        if w is None:
            return None
        if isinstance(w, int):
            return w
        if isinstance(w, str):
            return int(getattr(params, w))
        return int(w(params, context))

    @classmethod
    def thresholds(cls, params: LayerParams) -> dict[str, float]:
        """Thresholds applied to input ports, for plots: ``{input_port: value}``."""
        return {}

    @classmethod
    def has_row_form(cls) -> bool:
        """True if the layer declares a row form whose passes are Numba dispatchers."""
        return bool(cls.rows) and all(
            hasattr(p.kernel, "py_func") and (p.finish is None or hasattr(p.finish, "py_func"))
            for p in cls.rows)

    @classmethod
    def is_jitted(cls) -> bool:
        """True if the kernel is a Numba dispatcher (callable from compiled code)."""
        return hasattr(cls.kernel, "py_func")

    @classmethod
    def summary(cls) -> str:
        """The docstring's first paragraph, on one line (a sentence is never cut)."""
        paragraph = inspect.cleandoc(cls.__doc__ or "").split("\n\n")[0]
        return " ".join(paragraph.split())
