import numpy as np
import pytest

from loomgraph.stimuli import generate
from loomgraph.stimuli.camera import camera, darken_and_record
from loomgraph.stimuli.ground_truth import motion_ground_truth


def test_shot_noise_is_poisson_and_mean_preserving():
    half = np.full((200, 200), 100.0, np.float32)
    out = camera(half, photons=25, read_noise=0, white=200, seed=0)   # lambda = 12.5
    electrons = out / (200 / 25)
    assert electrons.mean() == pytest.approx(12.5, rel=0.02)
    assert electrons.var() == pytest.approx(12.5, rel=0.05)          # Poisson: var = mean


def test_quantised_whole_levels_and_clipped():
    out = camera(np.full((50, 50), 250.0), photons=4, read_noise=3, seed=1)
    assert np.all(out == np.round(out)) and out.min() >= 0 and out.max() <= 255


def test_more_photons_less_noise_and_seeded():
    img = np.full((100, 100), 50.0)
    noisy = camera(img, photons=10, white=50, seed=2)
    clean = camera(img, photons=1000, white=50, seed=2)
    assert noisy.std() > 3 * clean.std()
    np.testing.assert_array_equal(noisy, camera(img, photons=10, white=50, seed=2))
    assert not np.array_equal(noisy, camera(img, photons=10, white=50, seed=3))


def test_applies_to_colour_images_and_checks_its_arguments():
    rgb = np.full((8, 8, 3), 120.0)
    assert camera(rgb, photons=50, seed=0).shape == (8, 8, 3)
    with pytest.raises(ValueError, match="photons"):
        camera(rgb, photons=0)


def test_dim_stimulus_takes_camera_options():
    clean = generate("dim_looming", {"peak": 25}, size=(24, 32))
    noisy = generate("dim_looming", {"peak": 25, "photons": 25}, size=(24, 32), seed=4)
    assert clean.max() == pytest.approx(25.0)
    assert noisy.shape == clean.shape and not np.array_equal(noisy, clean)
    np.testing.assert_array_equal(
        noisy, darken_and_record(generate("looming", size=(24, 32)), peak=25, photons=25, seed=4))


def test_ground_truth_is_the_change_over_a_five_frame_window():
    frames = np.zeros((10, 3, 4), np.float32)
    frames[3:, 1, 1] = 200.0          # the pixel changes between frames 2 and 3 only
    truth = motion_ground_truth(frames, window=5)
    assert [bool(truth[t, 1, 1]) for t in range(10)] == [False] * 3 + [True] * 5 + [False] * 2
    assert truth.sum() == 5
