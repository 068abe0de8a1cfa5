"""The built-in neuron library of loomgraph.

It is registered through the entry-point group ``loomgraph.layers`` exactly
like a third-party plugin (see ``builtin`` in pyproject.toml).  Each module is
one layer type named after the thesis' stage; the docstrings give the equation
and the thesis equation number.
"""

from __future__ import annotations


def builtin_layers():
    """All built-in layer types (the entry point ``loomgraph.layers: builtin``)."""
    from .alarm import Alarm
    from .competition import Competition
    from .denoise import Denoise
    from .feed_forward_inhibition import FeedForwardInhibition
    from .lateral_inhibition import LateralInhibition
    from .log_compression import LogCompression
    from .nmp import NormalisedMembranePotential
    from .photoreceptor import Photoreceptor
    from .rectification import OnOff
    from .spiking import Spiking
    from .summation import Summation

    return [Photoreceptor, OnOff, Denoise, LateralInhibition, Summation, LogCompression,
            Competition, NormalisedMembranePotential, Spiking, Alarm, FeedForwardInhibition]
