"""Parameter points of a sweep: grids (cartesian products) and seeded random search.

A point is a set of overrides ``{"node.param" | "graph_param": value}`` applied
with :meth:`loomgraph.Graph.with_params`.  The points of a sweep are the union
of its blocks' points, in order, without duplicates; a sweep without blocks
has one point, the models as they are (label ``baseline``).

Random search draws ``samples`` points from ``space`` with NumPy's PCG64
generator seeded by ``seed``, so a sweep file always means the same points:
``uniform: [lo, hi]``, ``loguniform: [lo, hi]`` (uniform in log), ``randint:
[lo, hi]`` (both ends included) and ``choice: [a, b, ...]``.  Drawn floats
are rounded to 4 significant digits, which keeps labels readable.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .schema import DISTRIBUTIONS, GridBlock, RandomBlock

BASELINE = "baseline"


@dataclass(frozen=True)
class Point:
    label: str
    overrides: tuple[tuple[str, Any], ...]     # ordered, hashable
    block: int | None                          # index of the block that made it
    models: tuple[str, ...] | None             # None: every model

    @property
    def values(self) -> dict[str, Any]:
        return dict(self.overrides)


def label_of(values: dict[str, Any]) -> str:
    return ",".join(f"{k}={v}" for k, v in values.items()) or BASELINE


#: the most points one grid block may expand to, as ``random.samples`` (schema.py) caps draws
MAX_GRID_POINTS = 1_000_000


class SpaceProblem(ValueError):
    def __init__(self, message: str, sub: tuple = ()):
        super().__init__(message)
        self.sub = sub


def block_points(index: int, block: GridBlock | RandomBlock) -> list[Point]:
    models = tuple(block.models) if block.models is not None else None
    if isinstance(block, GridBlock):
        for key, values in block.grid.items():
            if not values:
                raise SpaceProblem("an empty list gives no points", ("grid", key))
        keys = list(block.grid)
        size = math.prod(len(values) for values in block.grid.values())
        if size > MAX_GRID_POINTS:
            raise SpaceProblem(f"the grid has {size:,} points, more than the {MAX_GRID_POINTS:,} "
                               "a sweep may hold (the cap of random.samples too); split it into "
                               "several sweeps or sample it with random:", ("grid",))
        combos = itertools.product(*block.grid.values()) if keys else [()]
        return [_point(dict(zip(keys, combo)), index, models) for combo in combos]
    spec = block.random
    rng = np.random.Generator(np.random.PCG64(spec.seed))
    draws = []
    for _ in range(spec.samples):
        values = {}
        for key, dist in spec.space.items():
            values[key] = _draw(rng, key, dist)
        draws.append(_point(values, index, models))
    return draws


def _point(values: dict[str, Any], index: int, models) -> Point:
    return Point(label_of(values), tuple(values.items()), index, models)


def parse_distribution(key: str, raw: dict[str, Any]):
    if not isinstance(raw, dict) or len(raw) != 1 or next(iter(raw)) not in DISTRIBUTIONS:
        raise SpaceProblem("a distribution is one of " + ", ".join(
            f"{{{k}: ...}}" for k in DISTRIBUTIONS), ("random", "space", key))
    kind = next(iter(raw))
    return kind, DISTRIBUTIONS[kind].model_validate(raw)


def _draw(rng: np.random.Generator, key: str, dist) -> Any:
    if hasattr(dist, "uniform"):
        lo, hi = dist.uniform
        _check_range(key, lo, hi)
        return _round(rng.uniform(lo, hi))
    if hasattr(dist, "loguniform"):
        lo, hi = dist.loguniform
        _check_range(key, lo, hi)
        if lo <= 0:
            raise SpaceProblem("loguniform needs bounds > 0", ("random", "space", key))
        return _round(math.exp(rng.uniform(math.log(lo), math.log(hi))))
    if hasattr(dist, "randint"):
        lo, hi = dist.randint
        _check_range(key, lo, hi)
        return int(rng.integers(lo, hi, endpoint=True))
    return dist.choice[int(rng.integers(0, len(dist.choice)))]


def _check_range(key: str, lo, hi) -> None:
    if hi < lo:
        raise SpaceProblem(f"the range [{lo}, {hi}] is empty: write [low, high]",
                           ("random", "space", key))


def _round(value: float, digits: int = 4) -> float:
    if value == 0 or not math.isfinite(value):
        return float(value)
    return float(f"{value:.{digits}g}")


def union(points: list[Point]) -> list[Point]:
    """Points in order without duplicates (same overrides and model restriction)."""
    seen, out = set(), []
    for p in points:
        key = (tuple(sorted((k, str(v)) for k, v in p.overrides)), p.models)
        if key not in seen:
            seen.add(key)
            out.append(p)
    return out
