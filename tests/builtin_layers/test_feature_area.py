from loomgraph.layers.feature_area import FeatureArea, hull_area
from loomgraph.layer import Context

from ._zoom import photo, zoom
from .helpers import run

CTX = Context(30.0, 96, 128)


def test_hull_ratio_of_a_known_zoom_within_10_percent():
    before = photo()
    for s in (1.1, 1.2):
        ratio, matches, alarm = run(FeatureArea, [zoom(before, s), before], ctx=CTX)
        assert abs(ratio[0] - s * s) <= 0.1 * s * s, (s, ratio[0])
        assert matches[0] >= 10
        assert alarm[0] == (ratio[0] > 1.2)      # the default empirical threshold


def test_a_static_scene_does_not_alarm():
    frame = photo()
    ratio, _, alarm = run(FeatureArea, [frame, frame], ctx=CTX)
    assert ratio[0] == 1.0 and not alarm[0]


def test_hull_area_of_a_square():
    import numpy as np
    assert hull_area(np.array([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]], float)) == 4.0
