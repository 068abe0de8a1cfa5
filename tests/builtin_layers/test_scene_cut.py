import numpy as np

from loomgraph.layers.scene_cut import SceneCut

from ._stepper import Stepper


def _scene(seed, shift):
    rng = np.random.default_rng(seed)
    base = rng.uniform(0, 255, (12, 16)).repeat(4, 0).repeat(4, 1)
    return np.roll(base, shift, axis=1).astype(np.float32)


def test_a_cut_is_flagged_once_and_motion_or_dimming_is_not():
    step = Stepper(SceneCut, size=(48, 64))
    flags = []
    for t in range(20):                                  # a slowly panning scene
        (cut,) = step(_scene(1, t // 4))
        flags.append(bool(cut[0]))
    (cut,) = step(_scene(1, 5) * 0.3)                    # the same scene dimmed
    flags.append(bool(cut[0]))
    assert not any(flags)
    (cut,) = step(_scene(2, 0))                          # another shot
    assert cut[0]
    (cut,) = step(_scene(2, 0))
    assert not cut[0]


def _disk(radius, size=(48, 64), lum=255.0, background=0.0):
    yy, xx = np.mgrid[:size[0], :size[1]]
    inside = (yy - size[0] / 2) ** 2 + (xx - size[1] / 2) ** 2 < radius ** 2
    return np.where(inside, lum, background).astype(np.float32)


def test_the_correlation_statistic_ignores_a_growing_disk_and_a_flash_but_not_a_new_shot():
    step = Stepper(SceneCut, size=(48, 64), statistic="correlation", min_change=0.15, ratio=2)
    flags = [bool(step(_disk(r))[0][0]) for r in range(4, 20)]     # a white disk looming
    flags.append(bool(step(_disk(19) * 0.3 + 40)[0][0]))           # gain and offset change
    assert not any(flags)
    (cut,) = step(_scene(3, 0))                                     # another shot
    assert cut[0]


def test_the_levels_statistic_takes_a_growing_white_disk_for_a_cut():
    # why collision.yaml uses the correlation: the brightness-normalised levels jump as a
    # white disk on black fills the view
    from loomgraph.stimuli import generate
    loom = generate("looming", {"object_lum": 255, "background_lum": 0})
    levels = Stepper(SceneCut, size=loom.shape[1:])
    correlation = Stepper(SceneCut, size=loom.shape[1:], statistic="correlation",
                          min_change=0.15, ratio=2)
    assert any(bool(levels(f)[0][0]) for f in loom)
    assert not any(bool(correlation(f)[0][0]) for f in loom)


def test_a_jump_sooner_than_the_shortest_shot_after_a_cut_is_not_another_cut():
    frames = [_scene(1, 0)] * 5 + [_scene(2, 0), _scene(3, 0)] + [_scene(3, 0)] * 20 + [_scene(4, 0)]
    for min_shot, expected in ((0.0, [5, 6, 27]), (0.1, [5, 27])):   # 0.1 s = 3 frames
        step = Stepper(SceneCut, size=(48, 64), min_shot=min_shot)
        cuts = [t for t, f in enumerate(frames) if step(f)[0][0]]
        assert cuts == expected, (min_shot, cuts)


def test_a_clip_that_starts_with_large_changes_still_detects_a_cut():
    # the first change measured is the typical change, whatever its size: a clip that pans
    # from its first frame does not hide every later cut
    step = Stepper(SceneCut, size=(48, 64), statistic="correlation", min_change=0.15, ratio=2)
    rng = np.random.default_rng(5)
    flags = [bool(step(rng.uniform(0, 255, (48, 64)).astype(np.float32) * 0.2
                        + _scene(1, t) * 0.8)[0][0]) for t in range(12)]
    assert not any(flags)
    (cut,) = step(_disk(20))
    assert cut[0]
