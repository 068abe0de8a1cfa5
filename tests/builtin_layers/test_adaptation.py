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


def test_the_baseline_follows_the_time_constant_exactly():
    # λ = 1 − exp(−1 / (τ · fps)); warm start B = x1; then y2 = x2 − x1 and
    # y3 = x2 − (x1 + λ (x2 − x1)) = exp(−1 / (τ · fps)) · (x2 − x1)
    import math
    step = Stepper(Adaptation, size=(1, 2), time_constant=0.25)
    no = np.array([False])
    x1 = np.array([[1.0, 2.0]], np.float32)
    x2 = np.array([[5.0, 3.0]], np.float32)
    step(x1, no)
    (y2,) = step(x2, no)
    np.testing.assert_allclose(y2, x2 - x1)
    (y3,) = step(x2, no)
    np.testing.assert_allclose(y3, math.exp(-1.0 / (0.25 * 30.0)) * (x2 - x1), rtol=1e-6)


def test_a_first_frame_that_is_a_repeat_does_not_start_the_baseline():
    # the first measured frame (not the repeat before it) is the warm start
    step = Stepper(Adaptation, size=(1, 1), time_constant=0.1)
    no, yes = np.array([False]), np.array([True])
    (y,) = step(np.full((1, 1), 9.0, np.float32), yes)
    assert y[0, 0] == 0.0 and step.state["started"][0] == 0.0
    (y,) = step(np.full((1, 1), 4.0, np.float32), no)
    assert y[0, 0] == 0.0 and step.state["baseline"][0, 0] == 4.0


def test_while_warming_up_nothing_is_new_and_the_baseline_is_the_mean_so_far():
    step = Stepper(Adaptation, size=(1, 2), time_constant=10.0, warm_up=0.1)   # 3 frames at 30 fps
    no, yes = np.array([False]), np.array([True])
    outs = [step(np.array([[v, -v]], np.float32), no)[0] for v in (2.0, 4.0, 6.0)]
    assert all(np.array_equal(y, np.zeros((1, 2), np.float32)) for y in outs)
    assert step(np.array([[100.0, 0.0]], np.float32), yes)[0].max() == 0.0   # a repeat: still warming
    assert np.allclose(step.state["baseline"], [[4.0, -4.0]])    # the mean of 2, 4 and 6
    (y,) = step(np.array([[10.0, 0.0]], np.float32), no)          # warm: 10 − 4 stands out
    assert np.allclose(y, [[6.0, 0.0]])


def test_no_warm_up_reports_from_the_second_frame_on():
    step = Stepper(Adaptation, size=(1, 1), time_constant=10.0)
    no = np.array([False])
    step(np.full((1, 1), 2.0, np.float32), no)
    (y,) = step(np.full((1, 1), 5.0, np.float32), no)
    assert y[0, 0] == 3.0
