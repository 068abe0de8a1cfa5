"""Bad input gives exit status 2 and one clear line on stderr, never a traceback."""

import os
import subprocess
import sys

import numpy as np
import pytest

from loomgraph.cli import main

from .conftest import GRAPHS


def run_cli(capsys, *argv):
    code = main([str(a) for a in argv])
    captured = capsys.readouterr()
    return code, captured.err.strip()


def assert_one_line_error(code, err, *needles):
    assert code == 2, err
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in err
    for needle in needles:
        assert needle in err, err


def write_graph(tmp_path, text, name="g.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def edit(tpm_text, old, new):
    assert old in tpm_text, old
    return tpm_text.replace(old, new, 1)


@pytest.fixture
def loom_npy(tmp_path):
    path = tmp_path / "frames.npy"
    np.save(path, np.full((4, 96, 128), 100, np.float32))
    return path


# ----------------------------------------------------------------- graph files

def test_yaml_syntax_error_shows_the_line(tmp_path, capsys, tpm_text):
    bad = edit(tpm_text, "    params: {alpha: 0.04, n_p: 3}", "    params: {alpha: 0.04, n_p: 3")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    line = bad.splitlines().index("    params: {alpha: 0.04, n_p: 3") + 1
    assert_one_line_error(code, err, "YAML syntax error", "g.yaml:")
    assert f":{line}:" in err or f":{line + 1}:" in err


def test_unknown_layer_did_you_mean(tmp_path, capsys, tpm_text):
    bad = edit(tpm_text, "layer: denoise", "layer: denoize")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "unknown layer type 'denoize'", "did you mean 'denoise'",
                          "nodes.denoise_on.layer")


def test_unknown_parameter_did_you_mean(tmp_path, capsys, tpm_text):
    bad = edit(tpm_text, "{delta_c: 0.01, t_c: $t_c}", "{delta_c: 0.01, tc: $t_c}")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "'tc'", "did you mean 't_c'", "nodes.denoise_on.params.tc")
    line = bad.splitlines().index("    params: {delta_c: 0.01, tc: $t_c}") + 1
    assert f"g.yaml:{line}:" in err


def test_unknown_top_level_key(tmp_path, capsys, tpm_text):
    bad = edit(tpm_text, "nodes:\n", "nodse:\n")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "'nodse'", "did you mean 'nodes'")


def test_parameter_out_of_range(tmp_path, capsys, tpm_text):
    bad = edit(tpm_text, "params: {threshold: 0.7}", "params: {threshold: 1.7}")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "nodes.spiking.params.threshold", "less than or equal to 1",
                          "1.7")


def test_parameter_of_wrong_type(tmp_path, capsys, tpm_text):
    bad = edit(tpm_text, "params: {alpha: 0.04, n_p: 3}", "params: {alpha: fast, n_p: 3}")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "nodes.photoreceptor.params.alpha", "valid number", "fast")


def test_yaml_implicit_bool_does_not_leak(tmp_path, capsys, tpm_text):
    # `off` is not silently turned into false for a string-valued parameter
    bad = edit(tpm_text, "params: {weights: ring8}", "params: {weights: off}")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "nodes.lateral_on.params.weights", "'off'")


def test_edge_to_missing_node(tmp_path, capsys, tpm_text):
    bad = edit(tpm_text, "p: photoreceptor.p\n", "p: photorecepter.p\n")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "photorecepter", "did you mean 'photoreceptor'",
                          "nodes.on_off.inputs.p")


def test_edge_to_missing_port(tmp_path, capsys, tpm_text):
    bad = edit(tpm_text, "p: photoreceptor.p\n", "p: photoreceptor.q\n")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "no output 'q'")


def test_unknown_input_port_of_a_node(tmp_path, capsys, tpm_text):
    bad = edit(tpm_text, "      p: photoreceptor.p\n", "      q: photoreceptor.p\n")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "no input 'q'", "'p'")


def test_port_kind_mismatch_names_both_ends(tmp_path, capsys, tpm_text):
    bad = edit(tpm_text, "mp: competition.mp", "mp: compress_on.s_hat")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "compress_on.s_hat", "nmp.mp", "frame", "scalar")


def test_cycle_without_delay_names_the_loop_and_the_fix(tmp_path, capsys, tpm_text):
    bad = edit(tpm_text, "x: {from: denoise_on.d, delay: 1}", "x: {from: sum_on.s, delay: 0}")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "cycle without a delay", "lateral_on", "sum_on",
                          "add `delay: 1`")


def test_cycle_through_a_delay_is_legal(tmp_path, capsys, tpm_text):
    ok = edit(tpm_text, "x: {from: denoise_on.d, delay: 1}", "x: {from: sum_on.s, delay: 1}")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, ok))
    assert code == 0, err


@pytest.mark.parametrize("delay,needle", [("-1", "greater than or equal to 0"),
                                          ("1.5", "valid integer")])
def test_negative_or_fractional_delay(tmp_path, capsys, tpm_text, delay, needle):
    bad = edit(tpm_text, "x: {from: denoise_on.d, delay: 1}", f"x: {{from: denoise_on.d, delay: {delay}}}")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "nodes.lateral_on.inputs.x.delay", needle)


def test_undefined_graph_parameter_reference(tmp_path, capsys, tpm_text):
    bad = edit(tpm_text, "{delta_c: 0.01, t_c: $t_c}", "{delta_c: 0.01, t_c: $tc}")
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, bad))
    assert_one_line_error(code, err, "'$tc'", "did you mean 't_c'")


def test_missing_version_field(tmp_path, capsys, tpm_text):
    code, err = run_cli(capsys, "validate", write_graph(tmp_path, edit(tpm_text, "loomgraph: 1\n", "")))
    assert_one_line_error(code, err, "loomgraph: 1")


def test_missing_graph_file(tmp_path, capsys):
    code, err = run_cli(capsys, "validate", tmp_path / "nope.yaml")
    assert_one_line_error(code, err, "nope.yaml", "not found")


def test_bad_set_override(capsys, loom_npy, tmp_path):
    code, err = run_cli(capsys, "run", GRAPHS / "tpm.yaml", loom_npy, "--out", tmp_path,
                        "--set", "spiking.treshold=0.5")
    assert_one_line_error(code, err, "treshold", "did you mean 'threshold'")


# ----------------------------------------------------------------- inputs

def test_missing_input_file(tmp_path, capsys):
    code, err = run_cli(capsys, "run", GRAPHS / "tpm.yaml", tmp_path / "missing.mp4", "--out", tmp_path)
    assert_one_line_error(code, err, "missing.mp4")


@pytest.mark.skipif(os.geteuid() == 0, reason="root can read any file")
def test_unreadable_input_file(tmp_path, capsys):
    path = tmp_path / "locked.npy"
    np.save(path, np.zeros((3, 8, 8), np.float32))
    path.chmod(0)
    code, err = run_cli(capsys, "run", GRAPHS / "tpm.yaml", path, "--out", tmp_path)
    assert_one_line_error(code, err, "locked.npy")


def test_empty_video(tmp_path, capsys):
    path = tmp_path / "empty.mp4"
    path.write_bytes(b"")
    code, err = run_cli(capsys, "run", GRAPHS / "tpm.yaml", path, "--out", tmp_path)
    assert_one_line_error(code, err, "empty.mp4")


@pytest.mark.parametrize("array,needle", [
    (np.zeros((4, 8), np.float32), "shape"),
    (np.zeros((3, 8, 8, 4), np.float32), "shape"),
    (np.zeros((3, 8, 8), np.complex64), "dtype"),
])
def test_array_of_wrong_shape_or_dtype(tmp_path, capsys, array, needle):
    path = tmp_path / "bad.npy"
    np.save(path, array)
    code, err = run_cli(capsys, "run", GRAPHS / "tpm.yaml", path, "--out", tmp_path)
    assert_one_line_error(code, err, "bad.npy", needle)


@pytest.mark.parametrize("value", [np.nan, np.inf])
def test_frames_with_nan_or_inf(tmp_path, capsys, value):
    frames = np.full((5, 16, 16), 50, np.float32)
    frames[3, 2, 2] = value
    path = tmp_path / "nan.npy"
    np.save(path, frames)
    code, err = run_cli(capsys, "run", GRAPHS / "tpm.yaml", path, "--out", tmp_path)
    assert_one_line_error(code, err, "frame 3", "NaN or infinite")


def test_bad_size_option(capsys, loom_npy, tmp_path):
    code, err = run_cli(capsys, "run", GRAPHS / "tpm.yaml", loom_npy, "--size", "96by128", "--out", tmp_path)
    assert_one_line_error(code, err, "HxW")


def test_a_real_process_prints_no_traceback(tmp_path, tpm_text):
    bad = write_graph(tmp_path, edit(tpm_text, "layer: denoise", "layer: denoize"))
    proc = subprocess.run([sys.executable, "-m", "loomgraph.cli", "validate", str(bad)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "did you mean 'denoise'" in proc.stderr


@pytest.mark.parametrize("fps", ["0", "-5", "nan", "inf"])
def test_a_frame_rate_that_is_not_positive(capsys, loom_npy, tmp_path, fps):
    code, err = run_cli(capsys, "run", GRAPHS / "tpm.yaml", loom_npy, "--fps", fps, "--out", tmp_path)
    assert_one_line_error(code, err, "--fps", "positive frame rate")


@pytest.mark.parametrize("argv", [
    ["run", "tpm", "x.npy", "--fps", "0x10"],
    ["run", "tpm", "x.npy", "--mode", "fast"],
    ["run", "tpm", "x.npy", "--size", "-5x5"],
    ["frobnicate"],
    [],
])
def test_usage_errors_are_one_line_with_status_2(capsys, argv):
    """issue 13: argparse printed its usage block first (6 lines)."""
    code, err = run_cli(capsys, *argv)
    assert_one_line_error(code, err, "loomgraph: error:", "--help")


@pytest.mark.parametrize("command", [["schedule", "tpm"], ["stimuli", "looming", "--out", "x.npy"],
                                     ["render", "x", "--out", "y.mp4"]])
@pytest.mark.parametrize("fps", ["nan", "-5", "0", "inf"])
def test_every_command_checks_the_frame_rate_alike(capsys, command, fps):
    """issue 13: `schedule --fps nan` succeeded with dt=nan ms where `run` refused it."""
    code, err = run_cli(capsys, *command, "--fps", fps)
    assert_one_line_error(code, err, "--fps", "positive frame rate")


@pytest.mark.parametrize("value", ["1e400", "-1e400", "inf", "nan"])
def test_a_non_finite_parameter_is_refused_however_it_is_spelled(capsys, tmp_path, tpm_text, value):
    """issue 13: 1e400 was taken as inf (and result.json recorded "beta": null)."""
    code, err = run_cli(capsys, "run", "tpm", "stimulus:looming", "--set", f"nmp.beta={value}",
                        "--out", tmp_path)
    assert_one_line_error(code, err, "nmp.params.beta")
    path = write_graph(tmp_path, tpm_text.replace("beta: 0.25", f"beta: {value}", 1))
    assert f"beta: {value}" in path.read_text()
    code, err = run_cli(capsys, "validate", path)
    assert code == 2 and "beta" in err, err


@pytest.mark.parametrize("argv", [["run", "tpm", "stimulus:looming"], ["demo"],
                                  ["reproduce", "chapter3", "--quick"], ["stimuli", "looming"]])
@pytest.mark.parametrize("out", ["", "  "])
def test_an_empty_out_path_is_refused(capsys, argv, out):
    """issue 13: `--out ''` wrote into the current folder."""
    code, err = run_cli(capsys, *argv, "--out", out)
    assert_one_line_error(code, err, "--out", "empty path")


@pytest.mark.parametrize("name", ["../../x", "a/b", "x.y"])
def test_output_and_input_names_are_identifiers(capsys, tmp_path, tpm_text, name):
    """issue 13: output names like ../../x became member names in outputs.npz."""
    path = write_graph(tmp_path, tpm_text.replace("\noutputs:\n  nmp: nmp.nmp",
                                                  f'\noutputs:\n  "{name}": nmp.nmp', 1))
    assert f'\n  "{name}": nmp.nmp' in path.read_text()
    code, err = run_cli(capsys, "validate", path)
    assert code == 2 and "output names use letters, digits and '_' only" in err, err
