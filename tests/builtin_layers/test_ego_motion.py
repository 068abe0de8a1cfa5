import numpy as np
import pytest
from scipy.ndimage import shift as nd_shift

from loomgraph.layers.ego_motion import EgoMotion

from ._stepper import Stepper


def texture(h=48, w=64, seed=0):
    rng = np.random.default_rng(seed)
    import cv2
    return cv2.GaussianBlur((rng.random((h, w)) * 255).astype(np.float32), (0, 0), 1.5) * 3 - 255


def zoom(image, factor):
    import cv2
    h, w = image.shape
    m = cv2.getRotationMatrix2D(((w - 1) / 2, (h - 1) / 2), 0.0, factor)
    return cv2.warpAffine(image, m, (w, h), borderMode=cv2.BORDER_REFLECT)


def outputs(step, frame):
    u, v, weight, warped, scale, rotation, sx, sy, repeat = step(frame)
    return dict(u=u, v=v, weight=weight, warped=warped, scale=scale[0], rotation=rotation[0],
                shift_x=sx[0], shift_y=sy[0], repeat=bool(repeat[0]))


def test_a_panning_camera_is_explained_by_the_fit():
    step = Stepper(EgoMotion)
    base = np.clip(texture(), 0, 255)
    outputs(step, base)
    out = outputs(step, np.clip(nd_shift(base, (0.0, 1.5), mode="reflect"), 0, 255))
    assert out["shift_x"] == pytest.approx(1.5, abs=0.2)
    assert abs(out["shift_y"]) < 0.2
    inner = (slice(8, -8), slice(8, -8))
    assert np.median(np.abs(out["u"][inner])) < 0.2     # nothing left over


def test_forward_motion_is_fitted_as_expansion():
    step = Stepper(EgoMotion, scale_tau=0.0)
    base = np.clip(texture(), 0, 255)
    outputs(step, base)
    out = outputs(step, np.clip(zoom(base, 1.03), 0, 255))
    assert out["scale"] == pytest.approx(0.03, abs=0.008)


def test_a_sudden_expansion_stays_in_the_residual():
    # with the default scale_tau the expansion that appears at once is not taken for the
    # camera's: it is left in the residual flow, which points outwards
    step = Stepper(EgoMotion)
    base = np.clip(texture(), 0, 255)
    outputs(step, base)
    outputs(step, base)
    out = outputs(step, np.clip(zoom(base, 1.04), 0, 255))
    assert out["scale"] < 0.01
    h, w = base.shape
    assert out["u"][h // 2, w - 10] > 0.5 and out["u"][h // 2, 10] < -0.5


def test_a_repeated_frame_holds_the_estimate():
    step = Stepper(EgoMotion)
    base = np.clip(texture(), 0, 255)
    moved = np.clip(nd_shift(base, (0.0, 1.0), mode="reflect"), 0, 255)
    outputs(step, base)
    first = outputs(step, moved)
    again = outputs(step, moved + 0.01)
    assert not first["repeat"] and again["repeat"]
    assert np.array_equal(first["u"], again["u"]) and again["shift_x"] == first["shift_x"]


def test_without_compensation_the_raw_flow_comes_out():
    step = Stepper(EgoMotion, compensate=False)
    base = np.clip(texture(), 0, 255)
    outputs(step, base)
    out = outputs(step, np.clip(nd_shift(base, (0.0, 1.5), mode="reflect"), 0, 255))
    assert np.median(out["u"][8:-8, 8:-8]) == pytest.approx(1.5, abs=0.25)


def test_warped_frame_lines_up_with_the_current_one():
    step = Stepper(EgoMotion)
    base = np.clip(texture(), 0, 255)
    moved = np.clip(nd_shift(base, (1.0, 2.0), mode="reflect"), 0, 255)
    outputs(step, base)
    out = outputs(step, moved)
    inner = (slice(8, -8), slice(8, -8))
    assert np.abs(out["warped"] - moved)[inner].mean() < 0.3 * np.abs(base - moved)[inner].mean()


def disk(h, w, cx, cy, r):
    yy, xx = np.mgrid[:h, :w]
    return np.where((xx - cx) ** 2 + (yy - cy) ** 2 <= r * r, 0.0, 200.0).astype(np.float32)


@pytest.mark.parametrize("spread, subtracted", [(0.25, False), (0.0, True)])
def test_a_fit_resting_on_one_object_is_not_taken_for_the_camera(spread, subtracted):
    """An off-centre disk growing on a plain background is the only texture: the fit then
    measures the disk (a shift away from the centre), not the camera.  With support_spread
    the fit is not trusted and the disk's flow stays in the residual."""
    step = Stepper(EgoMotion, support_spread=spread)
    h, w = 48, 64
    outputs(step, disk(h, w, 18, 14, 6))
    outputs(step, disk(h, w, 18, 14, 6))
    out = outputs(step, disk(h, w, 18, 14, 7.5))
    fitted = abs(out["shift_x"]) + abs(out["shift_y"]) + abs(out["scale"]) * w
    assert (fitted > 0.1) == subtracted, out
    if not subtracted:
        assert out["shift_x"] == out["shift_y"] == out["scale"] == 0.0


def test_the_fit_solves_its_normal_equations_like_lapack():
    from loomgraph.layers.ego_motion import _solve4
    rng = np.random.default_rng(1)
    for _ in range(20):
        a = rng.normal(size=(4, 4))
        a = a @ a.T + 0.1 * np.eye(4)
        b = rng.normal(size=4)
        x = np.zeros(4)
        assert _solve4(a, b, x)
        np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-9, atol=1e-12)
    x = np.full(4, 7.0)
    assert not _solve4(np.zeros((4, 4)), np.ones(4), x) and (x == 7.0).all()


def test_the_first_frame_is_a_repeat_with_no_motion():
    step = Stepper(EgoMotion)
    out = outputs(step, np.clip(texture(), 0, 255))
    assert out["repeat"] and not out["u"].any() and not out["v"].any()


def test_the_residual_removes_each_term_of_the_similarity_field():
    # u = a·x − b·y + c, v = b·x + a·y + d about the centre ((w − 1)/2, (h − 1)/2)
    from loomgraph.layers.ego_motion import residual_flow
    h, w = 5, 7
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    x -= (w - 1) / 2
    y -= (h - 1) / 2
    for p in ([0.1, 0, 0, 0], [0, 0.1, 0, 0], [0, 0, 0.5, 0], [0, 0, 0, -0.5],
              [0.02, -0.03, 0.4, 0.2]):
        a, b, c, d = p
        fu = (a * x - b * y + c).astype(np.float32)
        fv = (b * x + a * y + d).astype(np.float32)
        ru, rv = np.empty_like(fu), np.empty_like(fv)
        residual_flow(fu, fv, np.array(p, float), True, ru, rv)
        np.testing.assert_allclose(ru, 0, atol=1e-6)
        np.testing.assert_allclose(rv, 0, atol=1e-6)
        residual_flow(fu, fv, np.array(p, float), False, ru, rv)
        assert np.array_equal(ru, fu) and np.array_equal(rv, fv)


def test_the_fit_recovers_an_exact_similarity_field():
    from loomgraph.layers.ego_motion import fit_similarity
    h, w = 30, 40
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    x -= (w - 1) / 2
    y -= (h - 1) / 2
    a, b, c, d = 0.01, -0.02, 0.7, -0.3
    fu = (a * x - b * y + c).astype(np.float32)
    fv = (b * x + a * y + d).astype(np.float32)
    out = np.zeros(5)
    fit_similarity(fu, fv, np.ones((h, w), np.float32), 2, 1.0, 1, True, out)
    np.testing.assert_allclose(out[:4], [a, b, c, d], atol=1e-5)
    # the support covers the whole frame: its spread is about that of the frame
    assert out[4] == pytest.approx(1.0, abs=0.01)
    # a rigid fit holds the expansion at 0 and still fits the rotation and the shift
    rigid_u = (-b * y + c).astype(np.float32)
    rigid_v = (b * x + d).astype(np.float32)
    fit_similarity(rigid_u, rigid_v, np.ones((h, w), np.float32), 2, 1.0, 1, False, out)
    assert out[0] == 0.0
    np.testing.assert_allclose(out[1:4], [b, c, d], atol=1e-5)


def test_the_typical_change_is_a_running_mean_weighted_to_the_past():
    # frames smaller than DIS needs: zero flow, but the repeat detector still runs.
    # Changes 10 then 20 grey levels: typical = 10, then 0.9 · 10 + 0.1 · 20 = 11
    step = Stepper(EgoMotion, size=(8, 8))
    for level in (0.0, 10.0, 30.0):
        out = outputs(step, np.full((8, 8), level, np.float32))
    assert not out["repeat"]
    assert float(step.state["memory"]["typical_change"]) == pytest.approx(11.0)
    # a change below 0.3 × 11 is a repeat and leaves the typical change as it was
    out = outputs(step, np.full((8, 8), 33.0, np.float32))
    assert out["repeat"] and float(step.state["memory"]["typical_change"]) == pytest.approx(11.0)


def test_the_first_flow_after_a_repeat_is_divided_by_the_frames_it_spans():
    # 1 px per frame: frame 2 repeats frame 1, so frame 3 has moved 2 px over two frame
    # intervals: still 1 px per frame
    step = Stepper(EgoMotion)
    base = np.clip(texture(), 0, 255)
    frames = [base, nd_shift(base, (1.0, 1.0), mode="reflect"),
              nd_shift(base, (1.0, 1.0), mode="reflect"),
              nd_shift(base, (3.0, 3.0), mode="reflect")]
    out = [outputs(step, np.clip(f, 0, 255)) for f in frames]
    assert [o["repeat"] for o in out] == [True, False, True, False]
    assert out[3]["shift_x"] == pytest.approx(1.0, abs=0.25)
    assert out[3]["shift_y"] == pytest.approx(1.0, abs=0.25)
    assert float(step.state["memory"]["span"]) == 1.0     # the span starts again


def test_the_texture_weight_does_not_depend_on_where_the_heap_puts_it():
    # OpenCV's magnitude rounds by its output's alignment: kept results shift the heap
    from loomgraph.layers.ego_motion import _texture_weight
    frame = np.clip(texture(96, 128), 0, 255)
    kept = [_texture_weight(frame, 80.0) for _ in range(8)]
    assert all(np.array_equal(kept[0], w) for w in kept)


def test_no_motion_is_measured_across_a_scene_cut():
    step = Stepper(EgoMotion)
    base = np.clip(texture(), 0, 255)
    moved = np.clip(nd_shift(base, (0.0, 1.0), mode="reflect"), 0, 255)
    other = np.clip(texture(seed=7), 0, 255)
    other_moved = np.clip(nd_shift(other, (0.0, -2.0), mode="reflect"), 0, 255)
    outputs(step, base)
    first = outputs(step, moved)
    yes, no = np.array([True]), np.array([False])
    u, v, weight, warped, scale, rotation, sx, sy, repeat = step(other, yes)
    assert repeat[0] and np.array_equal(u, first["u"]) and sx[0] == first["shift_x"]
    after = outputs(step, other_moved)     # measured from the cut's frame: −2 px, not a jump
    assert not after["repeat"] and after["shift_x"] == pytest.approx(-2.0, abs=0.3)


def test_the_noise_level_is_the_frames_own_noise_sigma():
    from loomgraph.layers.ego_motion import noise_level
    rng = np.random.default_rng(4)
    for sigma in (1.0, 3.0):
        wall = (128 + rng.normal(0, sigma, (96, 128))).astype(np.float32)
        assert noise_level(wall) == pytest.approx(sigma, rel=0.1)
    import cv2
    disk = np.zeros((96, 128), np.float32)
    cv2.circle(disk, (64, 48), 30, 255, -1)
    assert noise_level(disk) == 0.0          # an edge is not noise


def test_a_noise_floor_gives_sensor_noise_on_a_plain_wall_no_weight_and_keeps_edges():
    rng = np.random.default_rng(5)
    wall = (128 + rng.normal(0, 2.0, (96, 128))).astype(np.float32)
    wall[:, 64:] += 60.0                     # one edge down the middle
    for floor, noisy_weight in ((0.0, lambda w: w > 0.05), (3.0, lambda w: w < 0.005)):
        step = Stepper(EgoMotion, size=(96, 128), texture_gain=80, noise_floor=floor)
        out = outputs(step, wall)
        away = out["weight"][:, 8:56]        # plain wall, noise only
        assert noisy_weight(float(away.mean())), (floor, away.mean())
        assert out["weight"][:, 63:65].mean() > 0.5     # the edge is trusted either way
        assert out["weight"].min() >= 0.0
