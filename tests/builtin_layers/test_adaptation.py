import numpy as np

from loomgraph.layers.adaptation import Adaptation

from ._stepper import Stepper


def test_a_steady_response_adapts_away_and_a_new_one_stands_out():
    step = Stepper(Adaptation, size=(2, 3), time_constant=0.2)      # 6 frames at 30 fps
    steady = np.full((2, 3), 4.0, np.float32)
    no = np.array([False])
    (first,) = step(steady, no)
    assert np.allclose(first, 0.0)                  # warm start: nothing is new at first
    for _ in range(30):
        (y,) = step(steady, no)
    assert np.allclose(y, 0.0, atol=1e-3)
    (y,) = step(steady + 6.0, no)
    assert np.allclose(y, 6.0, atol=1e-2)
    for _ in range(60):
        (y,) = step(steady + 6.0, no)
    assert y.max() < 0.01


def test_repeated_frames_do_not_move_the_baseline():
    step = Stepper(Adaptation, size=(1, 1), time_constant=0.1)
    no, yes = np.array([False]), np.array([True])
    step(np.zeros((1, 1), np.float32), no)
    for _ in range(50):
        (y,) = step(np.full((1, 1), 5.0, np.float32), yes)
    assert y[0, 0] == 5.0


def test_a_negative_baseline_is_not_subtracted():
    step = Stepper(Adaptation, size=(1, 1), time_constant=0.1)
    no = np.array([False])
    for _ in range(20):
        step(np.full((1, 1), -3.0, np.float32), no)
    (y,) = step(np.full((1, 1), 2.0, np.float32), no)
    assert y[0, 0] == 2.0
