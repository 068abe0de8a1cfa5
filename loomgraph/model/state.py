"""State records: a layer's per-run numbers as named, typed fields.

A layer that keeps a few numbers across frames (a running mean, a counter, a "started" flag)
declares them as one *state record* instead of an array indexed by position::

    MEMORY = state_record(started=np.float64, typical_change=np.float64, count=np.int64)

    class MyLayer(Layer):
        state = ("memory",)

        @classmethod
        def state_shapes(cls, params, context):
            return {"memory": MEMORY}

and its kernel reads and writes the fields by name, ``memory.typical_change``, both as plain
Python and under Numba (``@njit``, ``cache=True``).  A record is a state entry of shape
``()`` with named fields (a structured numpy dtype); it starts at zero in every field unless
the layer's ``initial_state`` gives it other values.  Each field keeps its own dtype, so the
arithmetic is exactly that of the same numbers kept in an array of that dtype.  The record's
type is part of the kernel's Numba signature: a record with other fields compiles (and
caches) a new specialisation beside the old one.

A kernel called from Python (the step-by-step executor, the testing helpers) receives
:func:`record_view`: a ``numpy.record`` viewing the state's memory, whose fields read and write
by attribute; the step-by-step executor gives a kernel that is plain Python (not a Numba
dispatcher) the faster :func:`python_record` view instead.  The compiled loop passes the state
as a one-element array and hands the kernel its element (Numba's record, again a view),
because Numba's parallel loops do not take record arguments.
"""

from __future__ import annotations

import numpy as np


def state_record(**fields) -> tuple[tuple[()], np.dtype]:
    """The ``(shape, dtype)`` of a state record with ``fields`` (name → numpy scalar type, in
    order; laid out as a C struct, each field aligned), for
    :meth:`~loomgraph.model.layer.Layer.state_shapes`."""
    if not fields:
        raise ValueError("a state record needs at least one field")
    return (), np.dtype([(name, np.dtype(kind)) for name, kind in fields.items()], align=True)


def is_record(value) -> bool:
    """True if the state value ``value`` is a state record: an array of shape ``()`` with
    named fields."""
    return isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.names is not None


def record_view(value: np.ndarray) -> np.record:
    """The record held by the state array ``value`` (shape ``()``, or the one-element array
    a plan keeps it in), as a view: writing a field writes the state.  Numba takes it as
    its record type."""
    return value.reshape(()).view(np.recarray)[()]


def python_record(value: np.ndarray) -> "RecordView":
    """The same record as a :class:`RecordView`, the faster form for a kernel that runs as
    plain Python (Numba does not take it)."""
    return _view_class(value.dtype)(value.reshape(()))


class RecordView:
    """A state record as a plain-Python kernel sees it: one attribute per field, read as the
    field's numpy scalar (``numpy.float64``, ``numpy.int64``, ``numpy.bool_``) and written
    in place.  Written here instead of using ``numpy.record``, whose attribute access goes
    through Python-level lookups (about 2.8 µs a read, against 0.3 µs here): a kernel that
    reads a dozen fields a frame spent more time there than in its arithmetic."""

    __slots__ = ("_record",)

    def __init__(self, record: np.ndarray):
        self._record = record

    def __repr__(self) -> str:
        fields = ", ".join(f"{name}={getattr(self, name)!r}" for name in self._record.dtype.names)
        return f"RecordView({fields})"


_VIEW_CLASSES: dict[np.dtype, type] = {}


def _field(name: str) -> property:
    def read(self):
        return self._record[name][()]

    def write(self, value):
        self._record[name] = value
    return property(read, write, doc=f"the record's field {name!r}")


def _view_class(dtype: np.dtype) -> type:
    """The :class:`RecordView` subclass with one property per field of ``dtype``."""
    cls = _VIEW_CLASSES.get(dtype)
    if cls is None:
        cls = _VIEW_CLASSES[dtype] = type(
            "RecordView", (RecordView,),
            {"__slots__": (), **{name: _field(name) for name in dtype.names}})
    return cls


def kernel_value(value, python: bool = False):
    """What a kernel receives for the state value ``value``: its record when it is a state
    record (for a ``python`` kernel, one that is not a Numba dispatcher, the
    :func:`python_record` view the step-by-step executor gives it), else the value itself."""
    if not is_record(value):
        return value
    return python_record(value) if python else record_view(value)
