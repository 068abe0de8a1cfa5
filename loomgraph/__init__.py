"""loomgraph — dataflow graphs of bio-inspired vision layers (LGMD1, DLMCE).

>>> import loomgraph
>>> g = loomgraph.load("graphs/tpm.yaml")
>>> r = g.run(frames, fps=30)
>>> r.outputs["nmp"], r.alarm_frame
"""

from .errors import LoomgraphError
from .graph import Graph, load, loads
from .layer import Context, Layer, LayerParams, param
from .ports import Port
from .result import Result

__version__ = "0.1.0"
__all__ = ["Graph", "Layer", "LayerParams", "Context", "Port", "Result", "LoomgraphError",
           "load", "loads", "param", "__version__"]
