"""The thin public API: the names of `loomgraph`, imported when first used, and the
compiler (with Numba) only when a graph first runs."""

import json
import subprocess
import sys

import pytest

import loomgraph

from .conftest import REPO

PUBLIC = ["Graph", "Layer", "LayerParams", "Context", "Port", "Result", "LoomgraphError",
          "load", "loads", "param", "state_record"]


def test_the_public_names_are_there():
    for name in PUBLIC:
        assert getattr(loomgraph, name) is not None, name
        assert name in dir(loomgraph)
    assert loomgraph.Graph.__module__ == "loomgraph.api.graph"
    assert isinstance(loomgraph.load("tpm"), loomgraph.Graph)
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        loomgraph.nonsense


def test_import_loomgraph_imports_neither_numba_nor_the_compiler():
    code = """if True:
        import json, sys
        def seen():
            return ["numba" in sys.modules, "loomgraph.compile.compiler" in sys.modules]
        steps = []
        import loomgraph
        steps.append(seen())
        graph = loomgraph.load("tpm")
        steps.append(seen())
        import numpy as np
        graph.run(np.zeros((2, 24, 32), np.float32), fps=30, mode="interpreted")
        steps.append(seen())
        print(json.dumps(steps))
    """
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=REPO, check=True)
    imported, loaded, ran = json.loads(out.stdout)
    assert imported == [False, False]     # import loomgraph: neither
    assert loaded[1] is False             # loading a graph (its layers are Numba kernels)
    assert ran == [True, True]            # the first run brings the runtime and the compiler
