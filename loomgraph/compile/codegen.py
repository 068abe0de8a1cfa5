"""Code generation: the Python source of one compiled loop over a chunk of frames.

:class:`LoopSource` turns a bound :class:`~loomgraph.engine.plan.Plan`, its steps
(:mod:`loomgraph.compile.fusion`) and a way of using the cores
(:mod:`loomgraph.compile.parallel`) into the source of ``run_chunk``.  Every name the
generated module uses is made by :class:`Names`, in one place:

=============  ===============================================================
``K{c}``       the kernel of call ``c`` (module global, set by the loader)
``R{c}_{k}``   row pass ``k`` of call ``c``; ``F{c}_{k}`` its finish
``b{i}``       the array of buffer ``i``; ``h{i}`` its ring head (a local)
``s{i}_{d}``   the slot ``d`` frames behind head ``h{i}`` (a plain ring)
``x{n}``       graph input ``n`` (the chunk's frames); ``r{n}`` record ``n``
``a{c}_{j}``   argument ``j`` of call ``c`` when it is an array or a constant (a state
               record's one-element array: the kernel gets ``a{c}_{j}[0]``)
``p{c}``       the row form's ``part`` scratch of call ``c``
``v{i}``       the slot of one-slot buffer ``i`` (in a loop of segments)
``S{j}``       segment ``j`` of a long schedule (:mod:`loomgraph.compile.segments`)
=============  ===============================================================

Generated code is written here by hand because no library turns a dataflow
schedule into one compiled loop; Numba compiles it.
"""

from __future__ import annotations

from . import fusion, segments
from .parallel import assign_stages, step_calls
from loomgraph.engine.plan import Plan, bind_arg


class Names:
    """The names of the generated module (see the module docstring)."""

    @staticmethod
    def kernel(ci: int) -> str:
        return f"K{ci}"

    @staticmethod
    def row_pass(ci: int, k: int) -> str:
        return f"R{ci}_{k}"

    @staticmethod
    def finish(ci: int, k: int) -> str:
        return f"F{ci}_{k}"

    @staticmethod
    def buffer(index: int) -> str:
        return f"b{index}"

    @staticmethod
    def head(index: int) -> str:
        return f"h{index}"

    @staticmethod
    def slot(index: int, offset: int) -> str:
        return f"s{index}_{offset}"

    @staticmethod
    def input(n: int) -> str:
        return f"x{n}"

    @staticmethod
    def record(n: int) -> str:
        return f"r{n}"

    @staticmethod
    def value(ci: int, ai: int) -> str:
        return f"a{ci}_{ai}"

    @staticmethod
    def part(ci: int) -> str:
        return f"p{ci}"

    @staticmethod
    def view(index: int) -> str:
        return f"v{index}"

    @staticmethod
    def segment(j: int) -> str:
        return f"S{j}"


def functions(plan: Plan, calls=None) -> dict[str, object]:
    """Every compiled function the generated module calls, by its global name
    (of the calls numbered ``calls`` only, when given)."""
    found = {}
    for ci in range(len(plan.calls)) if calls is None else calls:
        call = plan.calls[ci]
        found[Names.kernel(ci)] = call.kernel
        for k, rp in enumerate(call.rows):
            found[Names.row_pass(ci, k)] = rp.kernel
            if rp.finish is not None:
                found[Names.finish(ci, k)] = rp.finish
    return found


class LoopSource:
    """Builds the argument list and the body of ``run_chunk`` for one strategy.

    ``kind``: ``serial`` or ``bands`` (one loop over the chunk's frames; ``bands``
    runs the fused row loops' bands with ``prange``), ``pipeline`` (stage j of
    the steps works on frame s − j; ``stages`` gives each step's stage) or
    ``frames`` (the chunk's frames split among ``workers`` buffer sets).

    ``alias_inputs``: a one-slot graph input is the chunk's frame itself (False
    for uint8 chunks, which are converted as they are copied in).  After
    construction, ``arg_names``/``arg_values`` are the extra arguments and
    ``part_names`` those of them that are row-form scratch arrays.

    ``segment_calls``: cut the loop into segments of at most this many calls
    (default: :data:`loomgraph.compile.segments.SEGMENT_CALLS`, and only when the steps
    are too many for one loop, :func:`loomgraph.compile.segments.is_long`); a long
    serial or bands loop is built as segments (:mod:`loomgraph.compile.segments`),
    which ``build`` puts in ``segments`` (and ``buffer_indices`` lists the
    buffers the loop takes, in order)."""

    def __init__(self, plan: Plan, steps, kind: str = "serial", stages=None, workers: int = 1,
                 alias_inputs: bool = True, segment_calls: int | None = None):
        self.plan = plan
        self.segment_calls = segment_calls
        self.segments: list[segments.Segment] = []
        self.steps = steps
        self.kind = kind
        self.workers = workers
        self.stages = list(stages) if stages else [0] * len(steps)
        self.staging = assign_stages(plan, steps, self.stages)
        self.arg_names: list[str] = []
        self.arg_values: list[object] = []
        self.part_names: set[str] = set()
        self.call_args: list[list[str]] = []
        self.slots: set[tuple[int, int]] = set()     # (buffer, offset) of plain rings
        # A long serial or bands loop is built as segments; those read a one-slot buffer
        # through a view of its slot (an argument ``v{i}``), made once, not indexed per call.
        cut = kind in ("serial", "bands") and (segment_calls or segments.is_long(steps))
        self.parts = segments.split_steps(steps, segment_calls) if cut else [list(steps)]
        self.views: dict[int, str] = {}
        # A one-slot buffer needs no copy in or out: a graph input's slot is the input
        # chunk's frame itself, and a recorded port's slot is its record of this frame.
        self.alias: dict[int, str] = {}
        for i, b in enumerate(plan.inputs):
            if not b.ring and alias_inputs:
                self.alias[b.index] = Names.input(i)
        for k, (buf, delay) in enumerate(plan.records.values()):
            if not delay and not buf.ring and buf.index not in self.alias:
                self.alias[buf.index] = Names.record(k)
        for ci, call in enumerate(plan.calls):
            self.call_args.append([
                bind_arg(arg, t="t",
                         view=lambda a, ci=ci: self.index(a.buffer, self.staging.read_offset(ci, a),
                                                          a.window),
                         constant=lambda a, ci=ci, ai=ai: self._value(Names.value(ci, ai), a))
                for ai, arg in enumerate(call.args)])
            if call.part is not None:
                self.part_names.add(self._extra(Names.part(ci), call.part))
        # where each record is read from (None: written in place by its layer); with the
        # call arguments, every slot of a plain ring the loop reads is known from here on
        self.record_reads: list[str | None] = [
            None if self.alias.get(buf.index) == Names.record(i) else self.index(buf, delay, None)
            for i, (buf, delay) in enumerate(plan.records.values())]
        self._text: str | None = None

    def _extra(self, name: str, value) -> str:
        self.arg_names.append(name)
        self.arg_values.append(value)
        return name

    def _value(self, name: str, arg) -> str:
        """The loop argument of an array or constant ``arg``; a state record is passed as its
        one-element array and the kernel gets its element (Numba's parallel loops take no
        record arguments)."""
        self._extra(name, arg.value)
        return f"{name}[0]" if arg.kind == "record" else name

    def buf(self, index: int) -> str:
        name = Names.buffer(index)
        return f"{name}[part]" if self.kind == "frames" else name

    def part(self, ci: int) -> str:
        name = Names.part(ci)
        return f"{name}[part]" if self.kind == "frames" else name

    def slot(self, buf, offset: int) -> str:
        head = Names.head(buf.index)
        if not buf.ring:
            return "0"
        if buf.mirrored:
            return head if not offset else f"{head} + {offset}"
        if offset:
            self.slots.add((buf.index, offset))
            return Names.slot(buf.index, offset)
        return head

    def mirror(self, buf) -> str:
        """The mirror slot of the head of a mirrored ring."""
        return f"{self.buf(buf.index)}[{Names.head(buf.index)} + {buf.depth}]"

    def head_slot(self, buf) -> str:
        return f"{self.buf(buf.index)}[{Names.head(buf.index)}]"

    def index(self, buf, offset: int, window: int | None) -> str:
        if buf.index in self.alias:                   # one slot: offset 0, window ≤ 1
            name = self.alias[buf.index]
            return f"{name}[i]" if window is None else f"{name}[i:i + {window}]"
        if len(self.parts) > 1 and not buf.ring and window is None:
            if buf.index not in self.views:
                self.views[buf.index] = self._extra(Names.view(buf.index), buf.data[0])
            return self.views[buf.index]
        start = self.slot(buf, offset)
        if window is None:
            return f"{self.buf(buf.index)}[{start}]"
        return f"{self.buf(buf.index)}[{start}:{start} + {window}]"

    def mirror_whole(self, bufs, indent: str) -> list[str]:
        return [f"{indent}copy_frame({self.head_slot(b)}, {self.mirror(b)})"
                for b in bufs if b.mirrored]

    def kernel_lines(self, ci: int, indent: str) -> list[str]:
        call = self.plan.calls[ci]
        lines = [f"{indent}# {call.node}",
                 f"{indent}{Names.kernel(ci)}({', '.join(self.call_args[ci])})"]
        return lines + self.mirror_whole(call.outputs, indent)

    def group_lines(self, group: fusion.Group, indent: str) -> list[str]:
        loop = "prange" if self.kind == "bands" else "range"
        names = ", ".join(self.plan.calls[c].node for c, _ in group.passes)
        lines = [f"{indent}# rows: {names}",
                 f"{indent}for band in {loop}(nb):",
                 f"{indent}    y0 = (band * height) // nb",
                 f"{indent}    y1 = ((band + 1) * height) // nb"]
        for ci, k in group.passes:
            call = self.plan.calls[ci]
            lines.append(f"{indent}    {Names.row_pass(ci, k)}(y0, y1, {self.part(ci)}, "
                         f"{', '.join(self.call_args[ci])})")
            if k == len(call.rows) - 1:
                for b in fusion.row_outputs(call):
                    if b.mirrored:
                        lines.append(f"{indent}    copy_rows({self.head_slot(b)}, {self.mirror(b)}, "
                                     "y0, y1)")
        for ci, k in group.finishes:
            call = self.plan.calls[ci]
            lines.append(f"{indent}{Names.finish(ci, k)}({self.part(ci)}, "
                         f"{', '.join(self.call_args[ci])})")
            if k == len(call.rows) - 1:
                rows = {b.index for b in fusion.row_outputs(call)}
                lines += self.mirror_whole([b for b in call.outputs if b.index not in rows], indent)
        return lines

    def frame_lines(self, stage: int | None, indent: str) -> list[str]:
        """Input copy, the steps (of one stage) and the records of frame i."""
        steps = [s for s, st in zip(self.steps, self.stages) if stage is None or st == stage]
        return (self.input_lines(stage, indent) + self.step_lines(steps, indent) +
                self.record_lines(stage, indent))

    def input_lines(self, stage: int | None, indent: str) -> list[str]:
        """Copy frame i of each graph input into its ring (unless it is read in place)."""
        lines = []
        if stage in (None, 0):
            for i, b in enumerate(self.plan.inputs):
                if b.index in self.alias:
                    continue
                slot = f"{self.buf(b.index)}[{self.slot(b, 0)}]"
                if b.mirrored:
                    lines.append(f"{indent}copy_frame2({Names.input(i)}[i], {slot}, {self.mirror(b)})")
                else:
                    lines.append(f"{indent}copy_frame({Names.input(i)}[i], {slot})")
        return lines

    def step_lines(self, steps, indent: str) -> list[str]:
        lines = []
        for step in steps:
            if isinstance(step, fusion.Kernel):
                lines += self.kernel_lines(step.call, indent)
            else:
                lines += self.group_lines(step, indent)
        return lines

    def record_lines(self, stage: int | None, indent: str) -> list[str]:
        lines = []
        for i, (name, (buf, _)) in enumerate(self.plan.records.items()):
            read = self.record_reads[i]
            if read is None:
                continue                                  # written in place by its layer
            if stage is None or self.staging.of_buffer.get(buf.index, 0) == stage:
                lines.append(f"{indent}copy_frame({read}, {Names.record(i)}[i])  # {name}")
        return lines

    def _build_segments(self) -> str:
        """The sources of the segments of a long loop (:mod:`loomgraph.compile.segments`), one
        function each, into ``self.segments``; the first copies the inputs in, the last
        copies the records out.  Returns their sources joined (for a cache key)."""
        plan = self.plan
        bodies = [self.step_lines(part, "    ") for part in self.parts]
        bodies[0] = self.input_lines(None, "    ") + bodies[0]
        bodies[-1] += self.record_lines(None, "    ")
        buffers = {Names.buffer(b.index) for b in plan.buffers}
        known = {"i", "t", "height", "nb"} | buffers | set(self.arg_names) | \
            {Names.input(n) for n in range(len(plan.inputs))} | \
            {Names.record(n) for n in range(len(plan.records))} | \
            {Names.head(b.index) for b in plan.buffers if b.ring} | \
            {Names.slot(b, d) for b, d in self.slots}
        used = set()
        for j, (part, body) in enumerate(zip(self.parts, bodies)):
            params = segments.free_names(body, known)
            used.update(params)
            calls = sorted({ci for step in part for ci in step_calls(step)})
            source, called = segments.segment_source(body, params, functions(plan, calls),
                                                     self._flags())
            self.segments.append(segments.Segment(Names.segment(j), params, source, called))
        self.buffer_indices = [b.index for b in plan.buffers if Names.buffer(b.index) in used]
        self.loop_names = [Names.input(n) for n in range(len(plan.inputs))] + \
            [Names.buffer(i) for i in self.buffer_indices] + self.arg_names + \
            [Names.record(n) for n in range(len(plan.records))]
        self.rings = [(Names.head(b.index), b.index, b.depth) for b in plan.buffers if b.ring]
        self.ring_slots = [(Names.slot(bi, d), Names.head(bi), d, plan.buffers[bi].depth)
                           for bi, d in sorted(self.slots)]
        return "".join(seg.source for seg in self.segments)

    def head_lines(self, bufs, indent: str) -> list[str]:
        lines = []
        for b in bufs:
            h = Names.head(b.index)
            lines.append(f"{indent}{h} = {h} - 1 if {h} > 0 else {b.depth - 1}")
        return lines

    def slot_lines(self, indent: str) -> list[str]:
        lines = []
        for bi, offset in sorted(self.slots):
            depth = self.plan.buffers[bi].depth
            h = Names.head(bi)
            lines.append(f"{indent}{Names.slot(bi, offset)} = {h} + {offset} - "
                         f"({depth} if {h} + {offset} >= {depth} else 0)")
        return lines

    def shift_lines(self, rings, back: bool) -> list[str]:
        """A pipeline moves each ring's head to its stage's frame before the loop
        (``back`` False) and to where the serial loop leaves it after (True)."""
        k = max(self.stages) + 1
        lines = []
        for b in rings:
            st = self.staging.of_buffer.get(b.index, 0)
            shift = k - 1 - st if back else st
            if shift:
                h = Names.head(b.index)
                lines.append(f"    {h} = ({h} + {shift}) % {b.depth}")
        return lines

    def build(self) -> str:
        """The module's source (built once; later calls return the same text)."""
        if self._text is None:
            self._text = self._build()
        return self._text

    def _build(self) -> str:
        if len(self.parts) > 1:
            return self._build_segments()
        plan = self.plan
        inputs = [Names.input(i) for i in range(len(plan.inputs))]
        buffers = [Names.buffer(b.index) for b in plan.buffers]
        records = [Names.record(i) for i in range(len(plan.records))]
        signature = ", ".join(["n", "t0", "heads", "height", "nb"] + inputs + buffers +
                              self.arg_names + records)
        self.buffer_indices = [b.index for b in plan.buffers]
        rings = [b for b in plan.buffers if b.ring]
        body = [f"def run_chunk({signature}):"]
        body += [f"    {Names.head(b.index)} = heads[{b.index}]" for b in rings]
        body += LOOPS[self.kind](self, rings)
        body += [f"    heads[{b.index}] = {Names.head(b.index)}" for b in rings]
        header = self._header(range(len(plan.calls)), f"loop: {self.kind}")
        return "\n".join(header + ["", "", f"@njit({self._flags()})"] + body) + "\n"

    def serial_loop(self, rings) -> list[str]:
        """``serial`` and ``bands``: one loop over the chunk's frames, each frame's heads
        moved first (``bands`` runs the fused row loops' bands with ``prange``)."""
        return (["    for i in range(n):",
                 "        t = t0 + i"] +
                self.head_lines(rings, "        ") +
                self.slot_lines("        ") +
                self.frame_lines(None, "        "))

    def frames_loop(self, rings) -> list[str]:
        """``frames``: the chunk's frames split among ``workers`` sets of buffers (a graph
        that keeps nothing from frame to frame: no ring heads to move)."""
        k = self.workers
        return ([f"    for part in prange({k}):",
                 f"        for i in range((part * n) // {k}, ((part + 1) * n) // {k}):",
                 "            t = t0 + i"] +
                self.frame_lines(None, "            "))

    def pipeline_loop(self, rings) -> list[str]:
        """``pipeline``: stage j of the steps works on frame step − j, the stages in
        parallel.

        Every head moves every step, so that a stage-j ring's head is at frame
        t0 + step − j throughout (fill and drain included): a reader in stage m
        then finds frame − d at a fixed offset d + m − j.  Heads start j frames
        back and end where the serial loop would leave them."""
        k = max(self.stages) + 1
        body = self.shift_lines(rings, back=False)
        body.append(f"    for step in range(n + {k - 1}):")
        body += self.head_lines(rings, "        ")
        body += self.slot_lines("        ")
        body.append(f"        for stage in prange({k}):")
        for st in range(k):
            body.append(f"            {'if' if st == 0 else 'elif'} stage == {st}:")
            body.append(f"                i = step - {st}")
            body.append("                if 0 <= i < n:")
            body.append("                    t = t0 + i")
            body += ["    " + line for line in self.frame_lines(st, "                ")]
        return body + self.shift_lines(rings, back=True)

    def _flags(self) -> str:
        return "cache=True, nogil=True" + (", parallel=True" if self.kind != "serial" else "")

    def _header(self, calls, what: str) -> list[str]:
        """The generated module's first lines: imports, and the globals of ``calls``."""
        plan = self.plan
        header = ["# Generated by loomgraph.compile.codegen; do not edit.",
                  f"# graph: {plan.graph.name} ({plan.graph.file}); {what}",
                  "from numba import njit, prange",
                  "from loomgraph.compile.fusion import copy_frame, copy_frame2, copy_rows", ""]
        for ci in calls:
            c = plan.calls[ci]
            header.append(f"{Names.kernel(ci)} = None  # {c.node}: set by the loader")
            for k in range(len(c.rows)):
                header.append(f"{Names.row_pass(ci, k)} = None")
                if c.rows[k].finish is not None:
                    header.append(f"{Names.finish(ci, k)} = None")
        return header


# The builder of each loop strategy's frame loop (a long serial or bands loop is built as
# segments instead: LoopSource._build_segments).
LOOPS = {"serial": LoopSource.serial_loop, "bands": LoopSource.serial_loop,
         "frames": LoopSource.frames_loop, "pipeline": LoopSource.pipeline_loop}


def generate_source(plan: Plan, *, fuse: bool = True, kind: str = "serial", stages=None,
                    workers: int = 1):
    """Source of ``run_chunk``, the names and values of its extra arguments, and the steps."""
    steps = fusion.plan_steps(plan, fuse=fuse)
    src = LoopSource(plan, steps, kind, stages, workers)
    return src.build(), src.arg_names, src.arg_values, steps
