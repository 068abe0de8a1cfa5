"""Binding a graph to a run: arrays for every port, state and constants.

Ring buffers
------------
A port of depth D > 1 is a ring of slots.  Each frame the head moves back by
one (``h = (h − 1) mod D``) and the new value is written at slot ``h``, so the
value ``d`` frames ago is in slot ``(h + d) mod D``.  A port that some consumer
reads through a *window* is stored as a *mirrored* ring of ``2·D`` slots: the
new value is also copied to ``h + D``, so that ``buf[h + d : h + d + w]`` is a
contiguous view of the last ``w`` values, newest first, for any ``d + w ≤ D``
— no copies of windows are ever made.  Ports read only through delays need no
mirror and keep ``D`` slots.  A port of depth 1 is one slot, written in place
(the slot count is :func:`loomgraph.model.rings.slot_count`).  All slots start at
zero, so a delayed value before the clip starts is 0.

What a kernel argument is at a frame (a slot or window of a ring, the frame
index, a state array or record, or a constant) is :func:`bind_arg`, used by every executor.

Both executors (:mod:`loomgraph.engine.interpreter` and :mod:`loomgraph.compile.compiler`)
run the same :class:`Plan`, so they move exactly the same data.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable

import numpy as np

from loomgraph.model.errors import LoomgraphError
from loomgraph.model.graph_types import INPUT_PORT, PortRef
from loomgraph.model.layer import Context, kernel_args
from loomgraph.model.rings import DEFAULT_MEMORY_LIMIT, ResourceError, check_memory, memory_limit, ring_nbytes  # noqa: F401
from loomgraph.model.scheduler import buffer_depths
from loomgraph.model.shapes import bind_port, bind_shape
from loomgraph.model.state import is_record, python_record, record_view

if TYPE_CHECKING:
    from loomgraph.model.graph import Graph


@dataclass
class PortBuffer:
    ref: PortRef
    index: int          # position in Plan.buffers (and in the heads array)
    depth: int
    data: np.ndarray    # (2·depth, *shape) mirrored, (depth, *shape) otherwise
    shape: tuple[int, ...]
    windowed: bool = False  # some consumer reads a window of it: a mirrored ring

    @property
    def mirrored(self) -> bool:
        return self.depth > 1 and self.windowed

    @property
    def ring(self) -> bool:
        """True if the head moves every frame (depth > 1)."""
        return self.depth > 1

    def slot(self, head: int, delay: int) -> int:
        """The slot holding the value ``delay`` frames ago, given the head."""
        return head + delay if self.mirrored else (head + delay) % self.depth


@dataclass
class Arg:
    """One kernel argument: ('buf', buffer, delay, window) | ('array', a) | ('record', a) |
    ('t',) | ('const', v).  A ``record`` is a layer's state record
    (:mod:`loomgraph.model.state`), kept as a one-element array ``a``; the kernel receives
    its element."""

    kind: str
    buffer: PortBuffer | None = None
    delay: int = 0
    window: int | None = None
    value: object = None
    initial: np.ndarray | None = None   # a state array's initial value (for Plan.reset)


@dataclass
class Call:
    node: str
    kernel: object
    args: list[Arg]
    outputs: list[PortBuffer]
    layer: type | None = None
    inputs: dict[str, Arg] = field(default_factory=dict)   # input port -> its argument
    part: np.ndarray | None = None   # the row form's (H + 1, row_partials) scratch

    @property
    def rows(self) -> tuple:
        """The layer's row passes (empty: the kernel only)."""
        return tuple(self.layer.rows) if self.layer is not None and \
            self.layer.has_row_form() else ()


@dataclass
class Plan:
    graph: Graph
    context: Context
    buffers: list[PortBuffer]
    by_ref: dict[PortRef, PortBuffer]
    calls: list[Call]
    inputs: list[PortBuffer]
    records: dict[str, tuple[PortBuffer, int]] = field(default_factory=dict)  # name -> (buffer, delay)
    heads: np.ndarray = None  # int64 per buffer
    frozen: bool = False      # set once the run's budget has been checked: no more slots

    def freeze(self) -> None:
        """No buffer grows from now on (the memory budget was checked with these buffers)."""
        self.frozen = True

    def reset(self) -> None:
        """Back to the state before the first frame: buffers zero, layer state initial."""
        for buf in self.buffers:
            buf.data[...] = 0
        self.heads[:] = 0
        for call in self.calls:
            if call.part is not None:
                call.part[...] = 0
            for arg in call.args:
                if arg.initial is not None:
                    arg.value[...] = arg.initial

    @property
    def nbytes(self) -> int:
        """Bytes held in ring buffers."""
        return sum(b.data.nbytes for b in self.buffers)


def buffer_view(arg: Arg, heads: np.ndarray):
    """The slot (or window of slots) of a ring that ``arg`` reads, given the heads."""
    buf = arg.buffer
    h = buf.slot(heads[buf.index], arg.delay)
    if arg.window is None:
        return buf.data[h]
    return buf.data[h:h + arg.window]


def bind_arg(arg: Arg, *, view: Callable[[Arg], object], t, constant=None,
             python: bool = False):
    """What a kernel argument is at one frame: ``view(arg)`` for a ring (``buf``),
    ``t`` for the frame index, else its value (``constant(arg)`` when given: the
    compiler passes the name it gives the value); a state record's value is its record
    (for a ``python`` kernel, one that is not a Numba dispatcher, its faster
    :func:`~loomgraph.model.state.python_record` view)."""
    if arg.kind == "buf":
        return view(arg)
    if arg.kind == "t":
        return t
    if constant is not None:
        return constant(arg)
    if arg.kind == "record":
        return python_record(arg.value) if python else record_view(arg.value)
    return arg.value


def _planned_rings(graph: Graph, context: Context):
    """(port, its depth and windowing, its shape at the context's size) for every ring."""
    return [(ref, bp, bind_shape(graph, ref, context.height, context.width))
            for ref, bp in buffer_depths(graph, context).items()]


def ring_bytes(graph: Graph, context: Context) -> int:
    """Bytes of all ring buffers :func:`build_plan` would allocate, without allocating them."""
    return sum(ring_nbytes(bp.depth, bp.windowed, shape, graph.port(ref).dtype)
               for ref, bp, shape in _planned_rings(graph, context))


def build_plan(graph: Graph, context: Context, records: dict[str, str | PortRef]) -> Plan:
    """Allocate buffers, state and constants.  ``records`` maps a name to what to record:
    an output name of the graph or a probe ``node.port``."""
    buffers: list[PortBuffer] = []
    by_ref: dict[PortRef, PortBuffer] = {}
    planned = _planned_rings(graph, context)
    total = sum(ring_nbytes(bp.depth, bp.windowed, shape, graph.port(ref).dtype)
                for ref, bp, shape in planned)
    check_memory(total, lambda need, limit: (
        f"{graph.file}: the ring buffers need {need / 2**20:.1f} MiB at "
        f"{context.height}x{context.width}, over the limit of {limit / 2**20:.1f} MiB; use a "
        "smaller --size, shorter delays/windows, or raise LOOMGRAPH_MEMORY_LIMIT (bytes)"))
    for ref, bp, shape in planned:
        data = np.zeros((bp.slots,) + shape, dtype=graph.port(ref).dtype)
        buf = PortBuffer(ref=ref, index=len(buffers), depth=bp.depth, data=data, shape=shape,
                         windowed=bp.windowed)
        buffers.append(buf)
        by_ref[ref] = buf

    calls = []
    for name in graph.order:
        node = graph.nodes[name]
        layer = node.layer
        inputs: dict[str, Arg] = {}
        for port_name, port in layer.inputs.items():
            window = layer.window_of(port_name, node.params, context)
            edge = node.inputs.get(port_name)
            if edge is None:
                shape = bind_port(port, context.height, context.width, f"{name}.{port_name}")
                zeros = np.zeros(((window,) if window else ()) + shape, dtype=port.dtype)
                inputs[port_name] = Arg("array", value=zeros)
            else:
                inputs[port_name] = Arg("buf", buffer=by_ref[edge.src], delay=edge.delay,
                                        window=window)
        outputs = [by_ref[PortRef(name, port_name)] for port_name in layer.outputs]
        state = layer.initial_state(node.params, context)
        for state_name in layer.state:
            if state_name not in state:
                raise LoomgraphError(f"layer {layer.name!r}: initial_state() gave no array {state_name!r}")
        state_args = {n: Arg("record" if is_record(state[n]) else "array",
                             value=np.ascontiguousarray(state[n])) for n in layer.state}
        for arg in state_args.values():
            arg.initial = arg.value.copy()
        args = kernel_args(layer, inputs.values(), [Arg("buf", buffer=b) for b in outputs],
                           state_args, Arg("t"),
                           [Arg("const", value=v) for v in layer.constants(node.params, context)])
        part = None
        if layer.has_row_form():
            part = np.zeros((context.height + 1, max(1, int(layer.row_partials))), np.float64)
        calls.append(Call(node=name, kernel=layer.kernel, args=args, outputs=outputs,
                          layer=layer, inputs=inputs, part=part))

    plan = Plan(graph=graph, context=context, buffers=buffers, by_ref=by_ref, calls=calls,
                inputs=[by_ref[PortRef(n, INPUT_PORT)] for n in graph.inputs])
    plan.heads = np.zeros(len(buffers), dtype=np.int64)
    for name, what in records.items():
        if isinstance(what, PortRef):
            plan.records[name] = (by_ref[what], 0)
        else:
            ref, delay = graph.resolve_probe(what)
            plan.records[name] = (by_ref[ref], delay)
    _ensure_record_depth(plan)
    return plan


def _ensure_record_depth(plan: Plan) -> None:
    for name, (buf, delay) in plan.records.items():
        if delay >= max(buf.depth, 1):
            raise LoomgraphError(f"probe {name!r} reads {buf.ref} {delay} frames back, deeper than "
                                 "its buffer; probe the source port instead")
