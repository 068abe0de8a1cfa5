"""Ablation studies and parameter sweeps: graph edits × parameters × datasets, on Dask.

>>> from loomgraph.sweep import load_sweep, run_sweep
>>> sweep = load_sweep("examples/sweeps/noise_study.yaml")      # doctest: +SKIP
>>> len(sweep.tasks)                                             # doctest: +SKIP
54
>>> run_sweep(sweep, "out/sweeps/noise_study", workers=2)        # doctest: +SKIP

* :mod:`.schema` — the sweep file format;
* :mod:`.loader` — validating it and expanding it into tasks;
* :mod:`.params`, :mod:`.datasets`, :mod:`.metrics` — parameter points,
  sequences, what is measured;
* :mod:`.tasks` — one task, and running it on a worker;
* :mod:`.storage` — the results folder and its write-once guarantees;
* :mod:`.runner` — the Dask client loop; :mod:`.tables` — the CSV tables.
"""

from .loader import Sweep, load_sweep
from .runner import RunReport, run_sweep
from .storage import Store

__all__ = ["RunReport", "Store", "Sweep", "load_sweep", "run_sweep"]
