"""Stepping a stateful layer kernel frame by frame, as the executors do."""

import numpy as np

from loomgraph.model.layer import Context
from loomgraph.model.shapes import bind_port
from loomgraph.testing import call_kernel


class Stepper:
    def __init__(self, layer, size=(48, 64), fps=30.0, **params):
        self.layer = layer
        self.params = layer.Params(**params)
        self.ctx = Context(fps=fps, height=size[0], width=size[1])
        self.state = layer.initial_state(self.params, self.ctx)

    def __call__(self, *inputs):
        """One frame; optional inputs left off the end get what an unconnected port gets
        (zeros, ``False`` for flags)."""
        given = [np.asarray(i) for i in inputs]
        for port in list(self.layer.inputs.values())[len(given):]:
            if port.optional:
                given.append(np.zeros(bind_port(port, self.ctx.height, self.ctx.width), port.dtype))
        return call_kernel(self.layer, self.params, self.ctx, given, state=self.state)
