"""``loomgraph stimuli``: list, describe and render the thesis' stimuli to a file."""

import numpy as np
import pytest

from loomgraph.cli import main
from loomgraph.stimuli import STIMULI, generate


def test_list_names_every_stimulus(capsys):
    assert main(["stimuli", "list"]) == 0
    out = capsys.readouterr().out
    for name in STIMULI:
        assert name in out


def test_describe_shows_parameters(capsys):
    assert main(["stimuli", "translating"]) == 0
    assert "speed" in capsys.readouterr().out


def test_render_to_npy_matches_generate(tmp_path, capsys):
    out = tmp_path / "t.npy"
    code = main(["stimuli", "translating", "--out", str(out), "--set", "speed=30",
                 "--set", "background_lum=128", "--size", "24x32", "--fps", "60"])
    assert code == 0
    frames = np.load(out)
    expected = generate("translating", {"speed": 30, "background_lum": 128}, size=(24, 32), fps=60)
    np.testing.assert_array_equal(frames, expected)
    assert "loomgraph run" in capsys.readouterr().out


def test_render_to_npz_with_seed_runs_in_a_graph(tmp_path):
    out = tmp_path / "n.npz"
    assert main(["stimuli", "noisy_looming", "--out", str(out), "--set", "k=30", "--seed", "3",
                 "--size", "24x32"]) == 0
    frames = np.load(out)["frames"]
    np.testing.assert_array_equal(frames, generate("noisy_looming", {"k": 30}, size=(24, 32), seed=3))
    assert main(["run", "tpm", str(out), "--size", "24x32", "--out", str(tmp_path / "run"),
                 "--no-plot"]) == 0


@pytest.mark.parametrize("argv, message", [
    (["stimuli", "loomin", "--out", "x.npy"], "did you mean 'looming'"),
    (["stimuli", "looming", "--out", "x.png"], "write a .npy or .npz file"),
    (["stimuli", "looming", "--out", "x.npy", "--set", "speed=3"], "unknown parameter 'speed'"),
    (["stimuli", "looming", "--out", "x.npy", "--set", "end_size=0.5"], "end_size"),
    (["stimuli", "looming", "--out", "x.npy", "--size", "9"], "HxW"),
    (["stimuli", "looming", "--set", "end_size=30"], "needs --out"),
    (["stimuli", "looming", "--out", "x.npy", "--set", "nmp.beta=3"], "no node prefix"),
])
def test_bad_input_is_one_line_and_exit_2(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
