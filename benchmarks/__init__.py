"""Yardsticks for ``loomgraph bench``: the same models written without the framework.

* :mod:`loomgraph.benchmarks.tpm_numpy` — TPM in plain, vectorised numpy, one frame at a
  time (what a straightforward port of the thesis' MATLAB code looks like);
* :mod:`loomgraph.benchmarks.tpm_fused` — TPM hand-fused into one Numba function that
  loops over the frames itself (what an expert would write for one model).

Both read their parameters from a TPM graph, so they compute the graph's
numbers (``tests/test_bench.py`` checks it) and the ratios that ``loomgraph
bench`` prints compare like with like.  ``benchmarks/RESULTS.md`` holds the
measured table.
"""
