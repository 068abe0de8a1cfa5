"""What a user names on the command line: graph files, frame sizes, ``--set``
values and inputs.

Used by the commands, the sweep loader and the benchmarks alike.
"""

from __future__ import annotations

from pathlib import Path

from .errors import ParameterError
from .media import open_source

REPO_GRAPHS = Path(__file__).resolve().parents[1] / "graphs"


def graph_path(text: str) -> Path:
    """A graph file path; a bare name like ``tpm`` means ``graphs/tpm.yaml``."""
    path = Path(text)
    if path.exists() or path.suffix in (".yaml", ".yml"):
        return path
    candidate = REPO_GRAPHS / f"{text}.yaml"
    return candidate if candidate.exists() else path


def parse_size(text: str | None) -> tuple[int, int] | None:
    """``HxW`` → (H, W); None stays None."""
    if text is None:
        return None
    try:
        h, w = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ParameterError(f"--size {text!r}: write it as HxW, e.g. 96x128") from None
    if h < 1 or w < 1:
        raise ParameterError(f"--size {text!r}: both sides must be at least 1")
    return h, w


def parse_sets(items: list[str]) -> dict[str, str]:
    """``NODE.PARAM=VALUE`` items (``--set``) → {NODE.PARAM: VALUE}."""
    out = {}
    for item in items or []:
        key, eq, value = item.partition("=")
        if not eq or not key:
            raise ParameterError(f"--set {item!r}: write it as NODE.PARAM=VALUE")
        out[key.strip()] = value.strip()
    return out


def parse_stimulus(spec: str) -> tuple[str, dict[str, str]]:
    """``stimulus:NAME[:k=v,k=v]`` → (``stimulus:NAME``, overrides)."""
    prefix, name, rest = spec.split(":", 2) if spec.count(":") >= 2 else (*spec.split(":", 1), "")
    overrides = parse_sets([p for p in rest.split(",") if p]) if rest else {}
    return f"{prefix}:{name}", overrides


def open_input(spec: str, size, fps):
    """The input a user names (a file, folder, array file or ``stimulus:NAME[:k=v,…]``)
    as a :class:`~loomgraph.media.FrameSource`; a stimulus is rendered at ``size`` and ``fps``."""
    overrides = None
    if spec.startswith("stimulus:"):
        spec, overrides = parse_stimulus(spec)
    return open_source(spec, stimulus_size=size, stimulus_fps=fps or 30.0,
                       stimulus_overrides=overrides)
