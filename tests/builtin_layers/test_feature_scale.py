import numpy as np

from loomgraph.layers.feature_scale import FeatureScale, best_scale
from loomgraph.layer import Context

from ._zoom import photo, zoom
from .helpers import run

CTX = Context(30.0, 96, 128)


def test_template_matching_finds_the_zoom_factor():
    before = photo()
    after = zoom(before, 1.3)
    centre = (63.5, 47.5)
    off = (73.5, 47.5)                            # a point 10 px right of the centre moves to 13 px
    scales = (1.0, 1.1, 1.2, 1.3, 1.4, 1.5)
    s, err, err_one = best_scale(before, after, off, (63.5 + 13.0, 47.5), 6, scales, 2)
    assert s == 1.3 and err < 0.8 * err_one
    s, _, _ = best_scale(before, before, centre, centre, 6, scales, 2)
    assert s == 1.0


def test_expanding_keypoints_confirm_a_zoom():
    before = photo()
    for detector in ("surf", "sift"):
        ratio, expanding, alarm = run(FeatureScale, [zoom(before, 1.3), before], ctx=CTX,
                                      detector=detector)
        assert expanding[0] >= 2 and 1.1 <= ratio[0] <= 1.5 and alarm[0], detector


def test_a_static_scene_does_not_alarm():
    frame = photo()
    ratio, expanding, alarm = run(FeatureScale, [frame, frame], ctx=CTX)
    assert expanding[0] == 0 and ratio[0] == 1.0 and not alarm[0]
    assert np.isfinite(ratio[0])
