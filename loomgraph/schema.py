"""The strict schema of a graph file (format version 1).

.. code-block:: yaml

    loomgraph: 1                 # format version (required)
    name: tpm
    description: ...
    fps: 30                      # default frame rate; a video's own fps wins
    size: [96, 128]              # processing frame size H, W, or `native` (the input's)
    params:                      # graph-level constants, used as $name in nodes
      t_c: 10
    inputs:
      luminance: frame           # input name: port kind
    nodes:
      photoreceptor:
        layer: photoreceptor     # a registered layer type
        params: {alpha: 0.04}
        inputs:
          luminance: luminance   # "node.port", or a graph input's name
      lateral_on:
        layer: lateral_inhibition
        inputs:
          x: {from: denoise_on.d, delay: 1}
    outputs:
      nmp: nmp.nmp               # output name: "node.port"
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

FORMAT_VERSION = 1


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class EdgeSpec(Strict):
    """One input edge: the source ``node.port`` and a delay in whole frames."""

    from_: str = Field(alias="from", min_length=1)
    delay: int = Field(0, ge=0, le=10_000)

    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class NodeSpec(Strict):
    layer: str = Field(min_length=1)
    params: dict[str, Any] = Field(default_factory=dict)
    inputs: dict[str, str | EdgeSpec] = Field(default_factory=dict)
    doc: str = ""

    @field_validator("params", "inputs", mode="before")
    @classmethod
    def _none_is_empty(cls, value: Any) -> Any:
        return {} if value is None else value


class GraphSpec(Strict):
    loomgraph: int = Field(ge=1)
    name: str = Field(min_length=1)
    description: str = ""
    fps: float = Field(30.0, gt=0, le=100_000)
    size: tuple[int, int] | Literal["native"] = (96, 128)
    params: dict[str, Any] = Field(default_factory=dict)
    inputs: dict[str, Literal["frame", "rgb", "scalar", "flag"]] = Field(min_length=1)
    nodes: dict[str, NodeSpec] = Field(min_length=1)
    outputs: dict[str, str] = Field(default_factory=dict)
    probes: list[str] = Field(default_factory=list)

    @field_validator("size")
    @classmethod
    def _positive_size(cls, value):
        if value != "native" and not all(1 <= v <= 65_536 for v in value):
            raise ValueError("each of H and W must be between 1 and 65536")
        return value

    @field_validator("params", "outputs", mode="before")
    @classmethod
    def _none_is_empty(cls, value: Any) -> Any:
        return {} if value is None else value
