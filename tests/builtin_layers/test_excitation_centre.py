import numpy as np

from loomgraph.layers.excitation_centre import ExcitationCentre

from ._stepper import Stepper


def test_the_bearing_is_the_centroid_of_the_excess_over_the_floor():
    step = Stepper(ExcitationCentre, size=(4, 8), floor=0.5)
    cue = np.zeros((4, 8), np.float32)
    cue[1, 2] = 1.5          # excess 1.0 at the centre of cell (1, 2): x 2.5 / 8, y 1.5 / 4
    cue[3, 6] = 3.5          # excess 3.0 at x 6.5 / 8, y 3.5 / 4
    cue[0, 0] = 0.4          # under the floor: no excitation
    bx, by = step(cue)
    assert bx[0] == np.float64((1.0 * 2.5 + 3.0 * 6.5) / 4.0 / 8)
    assert by[0] == np.float64((1.0 * 1.5 + 3.0 * 3.5) / 4.0 / 4)


def test_no_excitation_gives_no_bearing():
    step = Stepper(ExcitationCentre, size=(3, 3), floor=0.6)
    bx, by = step(np.full((3, 3), 0.25, np.float32))
    assert bx[0] == -1.0 and by[0] == -1.0
