"""The memory limit holds before the memory is spent (issue 13, items 4 and 8).

Every allocation that grows with the frame size — ring buffers, the blocks of converted
input frames, the outputs and probes kept for every frame, a rendered stimulus — is added
up before the first frame is read.  Too much is one ResourceError line (exit 2), and the
process never grows past its start-up size plus the limit.  The RSS of each `loomgraph run`
is its own VmHWM, read by the child itself as it exits (see `run_cli`).
"""

import math
import os
import subprocess
import sys

import numpy as np
import pytest

import loomgraph
from loomgraph.engine.budget import layer_bytes
from loomgraph.cli import main
from loomgraph.api.runtime import check_memory, memory_needed
from loomgraph.model.rings import ResourceError

from ..conftest import REPO

START_UP_KIB = 400 * 1024     # python, numpy, numba, OpenCV and a compiled loop: ~150-250 MiB


# `loomgraph ARGS` that reports its own peak RSS (VmHWM, KiB) on its last stderr line.  Not
# os.wait4's ru_maxrss: Linux carries the forking process's high-water mark over exec, so a
# child of a pytest process that has grown to 850 MiB would report at least that.
_REPORTING_CLI = """
import atexit, sys
def peak():
    with open("/proc/self/status") as status:
        kib = next(line.split()[1] for line in status if line.startswith("VmHWM:"))
    sys.stderr.write(f"VmHWM {kib}\\n")
atexit.register(peak)
from loomgraph.cli import main
sys.exit(main(sys.argv[1:]))
"""


def run_cli(args, limit=None, timeout=240):
    """Run `loomgraph ARGS`; return (exit status, stderr, that process's peak RSS in KiB)."""
    env = dict(os.environ)
    if limit is not None:
        env["LOOMGRAPH_MEMORY_LIMIT"] = str(limit)
    proc = subprocess.run([sys.executable, "-c", _REPORTING_CLI, *args], cwd=REPO, env=env,
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                          timeout=timeout)                 # a hang fails, it does not block
    lines = proc.stderr.splitlines()
    assert lines and lines[-1].startswith("VmHWM "), proc.stderr   # it exited, not killed
    return proc.returncode, "\n".join(lines[:-1]) + "\n", int(lines[-1].split()[1])


def one_resource_line(err: str) -> str:
    lines = [line for line in err.strip().splitlines() if line]
    assert len(lines) == 1 and lines[0].startswith("loomgraph: error:"), err
    assert "Traceback" not in err
    return lines[0]


@pytest.fixture(scope="module")
def small_npy(tmp_path_factory):
    path = tmp_path_factory.mktemp("memory") / "small.npy"
    np.save(path, np.random.default_rng(0).integers(0, 255, (10, 8, 8)).astype(np.uint8))
    return path


@pytest.fixture(scope="module")
def small_inputs(tmp_path_factory, small_npy):
    """The same ten 8x8 frames as an array, an .mp4 video and an image folder."""
    import av
    import cv2
    root = tmp_path_factory.mktemp("inputs")
    frames = np.load(small_npy)
    video = root / "small.mp4"
    with av.open(str(video), "w") as container:
        stream = container.add_stream("mpeg4", rate=30)
        stream.width, stream.height, stream.pix_fmt = 16, 16, "yuv420p"
        for frame in frames:
            rgb = np.repeat(cv2.resize(frame, (16, 16))[:, :, None], 3, axis=2)
            for packet in stream.encode(av.VideoFrame.from_ndarray(rgb, format="rgb24")):
                container.mux(packet)
        for packet in stream.encode():
            container.mux(packet)
    folder = root / "images"
    folder.mkdir()
    for i, frame in enumerate(frames):
        cv2.imwrite(str(folder / f"f{i:03d}.png"), frame)
    return {"npy": small_npy, "video": video, "folder": folder}


def test_a_huge_size_on_a_tiny_array_is_one_line_not_a_numpy_traceback(small_npy, tmp_path):
    # item 4: 65536x65536 raised numpy's _ArrayMemoryError in media._convert_block
    code, err, rss = run_cli(["run", "tpm", str(small_npy), "--size", "65536x65536", "--quiet",
                              "--out", str(tmp_path / "out")])
    line = one_resource_line(err)
    assert code == 2
    assert "65536x65536" in line and "MiB" in line and "over the limit of 4096.0 MiB" in line
    assert "--size" in line and "LOOMGRAPH_MEMORY_LIMIT" in line
    assert rss < START_UP_KIB
    assert not (tmp_path / "out" / "result.json").exists()


@pytest.mark.parametrize("kind", ["npy", "video", "folder"])
@pytest.mark.parametrize("size", ["30000x30000", "46341x46341"])
def test_the_limit_holds_before_frames_are_resized(small_inputs, tmp_path, kind, size):
    # item 8: 30000x30000 reached 10.7 GB (arrays) and 3 GB (video, image folder) before the
    # ring-buffer check; 46341x46341 was OOM-killed at 24 GB
    code, err, rss = run_cli(["run", "tpm", str(small_inputs[kind]), "--size", size,
                              "--quiet", "--out", str(tmp_path / "out")])
    line = one_resource_line(err)
    assert code == 2 and "ring buffers need" in line and size in line
    assert rss < START_UP_KIB, f"peak RSS {rss / 1024:.0f} MiB"


def test_a_stimulus_is_not_rendered_past_the_limit(tmp_path):
    code, err, rss = run_cli(["run", "tpm", "stimulus:looming", "--size", "16000x16000",
                              "--quiet", "--out", str(tmp_path / "out")])
    assert code == 2 and "over the limit" in one_resource_line(err)
    assert rss < START_UP_KIB
    # a graph whose buffers fit but whose stimulus does not: checked when it is rendered
    code, err, rss = run_cli(["run", "tpm", "stimulus:looming:approach_time=100", "--size",
                              "300x300", "--quiet", "--out", str(tmp_path / "out")], limit=50e6)
    line = one_resource_line(err)
    assert code == 2 and "stimulus" in line and "3005 frames of 300x300" in line
    assert rss < START_UP_KIB


@pytest.fixture(scope="module")
def long_npy(tmp_path_factory):
    """1,500 frames of 30x30: small on disk, 540 MB of probes at 300x300."""
    path = tmp_path_factory.mktemp("long") / "long.npy"
    np.save(path, np.random.default_rng(1).integers(0, 255, (1500, 30, 30)).astype(np.uint8))
    return path


def test_probes_count_against_the_limit_before_the_run(long_npy, tmp_path):
    # item 8: `--probe on_off.on` at 300x300 reached 1.8 GB with a limit of 50 MB: every
    # probed frame is kept for the result (and was copied once more to build probes.npz)
    args = ["run", "tpm", str(long_npy), "--size", "300x300", "--quiet", "--no-plot",
            "--out", str(tmp_path / "out")]
    code, err, rss = run_cli(args + ["--probe", "on_off.on"], limit=50e6)
    line = one_resource_line(err)
    assert code == 2 and "outputs and probes of 1500 frames" in line and "--probe" in line
    assert rss < START_UP_KIB
    # without the probe the same run fits and completes
    code, err, _ = run_cli(args, limit=50e6)
    assert code == 0, err


def test_an_input_of_unknown_length_stops_before_its_records_pass_the_limit(monkeypatch):
    monkeypatch.setenv("LOOMGRAPH_MEMORY_LIMIT", str(20 * 2**20))
    graph = loomgraph.load("graphs/tpm.yaml")
    pulled = []

    def frames():                 # a generator: the run cannot know how many frames come
        while True:
            pulled.append(1)
            yield np.zeros((96, 128), np.float32)

    with pytest.raises(ResourceError, match=r"after \d+ frames the outputs and probes"):
        graph.run(frames(), fps=30, probes=["on_off.on", "denoise_on.d"], chunk=16)
    kept = len(pulled) * 2 * 96 * 128 * 4    # the two probes of every frame read
    assert 2**20 < kept < 20 * 2**20         # it ran a while, and stopped within the limit


def test_a_memory_error_anyway_is_the_same_one_line(small_npy, tmp_path, capfd, monkeypatch):
    from loomgraph.io import preprocess

    def no_memory(*args, **kwargs):
        raise MemoryError("Unable to allocate 3.35 GiB for an array")
    monkeypatch.setattr(preprocess, "_convert_frame", no_memory)
    capfd.readouterr()
    code = main(["run", "tpm", str(small_npy), "--size", "24x32", "--quiet",   # resized
                 "--out", str(tmp_path / "out")])
    line = one_resource_line(capfd.readouterr().err)
    assert code == 2 and "out of memory" in line and "LOOMGRAPH_MEMORY_LIMIT" in line


def test_runs_that_fit_are_not_refused(small_npy, tmp_path, capfd, monkeypatch):
    monkeypatch.setenv("LOOMGRAPH_MEMORY_LIMIT", str(30 * 2**20))
    assert main(["run", "tpm", str(small_npy), "--size", "96x128", "--quiet", "--no-plot",
                 "--probe", "on_off.on", "--out", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "probes.npz").exists()


@pytest.fixture(scope="module")
def textured_npy(tmp_path_factory):
    """4 frames of 1500x2000 texture panning 2 px a frame (the optical flow has work)."""
    import cv2

    rng = np.random.default_rng(0)
    base = cv2.GaussianBlur((rng.random((1500, 2000)) * 255).astype(np.uint8), (0, 0), 3)
    path = tmp_path_factory.mktemp("textured") / "clip.npy"
    np.save(path, np.stack([np.roll(base, 2 * k, axis=1) for k in range(4)]))
    return path


def test_the_estimate_covers_what_a_flow_graph_really_holds(textured_npy, tmp_path):
    """The collision graph's layers hold frame-sized state and OpenCV's flow buffers; its
    estimate at 1500x2000 covers the run's measured growth (peak RSS over the same run at
    24x32, which holds the same interpreter, libraries and input array)."""
    graph = loomgraph.load("collision")
    estimate = memory_needed(graph, (1500, 2000), 4, input_shape=(1500, 2000))
    peaks = {}
    for size in ("24x32", "1500x2000"):
        code, err, peaks[size] = run_cli(["run", "collision", str(textured_npy), "--size", size,
                                          "--quiet", "--no-plot", "--out",
                                          str(tmp_path / size)])
        assert code == 0, err
    grown = (peaks["1500x2000"] - peaks["24x32"]) * 1024
    assert grown <= estimate, (grown / 2**20, estimate / 2**20)


def test_layer_state_counts_against_the_limit(monkeypatch):
    """DLMCE's frame-sized memory beyond its rings is layer state (the low-passed frame, and
    the plan's copy of it to reset to): a limit that the rest fits under but not the state
    is one line naming it."""
    graph = loomgraph.load("dlmce")
    context = graph.context(fps=30.0, size=(2000, 2000))
    state = sum(2 * math.prod(shape) * np.dtype(dtype).itemsize
                for node in graph.nodes.values()
                for shape, dtype in node.layer.state_shapes(node.params, context).values())
    assert state >= 2 * 2000 * 2000 * 8 and layer_bytes(graph, context) == state
    monkeypatch.setenv("LOOMGRAPH_MEMORY_LIMIT", str(memory_needed(graph, (2000, 2000), 1)
                                                     - state // 2))
    with pytest.raises(ResourceError, match="layer state and scratch"):
        check_memory(graph, (2000, 2000), 30.0)


@pytest.fixture(scope="module")
def dark_photo_npy(tmp_path_factory):
    """One dark 1500x2000 colour frame with texture (the enhancers' solvers have work)."""
    import cv2

    rng = np.random.default_rng(1)
    photo = cv2.GaussianBlur((rng.random((1500, 2000, 3)) * 120).astype(np.uint8), (0, 0), 3)
    path = tmp_path_factory.mktemp("photo") / "photo.npy"
    np.save(path, photo[None])
    return path


@pytest.mark.parametrize("graph_name", ["enhance_clahe", "enhance_bimef", "enhance_lime"])
def test_the_estimate_covers_what_an_enhancer_really_holds(graph_name, dark_photo_npy, tmp_path):
    """The enhancers' kernels hold several float64 copies of the image and a sparse solver's
    arrays beyond their ports; they declare it (scratch_bytes), and the estimate at 1500x2000
    covers the run's measured growth over the same run at 24x32."""
    pytest.importorskip("scipy")
    graph = loomgraph.load(graph_name)
    assert layer_bytes(graph, graph.context(fps=30.0, size=(1500, 2000))) > 0
    estimate = memory_needed(graph, (1500, 2000), 1, input_shape=(1500, 2000, 3))
    peaks = {}
    for size in ("24x32", "1500x2000"):
        code, err, peaks[size] = run_cli(["run", graph_name, str(dark_photo_npy), "--size", size,
                                          "--quiet", "--no-plot", "--out",
                                          str(tmp_path / size)])
        assert code == 0, err
    grown = (peaks["1500x2000"] - peaks["24x32"]) * 1024
    assert grown <= estimate, (grown / 2**20, estimate / 2**20)


@pytest.mark.parametrize("graph_name", ["enhance_bimef", "enhance_lime"])
def test_a_direct_solve_too_large_for_the_limit_is_refused_before_it_starts(graph_name,
                                                                            monkeypatch):
    """SuperLU's fill-in grows faster than the pixel count: at 3000x4000 the direct solver
    is refused, in one line naming the layers' scratch, under a limit the CG solver fits."""
    graph = loomgraph.load(graph_name)
    direct = graph.with_params({"enhance.solver": "direct"})
    size = (3000, 4000)
    assert memory_needed(direct, size, 1) > memory_needed(graph, size, 1)
    monkeypatch.setenv("LOOMGRAPH_MEMORY_LIMIT", str(memory_needed(graph, size, 1)))
    check_memory(graph, size, 30.0)
    with pytest.raises(ResourceError, match="layer state and scratch"):
        check_memory(direct, size, 30.0)
