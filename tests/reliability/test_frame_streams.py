"""Random frame streams through ``Graph.run`` and ``loomgraph run``: a clean result or a clean
InputError — never a crash, never NaN out of valid frames.

Streams vary the frame size (1 x 1 up to 240 x 320), the dtype (uint8 and floats are accepted;
the others must be refused), the values (random, constant, huge, NaN, inf) and the length
(single frames included).  LOOMGRAPH_FUZZ_EXAMPLES sets the count for a nightly-size run.
"""

import os
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import loomgraph
from loomgraph.cli import main
from loomgraph.model.errors import InputError

from ..conftest import GRAPHS

NIGHTLY = os.environ.get("LOOMGRAPH_FUZZ_EXAMPLES")
EXAMPLES = int(NIGHTLY or "40")
SETTINGS = settings(max_examples=EXAMPLES, deadline=None, derandomize=NIGHTLY is None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.function_scoped_fixture])
ACCEPTED = {np.dtype(np.uint8), np.dtype(np.float16), np.dtype(np.float32), np.dtype(np.float64)}
DTYPES = [np.uint8, np.float16, np.float32, np.float64, np.int16, np.int32, np.int64, np.bool_,
          np.complex64, np.uint16]


@pytest.fixture(scope="module")
def tpm():
    return loomgraph.load(GRAPHS / "tpm.yaml")


@st.composite
def frame_stream(draw):
    t = draw(st.sampled_from([1, 1, 2, 3, 5, 8]))
    h, w = draw(st.sampled_from([(1, 1), (1, 7), (6, 1), (2, 2), (3, 5), (13, 17), (24, 32),
                                 (96, 128), (240, 320)]))
    if (h, w) == (240, 320):
        t = min(t, 2)
    colour = draw(st.booleans())
    dtype = np.dtype(draw(st.sampled_from(DTYPES)))
    fill = draw(st.sampled_from(["random", "random", "constant", "zero", "huge", "nan", "inf",
                                 "-inf", "negative"]))
    rng = np.random.default_rng(draw(st.integers(0, 2**16)))
    shape = (t, h, w, 3) if colour else (t, h, w)
    if fill == "constant":
        data = np.full(shape, draw(st.sampled_from([0.0, 1.0, 17.0, 255.0])))
    elif fill == "zero":
        data = np.zeros(shape)
    elif fill == "huge":
        data = rng.uniform(0, 1, shape) * 1e300
    elif fill == "negative":
        data = rng.uniform(-255, 0, shape)
    else:
        data = rng.uniform(0, 255, shape)
    if fill in ("nan", "inf", "-inf"):
        data.reshape(-1)[rng.integers(0, data.size)] = float(fill)
    with np.errstate(all="ignore"):
        frames = data.astype(dtype) if dtype.kind in "fc" else \
            np.clip(np.nan_to_num(data), 0, 255).astype(dtype)
    return frames


def expected_valid(frames):
    if frames.dtype not in ACCEPTED:
        return False
    return frames.dtype.kind != "f" or bool(np.isfinite(frames.astype(np.float32)).all())


@SETTINGS
@given(frame_stream(), st.booleans())
def test_graph_run_gives_a_result_or_an_input_error(tpm, frames, native):
    size = frames.shape[1:3] if native else None
    try:
        result = tpm.run(frames, fps=30, size=size)
    except InputError as exc:
        assert not expected_valid(frames), f"valid frames refused: {exc}"
        assert "\n" not in str(exc)
        return
    assert expected_valid(frames), f"invalid frames {frames.dtype} accepted"
    assert result.frames == frames.shape[0]
    for name, values in result.outputs.items():
        assert np.isfinite(np.asarray(values, dtype=np.float64)).all(), name


@settings(SETTINGS, max_examples=max(5, EXAMPLES // 2))
@given(frame_stream(), st.sampled_from([".npy", ".npz"]))
def test_loomgraph_run_exits_0_or_2_with_one_line(tmp_path_factory, capfd, frames, ext):
    folder = tmp_path_factory.mktemp("stream")
    path = folder / f"frames{ext}"
    if ext == ".npy":
        np.save(path, frames)
    else:
        np.savez(path, frames=frames)
    capfd.readouterr()
    code = main(["run", "tpm", str(path), "--size", "24x32", "--fps", "30", "--no-plot",
                 "--quiet", "--out", str(folder / "out")])
    err = capfd.readouterr().err.strip()
    if expected_valid(frames):
        assert code == 0, err
        assert (folder / "out" / "result.json").exists()
    else:
        assert code == 2, err
        lines = [line for line in err.splitlines() if "Warning" not in line]
        assert len(err.splitlines()) == 1 and err.startswith("loomgraph: error:"), err


def test_float64_frames_beyond_the_float32_range_are_refused(tpm):
    """Fuzzing found it: 1e300 is finite as float64 but became inf inside the graph."""
    frames = np.full((2, 4, 5), 1e300)
    for array in (frames, iter(frames)):
        with pytest.raises(InputError, match="beyond the float32 range"):
            tpm.run(array, fps=30, size=(4, 5))


@pytest.mark.parametrize("low, high", [(-2.5, 100.0), (0.0, 300.0), (-1e30, 1e30),
                                       (0.0, 1e30)])
@pytest.mark.parametrize("how", ["array", "frames"])
def test_levels_outside_0_255_warn_once_naming_the_range(tpm, low, high, how):
    """Float levels below 0 or above 255 are clipped by the layers that need grey levels:
    one warning, naming the first frame out of range and its levels, however many frames."""
    frames = np.full((6, 8, 10), 100.0, np.float64)
    frames[2, 0, 0], frames[2, 1, 1] = low, high
    frames[4, 0, 0] = high                        # out of range again: no second warning
    source = frames if how == "array" else iter(list(frames))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        tpm.run(source, size=(8, 10))
    messages = [str(w.message) for w in caught if "outside the 0..255" in str(w.message)]
    assert len(messages) == 1, messages
    assert f"frame 2 holds grey levels from {min(low, 100.0):.6g} to {high:.6g}" in messages[0]


def test_levels_within_0_255_do_not_warn(tpm):
    frames = np.linspace(0.0, 255.0, 6 * 8 * 10).reshape(6, 8, 10)
    frames[1, 0, 0] = 255.0 + 1e-5     # float rounding of a resampled white, not content
    frames[2, 0, 0] = -1e-5
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        tpm.run(frames, size=(8, 10))


def test_the_command_line_warns_once_about_levels_out_of_range(tmp_path):
    frames = np.full((10, 8, 10), 100.0, np.float32)
    frames[3:, 0, 0] = 1e30
    np.save(tmp_path / "hot.npy", frames)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")     # not Python's once per place: once is ours
        assert main(["run", "tpm", str(tmp_path / "hot.npy"), "--no-plot",
                     "--out", str(tmp_path / "out")]) == 0
    messages = [str(w.message) for w in caught if "outside the 0..255" in str(w.message)]
    assert len(messages) == 1, messages
    assert "hot.npy: frame 3 holds grey levels from 100 to 1e+30" in messages[0]
