"""loomgraph — dataflow graphs of bio-inspired vision layers (LGMD1, DLMCE).

>>> import loomgraph
>>> g = loomgraph.load("tpm")            # a bundled graph by name, or a path
>>> r = g.run(frames, fps=30)
>>> r.outputs["nmp"], r.alarm_frame

The public names are imported when first used, so ``import loomgraph`` itself is quick: the
graph model comes with :func:`load`, and the compiler and Numba with the first run.
"""

import importlib as _importlib
import importlib.util as _importlib_util
from pathlib import Path as _Path
from typing import TYPE_CHECKING

# The repository's top-level layers/, graphs/ and benchmarks/ folders are installed as
# loomgraph.layers, loomgraph.graphs and loomgraph.benchmarks (pyproject's package-dir).
# Run from a source tree that was never installed, they are found next to this package.
if _importlib_util.find_spec(f"{__name__}.layers") is None:  # pragma: no cover
    __path__.append(str(_Path(__file__).resolve().parents[1]))

__version__ = "0.1.0"

# public name -> the module that defines it
_PUBLIC = {
    "Graph": "loomgraph.api.graph", "load": "loomgraph.api.graph", "loads": "loomgraph.api.graph",
    "Layer": "loomgraph.model.layer", "LayerParams": "loomgraph.model.layer",
    "Context": "loomgraph.model.layer", "param": "loomgraph.model.layer",
    "Port": "loomgraph.model.ports", "Result": "loomgraph.engine.result",
    "state_record": "loomgraph.model.state",
    "LoomgraphError": "loomgraph.model.errors",
}
__all__ = ["Graph", "Layer", "LayerParams", "Context", "Port", "Result", "LoomgraphError",
           "load", "loads", "param", "state_record", "__version__"]

if TYPE_CHECKING:
    from .api.graph import Graph, load, loads
    from .engine.result import Result
    from .model.errors import LoomgraphError
    from .model.layer import Context, Layer, LayerParams, param
    from .model.ports import Port
    from .model.state import state_record


def __getattr__(name: str):
    """A public name, imported on first use (PEP 562)."""
    module = _PUBLIC.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(_importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_PUBLIC))
