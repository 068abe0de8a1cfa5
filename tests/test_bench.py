"""`loomgraph bench` and its yardsticks: they compute the graph's numbers, and the command
prints its columns.  Speed itself is measured by the command (benchmarks/RESULTS.md), not here."""

import numpy as np
import pytest

import loomgraph
from loomgraph.benchmarks import clahe, dim_light_fused, suite, tpm_fused, tpm_numpy
from loomgraph.benchmarks.dim_light_params import dim_light_params, is_dim_light
from loomgraph.benchmarks.tpm_params import is_tpm, tpm_params
from loomgraph.cli import main
from loomgraph.stimuli import generate

from .conftest import GRAPHS


@pytest.fixture(scope="module")
def clip():
    frames = generate("panning", {"frames": 24}, size=(24, 32))
    looming = generate("looming", {"approach_frames": 20, "leading_frames": 2}, size=(24, 32))
    return np.concatenate([frames, looming])


@pytest.mark.parametrize("name, overrides", [
    ("tpm", {}), ("tpm_no_competition", {}), ("tpm", {"competition.mode": "subtractive"}),
    ("tpm", {"photoreceptor.n_p": 2, "summation.w_i": 0.5}),
    ("tpm", {"ffi.enabled": True, "ffi.threshold": 3, "nmp.activation": "sigmoid"})])
def test_yardsticks_compute_the_graphs_numbers(clip, name, overrides):
    overrides = {k.replace("summation.", "sum_on."): v for k, v in overrides.items()}
    graph = loomgraph.load(GRAPHS / f"{name}.yaml")
    if "sum_on.w_i" in overrides:
        overrides["sum_off.w_i"] = overrides["sum_on.w_i"]
    graph = graph.with_params(overrides)
    result = graph.run(clip, fps=30, size=(24, 32))
    p = tpm_params(graph, graph.context(fps=30, size=(24, 32)))
    fused = tpm_fused.run(clip, p)
    plain = tpm_numpy.run(clip, p)
    # numpy's float32 log10 and its sums round differently: the same numbers to rounding,
    # where MP's rounding is that of the sums it subtracts
    scale = {"mp": 1e-6 * (result.outputs["ss_on"] + result.outputs["ss_off"]) + 1e-6}
    for key in tpm_fused.OUTPUTS:
        # the hand-fused loop takes every sum in the layers' order: the same bits
        np.testing.assert_array_equal(fused[key], result.outputs[key], err_msg=key)
        diff = np.abs(plain[key].astype(float) - result.outputs[key].astype(float))
        bound = scale.get(key, 1e-5 * np.abs(result.outputs[key].astype(float)) + 1e-6)
        assert np.all(diff <= bound), (key, diff.max())


@pytest.mark.parametrize("overrides", [
    {}, {"constraint.warm_start": False, "constraint.n_f": 5}, {"excitation.m": 1},
    {"s_m.rectify": True, "ffi.threshold": 1.0, "nmp.activation": "sigmoid"},
    {"dark_adaptation.lookup": False, "p_m.gain": 100.0, "alarm.n_sp": 2}])
def test_dim_light_yardstick_computes_the_graphs_numbers(clip, overrides):
    graph = loomgraph.load(GRAPHS / "dim_light_lgmd.yaml").with_params(overrides)
    # fractional levels (R3's power law) and whole ones (its 256-entry table)
    for frames in (clip, np.floor(clip)):
        result = graph.run(frames, fps=graph.fps, size=(24, 32))
        fused = dim_light_fused.run(frames, dim_light_params(graph, graph.context(size=(24, 32))))
        for key in dim_light_fused.OUTPUTS:
            np.testing.assert_array_equal(fused[key], result.outputs[key], err_msg=key)
        assert result.outputs["mp"].max() > 0          # the clip moves: the cells respond


def test_only_dim_light_shaped_graphs_get_the_dim_light_yardstick():
    assert is_dim_light(loomgraph.load(GRAPHS / "dim_light_lgmd.yaml"))
    for name in ("dlmce", "tpm", "rind_bramwell"):
        assert not is_dim_light(loomgraph.load(GRAPHS / f"{name}.yaml"))


def test_only_tpm_shaped_graphs_get_the_tpm_yardsticks():
    assert is_tpm(loomgraph.load(GRAPHS / "tpm.yaml"))
    assert not is_tpm(loomgraph.load(GRAPHS / "tpm_no_denoise.yaml"))
    with pytest.raises(loomgraph.LoomgraphError, match="not TPM-shaped"):
        graph = loomgraph.load(GRAPHS / "tpm_no_denoise.yaml")
        tpm_params(graph, graph.context())


def test_clahe_yardstick_keeps_the_image_shape():
    image = suite.dim_photograph((40, 60))
    out = clahe.enhance(image)
    assert out.shape == image.shape and out.dtype == np.uint8
    assert out.mean() > image.mean()


def test_bench_prints_the_columns(capsys):
    status = main(["bench", "tpm", "--size", "96x128", "--frames", "12", "--repeat", "1"])
    out = capsys.readouterr().out
    assert status == 0
    lines = out.splitlines()
    header = next(line for line in lines if line.startswith("graph"))
    for column in ("fps", "ms/frame", "×numpy", "graph/fused", "thesis ms", "×thesis"):
        assert column in header
    row = next(line for line in lines if line.startswith("tpm "))
    cells = row.split()
    assert cells[1] == "96x128" and cells[2] == "12"
    assert float(cells[4]) > 0 and cells[-2] == "3.6"       # the thesis' TPM at 96 × 128
    assert out.splitlines()[0].startswith("machine: ")


def test_bench_markdown_and_a_graph_without_yardsticks(capsys):
    status = main(["bench", "rind_bramwell", "--size", "24x32", "--frames", "5", "--repeat", "1",
                   "--markdown", "--serial"])
    out = capsys.readouterr().out
    assert status == 0
    row = next(line for line in out.splitlines() if line.startswith("| rind_bramwell"))
    assert row.count("—") >= 6          # no yardsticks, and no thesis figure at 24 × 32


def test_bench_gives_dim_light_both_ratios(capsys):
    status = main(["bench", "dim_light_lgmd", "--size", "24x32", "--frames", "8", "--repeat", "1",
                   "--serial", "--markdown"])
    out = capsys.readouterr().out
    assert status == 0
    lines = out.splitlines()
    header = [c.strip() for c in next(line for line in lines if line.startswith("| graph"))
              .strip("|").split("|")]
    cells = [c.strip() for c in next(line for line in lines if line.startswith("| dim_light"))
             .strip("|").split("|")]
    row = dict(zip(header, cells))
    assert float(row["graph/fused"]) > 0 and float(row["graph/tpm"]) > 0
    assert float(row["fused ms"]) > 0 and float(row["tpm ms"]) > 0


def test_bench_input_file_reports_the_frames_it_ran(tmp_path, capsys):
    clip = tmp_path / "clip.npy"
    np.save(clip, generate("looming", {"approach_frames": 9, "leading_frames": 2}, size=(24, 32)))
    n = len(np.load(clip))
    status = main(["bench", "tpm", "--input", str(clip), "--repeat", "1", "--serial",
                   "--no-yardsticks"])
    out = capsys.readouterr().out
    assert status == 0
    cells = next(line for line in out.splitlines() if line.startswith("tpm ")).split()
    assert cells[2] == str(n) and n < suite.default_frames((96, 128))
    status = main(["bench", "tpm", "--input", str(clip), "--frames", "5", "--repeat", "1",
                   "--serial", "--no-yardsticks"])
    cells = next(line for line in capsys.readouterr().out.splitlines()
                 if line.startswith("tpm ")).split()
    assert status == 0 and cells[2] == "5"


def test_bench_errors_are_one_line(capsys):
    assert main(["bench", "tpm", "--frames", "0"]) == 2
    assert main(["bench", "no_such_graph"]) == 2
    err = capsys.readouterr().err
    assert err.count("loomgraph: error:") == 2 and "Traceback" not in err


def test_dark_adaptation_bench_prints_the_lut_and_clahe_times_and_ratios(capsys):
    image = suite.dim_photograph((40, 60))
    assert np.array_equal(clahe.lut_pass(image[None])[0], image)     # one identity LUT pass
    status = main(["bench", "dark_adaptation", "--size", "40x60", "--frames", "2",
                   "--repeat", "1"])
    out = capsys.readouterr().out
    assert status == 0
    line = next(line for line in out.splitlines() if "graph/LUT" in line)
    assert line.startswith("dark_adaptation 40x60: graph ")
    for part in ("one cv2.LUT pass", "CLAHE", "CLAHE/graph", "target <= 2.5", "target >= 3"):
        assert part in line


def test_the_colour_input_is_a_stack_of_real_images_not_a_broadcast_view():
    """A broadcast view made Graph.run copy every image, which a user's own stack does not."""
    graph = loomgraph.load("dark_adaptation")
    images = suite.clip_for(graph, (30, 40), 3, None)
    assert images.shape == (3, 30, 40, 3) and images.dtype == np.uint8
    assert images.flags.c_contiguous and images.strides[0] == 30 * 40 * 3
