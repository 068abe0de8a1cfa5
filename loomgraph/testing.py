"""A conformance check for layer types, for plugin authors and our own tests.

Call it from a test::

    from loomgraph.testing import check_layer

    def test_my_layer_conforms():
        check_layer(MyLayer)

It checks the declarations (as the registry does), that the kernel takes the
arguments of the calling convention, that it overwrites every output, that it
is deterministic, and that the compiled kernel and its pure-Python source
agree.  It raises AssertionError naming the first problem.

A layer with a row form also calls :func:`check_row_form`, which checks that
the row passes give exactly the kernel's numbers however the rows are split
into bands.
"""

from __future__ import annotations

import inspect
from typing import Any, Mapping

import numpy as np

from .compile.fusion import validate_row_form
from .model.layer import Context, Layer, kernel_args, kernel_arity
from .model.ports import Port
from .model.registry import check_layer_class
from .model.shapes import bind_port


def _shape(port: Port, ctx: Context) -> tuple[int, ...]:
    return bind_port(port, ctx.height, ctx.width)


def _random_value(port: Port, shape, rng) -> np.ndarray:
    if port.kind == "flag":
        return rng.random(shape) < 0.5
    return (rng.random(shape) * 255).astype(port.dtype)


def make_inputs(layer: type[Layer], params, ctx: Context, rng) -> list[np.ndarray]:
    """Random input values for every input port (with its window)."""
    values = []
    for name, port in layer.inputs.items():
        window = layer.window_of(name, params, ctx)
        shape = ((window,) if window else ()) + _shape(port, ctx)
        values.append(_random_value(port, shape, rng))
    return values


def call_kernel(layer: type[Layer], params, ctx: Context, inputs, *, t: int = 5, python: bool = False,
                state: Mapping[str, np.ndarray] | None = None) -> list[np.ndarray]:
    """Call the kernel once on ``inputs``; returns the outputs (NaN-filled beforehand)."""
    outputs = []
    for port in layer.outputs.values():
        out = np.empty(_shape(port, ctx), dtype=port.dtype)
        out[...] = np.nan if port.dtype.kind == "f" else 0
        outputs.append(out)
    state = dict(state) if state is not None else layer.initial_state(params, ctx)
    kernel = layer.kernel.py_func if python and hasattr(layer.kernel, "py_func") else layer.kernel
    # the state record as the step-by-step executor gives it to this kind of kernel
    plain = not hasattr(kernel, "py_func")
    args = kernel_args(layer, inputs, outputs, state, t, layer.constants(params, ctx), plain)
    kernel(*args)
    return outputs


def check_layer(layer: type[Layer], *, params: Mapping[str, Any] | None = None,
                size: tuple[int, int] = (6, 8), fps: float = 30.0, seed: int = 0) -> None:
    """Run the core checks on one layer type; raise AssertionError on the first failure."""
    check_layer_class(layer)
    p = layer.Params.model_validate(dict(params or {}))
    ctx = Context(fps=fps, height=size[0], width=size[1])
    state = layer.initial_state(p, ctx)
    missing = [n for n in layer.state if n not in state]
    assert not missing, f"{layer.name}: initial_state() lacks {missing}"
    shapes = {n: (tuple(a.shape), np.dtype(a.dtype)) for n, a in state.items()}
    declared = {n: (tuple(shape), np.dtype(dtype))
                for n, (shape, dtype) in layer.state_shapes(p, ctx).items()}
    assert declared == shapes, (f"{layer.name}: state_shapes() {declared} differ from the "
                                f"arrays initial_state() makes {shapes}")

    n_args = kernel_arity(layer, layer.constants(p, ctx))
    func = getattr(layer.kernel, "py_func", layer.kernel)
    sig = inspect.signature(func)
    if not any(q.kind == q.VAR_POSITIONAL for q in sig.parameters.values()):
        assert len(sig.parameters) == n_args, (
            f"{layer.name}: kernel takes {len(sig.parameters)} arguments but the calling convention "
            f"passes {n_args} (inputs, outputs, state, [t], constants)")

    rng = np.random.default_rng(seed)
    inputs = make_inputs(layer, p, ctx, rng)
    first = call_kernel(layer, p, ctx, inputs, state=_copy(state))
    for name, out in zip(layer.outputs, first):
        if out.dtype.kind == "f":
            assert not np.isnan(out).any(), f"{layer.name}: kernel left output {name!r} partly unwritten"
    again = call_kernel(layer, p, ctx, inputs, state=_copy(state))
    for name, a, b in zip(layer.outputs, first, again):
        assert np.array_equal(a, b), f"{layer.name}: output {name!r} differs between two identical calls"
    if hasattr(layer.kernel, "py_func"):
        py = call_kernel(layer, p, ctx, inputs, python=True, state=_copy(state))
        for name, a, b in zip(layer.outputs, first, py):
            assert np.allclose(a, b, rtol=1e-4, atol=1e-3), (
                f"{layer.name}: output {name!r} differs between the compiled kernel and its Python source")


def _copy(state: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    return {k: np.array(v, copy=True) for k, v in state.items()}


def check_row_form(layer, *, params=None, size=(7, 9), fps: float = 30.0, seed: int = 0,
                   bands=(1, 2, 3)) -> None:
    """Check that a layer's row form gives exactly what its kernel gives.

    Runs the kernel once and the row passes with the rows split into each of
    ``bands`` bands, on random inputs; raises AssertionError on any difference
    (bit for bit).  Plugin authors call it from a test next to :func:`check_layer`.
    """
    validate_row_form(layer)
    assert layer.has_row_form(), f"{layer.name}: no jitted row form"
    p = layer.Params.model_validate(dict(params or {}))
    ctx = Context(fps=fps, height=size[0], width=size[1])
    rng = np.random.default_rng(seed)
    inputs = make_inputs(layer, p, ctx, rng)
    for i, port in enumerate(layer.inputs.values()):   # signed, sparse values as well
        if inputs[i].dtype.kind == "f":
            inputs[i] = inputs[i] - np.float32(96.0)
            inputs[i][rng.random(inputs[i].shape) < 0.3] = 0
    t = 5
    expected = call_kernel(layer, p, ctx, inputs, t=t)
    for n_bands in bands:
        outputs = [np.full_like(e, np.nan) if e.dtype.kind == "f" else np.zeros_like(e)
                   for e in expected]
        args = kernel_args(layer, inputs, outputs, layer.initial_state(p, ctx), t,
                           layer.constants(p, ctx))
        part = np.zeros((ctx.height + 1, max(1, layer.row_partials)), np.float64)
        edges = [ctx.height * b // n_bands for b in range(n_bands + 1)]
        for rp in layer.rows:
            for y0, y1 in zip(edges[:-1], edges[1:]):
                rp.kernel(y0, y1, part, *args)
            if rp.finish is not None:
                rp.finish(part, *args)
        for name, a, b in zip(layer.outputs, expected, outputs):
            same = np.array_equal(a, b, equal_nan=a.dtype.kind == "f")
            assert same, (f"{layer.name}: row form output {name!r} differs from the kernel's "
                          f"with {n_bands} band(s)")
