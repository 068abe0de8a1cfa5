"""Graph edits: the vocabulary of ablations, applied to a graph's parsed document.

An edit is a one-key mapping, written the same way in a sweep file, in
Python and in the output of ``loomgraph diff``:

.. code-block:: yaml

    - set: {denoise_on.t_c: 5, lam: 25}          # node.param, or a graph parameter
    - swap: {node: nmp, layer: nmp2, params: {...}, inputs: {...}, outputs: {nmp: y}}
    - remove: denoise_on                          # consumers rewired to its own input
    - remove: {node: ffi, rewire: {inhibit: gate.flag}}
    - add: {node: gain, layer: scale, params: {gain: 2}, inputs: {x: on_off.on},
            feeds: {denoise_on.e: gain.y}}
    - connect: {lateral_on.x: {from: on_off.on, delay: 1}}
    - disconnect: [spiking.inhibit]
    - outputs: {ffi: null, li: lateral_on.li}     # add, change or drop graph outputs
    - ffi: on                                     # every feed_forward_inhibition node

Semantics
---------
* ``set`` changes parameters exactly as ``--set`` does (values are typed by
  the layer's schema when the graph is rebuilt).
* ``swap`` changes a node's layer type.  Its parameters and inputs are kept
  unless the edit gives ``params`` (which replace them) or ``inputs`` (merged
  over the old ones; ``null`` drops one).  ``outputs`` renames the ports its
  consumers read (``{old: new}``).
* ``remove`` deletes a node.  Every consumer of one of its outputs is
  connected to the node's own input of the same kind, adding the delays (so
  removing the D layer wires ``lateral_on.x: {from: denoise_on.d, delay: 1}``
  to ``{from: on_off.on, delay: 1}``), or to the source that ``rewire`` names
  for that output.  A consumer that cannot be rewired is disconnected if its
  port is optional; graph outputs and probes of the node are dropped;
  anything else is an error asking for ``rewire``.
* ``add`` inserts a node written in graph-file syntax; ``feeds`` reconnects
  existing inputs (``consumer.port``) to the new node's outputs, keeping their
  delays.
* ``connect`` / ``disconnect`` set or drop single input edges.
* ``ffi: on|off`` sets ``enabled`` of every ``feed_forward_inhibition`` node.

Every edit is checked against the graph as edited so far (nodes, parameters
and ports must exist), and the edited document is then rebuilt by the normal
loader, so anything a graph file may not do — a kind mismatch after
rewiring, a cycle without a delay — is the loader's error, reported with the
edit that caused it.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from typing import Any, ClassVar, Iterable

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from .errors import GraphFileError, RegistryError, did_you_mean
from .graph import Graph, load_document
from .schema import first_error
from .registry import Registry
from .yamlfile import Document, Loc, format_loc

FFI_LAYER = "feed_forward_inhibition"


class EditError(GraphFileError):
    """An edit that does not fit its graph; ``edit_index`` and ``edit_loc`` locate it."""

    def __init__(self, message: str, *, edit_index: int | None = None, edit_loc: Loc = (),
                 file: str | None = None, line: int | None = None, key: str | None = None):
        self.edit_index, self.edit_loc = edit_index, tuple(edit_loc)
        if key is None and edit_index is not None:
            key = format_loc(("edits", edit_index) + self.edit_loc)
        super().__init__(message, file=file, line=line, key=key)


# --------------------------------------------------------------------------- the edit models

class _Edit(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)
    kind: ClassVar[str] = ""

    def to_data(self) -> Any:
        """The edit's body in YAML-ready form (what follows ``kind:``)."""
        return self.model_dump(by_alias=True, exclude_defaults=True)


class SetEdit(_Edit):
    values: dict[str, Any] = Field(min_length=1)
    kind: ClassVar[str] = "set"

    def to_data(self):
        return dict(self.values)


class SwapEdit(_Edit):
    node: str = Field(min_length=1)
    layer: str = Field(min_length=1)
    params: dict[str, Any] | None = None
    inputs: dict[str, Any] = Field(default_factory=dict)
    outputs: dict[str, str] = Field(default_factory=dict)
    kind: ClassVar[str] = "swap"


class RemoveEdit(_Edit):
    node: str = Field(min_length=1)
    rewire: dict[str, Any] = Field(default_factory=dict)
    kind: ClassVar[str] = "remove"

    def to_data(self):
        return self.node if not self.rewire else super().to_data()


class AddEdit(_Edit):
    node: str = Field(min_length=1)
    layer: str = Field(min_length=1)
    params: dict[str, Any] = Field(default_factory=dict)
    inputs: dict[str, Any] = Field(default_factory=dict)
    feeds: dict[str, str] = Field(default_factory=dict)
    doc: str = ""
    kind: ClassVar[str] = "add"

    @field_validator("params", "inputs", "feeds", mode="before")
    @classmethod
    def _none_is_empty(cls, value):
        return {} if value is None else value


class ConnectEdit(_Edit):
    edges: dict[str, Any] = Field(min_length=1)
    kind: ClassVar[str] = "connect"

    def to_data(self):
        return dict(self.edges)


class DisconnectEdit(_Edit):
    ports: list[str] = Field(min_length=1)
    kind: ClassVar[str] = "disconnect"

    def to_data(self):
        return list(self.ports)


class OutputsEdit(_Edit):
    outputs: dict[str, str | None] = Field(min_length=1)
    kind: ClassVar[str] = "outputs"

    def to_data(self):
        return dict(self.outputs)


class FfiEdit(_Edit):
    enabled: bool
    kind: ClassVar[str] = "ffi"

    def to_data(self):
        return "on" if self.enabled else "off"


EDIT_KINDS: dict[str, type[_Edit]] = {m.kind: m for m in (
    SetEdit, SwapEdit, RemoveEdit, AddEdit, ConnectEdit, DisconnectEdit, OutputsEdit, FfiEdit)}

# body shapes that are not a mapping of the model's fields
_WRAP = {"set": "values", "connect": "edges", "outputs": "outputs", "disconnect": "ports",
         "ffi": "enabled"}


def parse_edit(item: Any, doc: Document | None = None, loc: Loc = ()) -> _Edit:
    """One edit from its YAML form ``{kind: body}``; errors name ``doc``'s line at ``loc``."""
    doc = doc or Document(data=None, file="")

    def fail(message, sub: Loc = ()):
        raise _doc_error(doc, message, loc + sub)

    if isinstance(item, _Edit):
        return item
    if not isinstance(item, dict) or len(item) != 1:
        fail("an edit is a mapping with one key, one of: " + ", ".join(EDIT_KINDS)
             + " (e.g. `- remove: denoise_on`)")
    kind, body = next(iter(item.items()))
    if kind not in EDIT_KINDS:
        fail(f"unknown edit {kind!r}{did_you_mean(kind, EDIT_KINDS)}", (kind,))
    model = EDIT_KINDS[kind]
    if kind == "remove" and isinstance(body, str):
        body = {"node": body}
    elif kind == "disconnect" and isinstance(body, str):
        body = {"ports": [body]}
    elif kind in _WRAP and not (kind == "disconnect" and isinstance(body, dict)
                                and set(body) == {"ports"}):
        body = {_WRAP[kind]: body}
    if not isinstance(body, dict):
        fail(f"the body of `{kind}` must be a mapping", (kind,))
    try:
        return model.model_validate(body)
    except ValidationError as exc:
        wrapped = _WRAP.get(kind)
        err = first_error(doc, exc, loc + (kind,),
                           choices=[f.alias or n for n, f in model.model_fields.items()],
                           what="key")
        key_loc = _strip(loc + (kind,), err.key or "", wrapped) if wrapped else None
        if key_loc is not None or not doc.file:  # drop the synthetic wrapper name; EditError
            err = _doc_error(doc, err.bare_message,
                             key_loc if key_loc is not None else _loc_of(err.key))
        raise err from None


def _strip(prefix: Loc, key: str, wrapper: str) -> Loc:
    base = format_loc(prefix)
    rest = key[len(base):].lstrip(".")
    if rest.startswith(wrapper):
        rest = rest[len(wrapper):].lstrip(".")
    return prefix + tuple(p for p in rest.split(".") if p)


def _loc_of(key: str | None) -> Loc:
    return tuple(p for p in (key or "").split(".") if p)


def _doc_error(doc: Document, message: str, loc: Loc) -> GraphFileError:
    if doc.file:
        return doc.error(message, loc)
    return EditError(message, key=format_loc(loc) or None)


def parse_edits(items: Iterable[Any], doc: Document | None = None, loc: Loc = ()) -> list[_Edit]:
    """A list of edits; ``items`` may mix YAML-form mappings and edit objects."""
    if isinstance(items, (str, dict)) or items is None:
        raise _doc_error(doc or Document(None, ""), "edits must be a list (`- set: {...}`)", loc)
    return [parse_edit(item, doc, loc + (i,)) for i, item in enumerate(items)]


def edit_to_data(edit: _Edit) -> dict[str, Any]:
    """The YAML form ``{kind: body}`` of an edit."""
    return {edit.kind: edit.to_data()}


# --------------------------------------------------------------------------- applying

@dataclass
class _State:
    """The document being edited, with which edit last touched each key path."""

    data: dict[str, Any]
    registry: Registry
    touched: dict[str, int] = field(default_factory=dict)
    index: int = 0
    kind: str = ""
    parsed: list = field(default_factory=list)

    # -- bookkeeping
    def touch(self, *loc) -> None:
        self.touched[format_loc(loc)] = self.index

    def fail(self, message: str, *sub) -> None:
        raise EditError(message, edit_index=self.index, edit_loc=(self.kind, *sub))

    # -- graph facts
    @property
    def nodes(self) -> dict[str, dict]:
        return self.data.setdefault("nodes", {})

    def node(self, name: str, *sub) -> dict:
        if name not in self.nodes:
            self.fail(f"no node {name!r}{did_you_mean(name, self.nodes)}", *sub)
        node = self.nodes[name]
        for key in ("params", "inputs"):
            if node.get(key) is None:
                node[key] = {}
        return node

    def layer(self, name: str, *sub):
        try:
            return self.registry.get(name)
        except RegistryError as exc:
            self.fail(str(exc), *sub)

    def layer_of(self, node_name: str):
        return self.layer(self.nodes[node_name]["layer"])

    def split_ref(self, text: Any, *sub) -> tuple[str, str | None]:
        """``node.port`` / ``node`` / graph input → (owner, port or None)."""
        if not isinstance(text, str) or not text:
            self.fail(f"{text!r} is not a port reference; write NODE.PORT", *sub)
        owner, dot, port = text.partition(".")
        return owner, (port if dot else None)


def _edge(value: Any) -> tuple[str, int]:
    """An edge value (``"src"`` or ``{from, delay}``) → (source text, delay)."""
    if isinstance(value, dict):
        try:
            return str(value["from"]), int(str(value.get("delay", 0)))
        except (KeyError, ValueError):
            raise EditError(f"edge {value!r}: write {{from: NODE.PORT, delay: FRAMES}}") from None
    return str(value), 0


def _edge_value(src: str, delay: int) -> Any:
    return {"from": src, "delay": delay} if delay else src


def _apply_set(state: _State, edit: SetEdit) -> None:
    params = state.data.setdefault("params", {}) or {}
    state.data["params"] = params
    for key, value in edit.values.items():
        node_name, dot, param_name = key.partition(".")
        if not dot:
            if key == "fps":
                state.data["fps"] = value
                state.touch("fps")
                continue
            if key not in params:
                state.fail(f"the graph has no parameter {key!r}{did_you_mean(key, ['fps', *params])}; "
                           "use NODE.PARAM for a node's", key)
            params[key] = value
            state.touch("params", key)
            continue
        node = state.node(node_name, key)
        layer = state.layer(node["layer"], key)
        if param_name not in layer.Params.model_fields:
            state.fail(f"node {node_name!r} ({layer.name}) has no parameter {param_name!r}"
                       f"{did_you_mean(param_name, layer.Params.model_fields)}", key)
        node["params"][param_name] = value
        state.touch("nodes", node_name, "params", param_name)


def _apply_swap(state: _State, edit: SwapEdit) -> None:
    node = state.node(edit.node, "node")
    old = state.layer(node["layer"])
    new = state.layer(edit.layer, "layer")
    if edit.params is not None:
        node["params"] = dict(edit.params)
    else:
        for p in node["params"]:
            if p not in new.Params.model_fields:
                state.fail(f"layer {new.name!r} has no parameter {p!r} (kept from {old.name!r}); "
                           "give the swap its own `params:`", "params")
    inputs = dict(node["inputs"])
    for port, value in edit.inputs.items():
        if value is None:
            inputs.pop(port, None)
        else:
            inputs[port] = value
    for port in inputs:
        if port not in new.inputs:
            state.fail(f"layer {new.name!r} has no input {port!r} (kept from {old.name!r})"
                       f"{did_you_mean(port, new.inputs)}; map it with `inputs: {{{port}: null, "
                       "NEW_PORT: SOURCE}}`", "inputs")
    node["inputs"] = inputs
    node["layer"] = edit.layer
    # consumers read the old layer's ports: rename them as asked; a port the new layer
    # lacks is left for a later `connect` (or the loader's error, blamed on this swap)
    for old_port in old.outputs:
        new_port = edit.outputs.get(old_port, old_port)
        for consumer, in_port in _consumers(state, edit.node, old_port, old):
            _, delay = _edge(state.nodes[consumer]["inputs"][in_port])
            state.nodes[consumer]["inputs"][in_port] = _edge_value(f"{edit.node}.{new_port}", delay)
            state.touch("nodes", consumer, "inputs", in_port)
        for name, text in list((state.data.get("outputs") or {}).items()):
            if _refers_with(state, text, edit.node, old_port, old):
                state.data["outputs"][name] = f"{edit.node}.{new_port}"
                state.touch("outputs", name)
    for old_port in edit.outputs:
        if old_port not in old.outputs:
            state.fail(f"layer {old.name!r} has no output {old_port!r}"
                       f"{did_you_mean(old_port, old.outputs)}", "outputs", old_port)
    state.touch("nodes", edit.node)


def _refers_with(state: _State, text: str, owner: str, port: str, layer) -> bool:
    o, p = state.split_ref(text)
    if o != owner:
        return False
    return p == port or (p is None and list(layer.outputs) == [port])


def _consumers(state: _State, owner: str, port: str, layer) -> list[tuple[str, str]]:
    """(node, input port) pairs reading ``owner.port`` (``owner`` has type ``layer``)."""
    found = []
    for name, node in state.nodes.items():
        for in_port, value in (node.get("inputs") or {}).items():
            if _refers_with(state, _edge(value)[0], owner, port, layer):
                found.append((name, in_port))
    return found


def _apply_remove(state: _State, edit: RemoveEdit) -> None:
    node = state.node(edit.node, "node")
    layer = state.layer(node["layer"])
    for port in edit.rewire:
        if port not in layer.outputs:
            state.fail(f"node {edit.node!r} ({layer.name}) has no output {port!r}"
                       f"{did_you_mean(port, layer.outputs)}", "rewire", port)
    own_inputs = {p: _edge(v) for p, v in node["inputs"].items()}
    for out_port, out_decl in layer.outputs.items():
        target = None
        if out_port in edit.rewire:
            target = _edge(edit.rewire[out_port])
        else:
            same = [p for p in own_inputs if layer.inputs[p].kind == out_decl.kind]
            if len(same) == 1:
                target = own_inputs[same[0]]
            elif len(same) > 1:
                target = "ambiguous"
        for consumer, in_port in _consumers(state, edit.node, out_port, layer):
            if consumer == edit.node:
                continue
            c_edges = state.nodes[consumer]["inputs"]
            _, delay = _edge(c_edges[in_port])
            if isinstance(target, tuple):
                c_edges[in_port] = _edge_value(target[0], target[1] + delay)
            elif target is None and state.layer_of(consumer).inputs[in_port].optional:
                del c_edges[in_port]
            else:
                why = (f"{edit.node!r} has several inputs of kind {out_decl.kind!r}"
                       if target == "ambiguous" else
                       f"{edit.node!r} has no input of kind {out_decl.kind!r}")
                state.fail(f"cannot rewire {consumer}.{in_port} (it reads {edit.node}.{out_port}): "
                           f"{why}; say where it should read with "
                           f"`rewire: {{{out_port}: NODE.PORT}}`", "rewire")
            state.touch("nodes", consumer, "inputs", in_port)
        outputs = state.data.get("outputs") or {}
        for name, text in list(outputs.items()):
            if _refers_with(state, text, edit.node, out_port, layer):
                if isinstance(target, tuple) and target[1] == 0:
                    outputs[name] = target[0]
                else:
                    del outputs[name]
                state.touch("outputs", name)
    probes = state.data.get("probes") or []
    state.data["probes"] = [p for p in probes if str(p).partition(".")[0] != edit.node]
    del state.nodes[edit.node]
    state.touch("nodes", edit.node)


def _apply_add(state: _State, edit: AddEdit) -> None:
    if edit.node in state.nodes:
        state.fail(f"a node named {edit.node!r} exists already; pick another name or `swap` it",
                   "node")
    if edit.node in (state.data.get("inputs") or {}):
        state.fail(f"{edit.node!r} is the name of a graph input; pick another name", "node")
    state.layer(edit.layer, "layer")          # the layer type must exist
    spec: dict[str, Any] = {"layer": edit.layer, "params": dict(edit.params),
                            "inputs": dict(edit.inputs)}
    if edit.doc:
        spec["doc"] = edit.doc
    state.nodes[edit.node] = spec
    state.touch("nodes", edit.node)
    for target, src in edit.feeds.items():
        consumer, dot, in_port = target.partition(".")
        if not dot:
            state.fail(f"{target!r}: write the input to feed as NODE.PORT", "feeds", target)
        c = state.node(consumer, "feeds", target)
        c_layer = state.layer(c["layer"])
        if in_port not in c_layer.inputs:
            state.fail(f"node {consumer!r} ({c_layer.name}) has no input {in_port!r}"
                       f"{did_you_mean(in_port, c_layer.inputs)}", "feeds", target)
        src = src if "." in src or src == edit.node else f"{edit.node}.{src}"
        if src.partition(".")[0] != edit.node:
            state.fail(f"{src!r}: `feeds` connects inputs to the new node {edit.node!r}; use "
                       "`connect` for other sources", "feeds", target)
        old = c["inputs"].get(in_port)
        delay = _edge(old)[1] if old is not None else 0
        c["inputs"][in_port] = _edge_value(src, delay)
        state.touch("nodes", consumer, "inputs", in_port)


def _apply_connect(state: _State, edit: ConnectEdit) -> None:
    for target, value in edit.edges.items():
        consumer, dot, in_port = target.partition(".")
        if not dot:
            state.fail(f"{target!r}: write the input to connect as NODE.PORT", target)
        node = state.node(consumer, target)
        layer = state.layer(node["layer"])
        if in_port not in layer.inputs:
            state.fail(f"node {consumer!r} ({layer.name}) has no input {in_port!r}"
                       f"{did_you_mean(in_port, layer.inputs)}", target)
        node["inputs"][in_port] = value
        state.touch("nodes", consumer, "inputs", in_port)


def _apply_disconnect(state: _State, edit: DisconnectEdit) -> None:
    for i, target in enumerate(edit.ports):
        consumer, dot, in_port = target.partition(".")
        node = state.node(consumer, i)
        if not dot or in_port not in node["inputs"]:
            state.fail(f"{target!r}: no connected input {in_port!r} on node {consumer!r}"
                       f"{did_you_mean(in_port, node['inputs'])}", i)
        del node["inputs"][in_port]
        state.touch("nodes", consumer, "inputs", in_port)


def _apply_outputs(state: _State, edit: OutputsEdit) -> None:
    outputs = state.data.get("outputs") or {}
    state.data["outputs"] = outputs
    for name, ref in edit.outputs.items():
        if ref is None:
            if name not in outputs:
                state.fail(f"the graph has no output {name!r}{did_you_mean(name, outputs)}", name)
            del outputs[name]
        else:
            outputs[name] = ref
        state.touch("outputs", name)


def _apply_ffi(state: _State, edit: FfiEdit) -> None:
    found = [n for n, spec in state.nodes.items() if spec.get("layer") == FFI_LAYER]
    if not found:
        state.fail(f"the graph has no {FFI_LAYER} node to switch; add one with `add:`")
    for name in found:
        state.node(name)["params"]["enabled"] = "true" if edit.enabled else "false"
        state.touch("nodes", name, "params", "enabled")


_APPLY = {"set": _apply_set, "swap": _apply_swap, "remove": _apply_remove, "add": _apply_add,
          "connect": _apply_connect, "disconnect": _apply_disconnect, "outputs": _apply_outputs,
          "ffi": _apply_ffi}


def edit_document(graph: Graph, edits: Iterable[Any]) -> tuple[dict[str, Any], "_State"]:
    """Apply ``edits`` to a copy of the graph's document, without rebuilding the graph.

    Raises :class:`EditError` for an edit that does not fit (a missing node,
    parameter or port); whether the result is a valid graph is the loader's
    business (:func:`apply_edits`).
    """
    parsed = parse_edits(list(edits), loc=("edits",))
    state = _State(data=copy.deepcopy(graph.document.data), registry=graph.registry)
    for i, edit in enumerate(parsed):
        state.index, state.kind = i, edit.kind
        _APPLY[edit.kind](state, edit)
    state.parsed = parsed
    return state.data, state


def apply_edits(graph: Graph, edits: Iterable[Any], *, name: str | None = None) -> Graph:
    """A new graph: ``graph`` with ``edits`` applied and re-validated by the loader.

    ``edits`` are edit objects or their YAML form (``{"remove": "denoise_on"}``).
    Raises :class:`EditError` naming the edit (``edits[2].remove.node``).
    ``name`` renames the result (default: the graph's name).
    """
    data, state = edit_document(graph, edits)
    parsed = state.parsed
    if name:
        data["name"] = name
    label = f"{graph.file} + {len(parsed)} edit{'s' if len(parsed) != 1 else ''}" if parsed \
        else graph.file
    try:
        return load_document(Document(data=data, file=label, lines={}), graph.registry)
    except GraphFileError as exc:
        index = _blame(state, exc.key)
        where = f" ({exc.key})" if exc.key else ""
        raise EditError(f"after the edits, graph {graph.name!r} ({graph.file}) does not load: "
                        f"{exc.bare_message}{where}", edit_index=index,
                        edit_loc=(parsed[index].kind,) if index is not None else ()) from None


def _blame(state: _State, key: str | None) -> int | None:
    """The edit that last touched the longest prefix of ``key`` (or the last edit)."""
    if key:
        parts = key.split(".")
        while parts:
            hit = state.touched.get(".".join(parts))
            if hit is not None:
                return hit
            parts.pop()
    return state.index if state.touched else None


# --------------------------------------------------------------------------- comparing

def canonical(graph: Graph) -> dict[str, Any]:
    """What makes two graphs the same model: layers, parameter values, edges, outputs."""
    nodes = {}
    for name, node in graph.nodes.items():
        nodes[name] = {
            "layer": node.layer.name,
            "params": node.params.model_dump(mode="json"),
            "inputs": {p: (str(e.src), e.delay) for p, e in sorted(node.inputs.items())},
        }
    return {"fps": graph.fps, "size": graph.size, "inputs": {k: p.kind for k, p in graph.inputs.items()},
            "nodes": nodes, "outputs": {k: str(v) for k, v in graph.outputs.items()}}


def diff_graphs(a: Graph, b: Graph) -> list[_Edit]:
    """Edits that turn model ``a`` into model ``b`` (``apply_edits(a, diff) ≅ b``).

    In order: the frame rate, added nodes, swapped layers, removed nodes
    (consumers first; a plain ``remove`` where the automatic rewiring applies,
    else their consumers are connected to ``b``'s sources first), the edges
    still to rewire, node parameters, FFI and graph outputs.
    """
    ca, cb = canonical(a), canonical(b)
    edits: list[_Edit] = []
    if ca["fps"] != cb["fps"]:
        edits.append(SetEdit(values={"fps": _plain(cb["fps"])}))
    common = [n for n in b.nodes if n in a.nodes]
    for n in b.nodes:
        if n not in a.nodes:
            edits.append(AddEdit(node=n, layer=b.nodes[n].layer.name,
                                 params=_changed_params(b.nodes[n]),
                                 inputs=_inputs_of(cb, n), doc=b.spec.nodes[n].doc))
    for n in common:
        if ca["nodes"][n]["layer"] != cb["nodes"][n]["layer"]:
            dropped = {p: None for p in ca["nodes"][n]["inputs"] if p not in cb["nodes"][n]["inputs"]}
            edits.append(SwapEdit(node=n, layer=cb["nodes"][n]["layer"],
                                  params=_changed_params(b.nodes[n]),
                                  inputs=_inputs_of(cb, n) | dropped,
                                  outputs=_renames(a.nodes[n].layer, b.nodes[n].layer)))
    removed = _consumers_first(a, [n for n in a.nodes if n not in b.nodes])
    removes: list[_Edit] = []
    pre: dict[str, Any] = {}
    for n in removed:
        try:
            edit_document(a, edits + _pre_edits(pre) + removes + [RemoveEdit(node=n)])
        except EditError:
            # the automatic rewiring does not give b: connect n's consumers to b's sources first
            data, _ = edit_document(a, edits + _pre_edits(pre) + removes)
            for consumer, port, src, _delay in _edges_of(data, a.registry):
                if src.partition(".")[0] == n and consumer in b.nodes:
                    want = cb["nodes"][consumer]["inputs"].get(port)
                    pre[f"{consumer}.{port}"] = None if want is None else _edge_value(*want)
        removes.append(RemoveEdit(node=n))
    edits += _pre_edits(pre) + removes
    data, _ = edit_document(a, edits)
    have = {(c, p): (s, d) for c, p, s, d in _edges_of(data, a.registry)}
    connect, disconnect = {}, []
    for n in b.nodes:
        for port, edge in cb["nodes"][n]["inputs"].items():
            if have.get((n, port)) != edge:
                connect[f"{n}.{port}"] = _edge_value(*edge)
    for (n, port) in have:
        if n in b.nodes and port not in cb["nodes"][n]["inputs"]:
            disconnect.append(f"{n}.{port}")
    edits += [ConnectEdit(edges=connect)] if connect else []
    edits += [DisconnectEdit(ports=disconnect)] if disconnect else []

    values: dict[str, Any] = {}
    ffi_changed = []
    for n in common:
        if ca["nodes"][n]["layer"] != cb["nodes"][n]["layer"]:
            continue
        pa, pb = ca["nodes"][n]["params"], cb["nodes"][n]["params"]
        for p in pb:
            if pa.get(p) != pb[p]:
                if b.nodes[n].layer.name == FFI_LAYER and p == "enabled":
                    ffi_changed.append(n)
                else:
                    values[f"{n}.{p}"] = _plain(pb[p])
    # `ffi: on|off` switches every FFI node: use it only when all of b's agree
    ffi_states = {cb["nodes"][n]["params"]["enabled"] for n in b.nodes
                  if b.nodes[n].layer.name == FFI_LAYER}
    ffi = next(iter(ffi_states)) if ffi_changed and len(ffi_states) == 1 else None
    if ffi is None:
        for n in ffi_changed:
            values[f"{n}.enabled"] = cb["nodes"][n]["params"]["enabled"]
    if values:
        edits.append(SetEdit(values=values))
    if ffi is not None:
        edits.append(FfiEdit(enabled=bool(ffi)))
    data, _ = edit_document(a, edits)
    have_out = {k: _normal_ref(v, data, a.registry) for k, v in (data.get("outputs") or {}).items()}
    out_changes = {k: v for k, v in cb["outputs"].items() if have_out.get(k) != v}
    out_changes |= {k: None for k in have_out if k not in cb["outputs"]}
    if out_changes:
        edits.append(OutputsEdit(outputs=out_changes))
    return edits


def _consumers_first(graph: Graph, names: list[str]) -> list[str]:
    """``names`` in file order, except that a node comes after the nodes that read it."""
    readers = {n: {e.dst.owner for e in graph.edges if e.src.owner == n and e.dst.owner != n}
               for n in names}
    left, out = list(names), []
    while left:
        pick = next((n for n in left if not (readers[n] & set(left))), left[0])
        out.append(pick)
        left.remove(pick)
    return out


def _pre_edits(pre: dict[str, Any]) -> list[_Edit]:
    connect = {k: v for k, v in pre.items() if v is not None}
    gone = [k for k, v in pre.items() if v is None]
    return ([ConnectEdit(edges=connect)] if connect else []) + \
        ([DisconnectEdit(ports=gone)] if gone else [])


def _inputs_of(c: dict[str, Any], node: str) -> dict[str, Any]:
    return {p: _edge_value(s, d) for p, (s, d) in c["nodes"][node]["inputs"].items()}


def _renames(old, new) -> dict[str, str]:
    """A single-output layer swapped for another: its consumers follow the new port."""
    if len(old.outputs) == 1 and len(new.outputs) == 1 and list(old.outputs) != list(new.outputs):
        return {next(iter(old.outputs)): next(iter(new.outputs))}
    return {}


def _normal_ref(text: str, data: dict[str, Any], registry: Registry) -> str:
    """``node`` → ``node.port`` for a single-output node; graph inputs stay bare."""
    owner, dot, port = str(text).partition(".")
    if dot or owner in (data.get("inputs") or {}) or owner not in data.get("nodes", {}):
        return str(text)
    try:
        outputs = registry.get(data["nodes"][owner]["layer"]).outputs
    except RegistryError:
        return str(text)
    return f"{owner}.{next(iter(outputs))}" if len(outputs) == 1 else str(text)


def _edges_of(data: dict[str, Any], registry: Registry):
    """(consumer, port, normalised source, delay) of every input edge in a document."""
    for name, node in (data.get("nodes") or {}).items():
        for port, value in (node.get("inputs") or {}).items():
            src, delay = _edge(value)
            yield name, port, _normal_ref(src, data, registry), delay


def _plain(value):
    return int(value) if isinstance(value, float) and value.is_integer() else value


def _changed_params(node) -> dict[str, Any]:
    """A node's parameter values that differ from its layer's defaults."""
    defaults = type(node.params)().model_dump(mode="json")
    values = node.params.model_dump(mode="json")
    return {k: _plain(v) for k, v in values.items() if defaults.get(k) != v}


def same_model(a: Graph, b: Graph) -> bool:
    """True when the two graphs compute the same thing (names and comments aside)."""
    return canonical(a) == canonical(b)


def format_edits(edits: Iterable[_Edit], width: int = 100) -> str:
    """The edits as a YAML list: ``- kind: body``, the body on one line where it fits."""
    import yaml

    def flow(value) -> str:
        return yaml.safe_dump(value, default_flow_style=True, sort_keys=False, width=10_000,
                              allow_unicode=True).strip().removesuffix("...").strip()

    out = []
    for edit in edits:
        body = edit.to_data()
        line = f"- {edit.kind}: {body if isinstance(edit, FfiEdit) else flow(body)}"
        if len(line) <= width or not isinstance(body, dict):
            out.append(line)
            continue
        out.append(f"- {edit.kind}:")
        for key, value in body.items():
            out.append(f"    {flow({key: value})[1:-1]}")
    return "\n".join(out) + ("\n" if out else "")


__all__ = ["EDIT_KINDS", "EditError", "apply_edits", "canonical", "diff_graphs", "edit_document",
           "edit_to_data",
           "format_edits", "parse_edit", "parse_edits", "same_model"]
