"""The command-line contract of DESIGN.md, end to end."""

import json
import subprocess
import sys

import numpy as np

from loomgraph.cli import main

from .conftest import GRAPHS


def test_run_on_a_real_crash_clip_writes_result_and_plot(crash_dir, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(GRAPHS / "tpm.yaml"), str(crash_dir / "c13.mp4"), "--out", str(out)]) == 0
    result = json.loads((out / "result.json").read_text())
    assert result["graph"] == "tpm" and result["fps"] == 30
    assert result["frames"] == len(result["outputs"]["nmp"]) > 100
    assert {"nmp", "spike", "alarm"} <= set(result["outputs"])
    assert "alarm_frame" in result
    assert (out / "nmp.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    header = (out / "frames.csv").read_text().splitlines()[0].split(",")
    assert header[:2] == ["frame", "time_s"] and "nmp" in header
    assert "alarm" in capsys.readouterr().out


def test_run_with_probes_sets_and_a_stimulus(tmp_path):
    out = tmp_path / "o"
    code = main(["run", "tpm", "stimulus:looming:background_lum=128", "--out", str(out),
                 "--probe", "denoise_off.d", "--set", "spiking.threshold=0.9", "--size", "48x64"])
    assert code == 0
    probes = np.load(out / "probes.npz")
    assert probes["denoise_off.d"].shape[1:] == (48, 64)
    result = json.loads((out / "result.json").read_text())
    assert result["params"]["spiking"]["threshold"] == 0.9


def test_fps_option_overrides_the_video(crash_dir, tmp_path):
    out = tmp_path / "o"
    assert main(["run", "tpm", str(crash_dir / "nc03.mp4"), "--fps", "60", "--out", str(out),
                 "--no-plot"]) == 0
    assert json.loads((out / "result.json").read_text())["fps"] == 60


def test_demo_writes_the_plot_and_alarms(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "nmp.png").exists()
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["alarm_frame"] is not None
    assert "alarm at frame" in capsys.readouterr().out


def test_validate_schedule_and_layers(capsys):
    assert main(["validate", *map(str, sorted(GRAPHS.glob("*.yaml")))]) == 0
    assert capsys.readouterr().out.count("ok:") == len(list(GRAPHS.glob("*.yaml")))
    assert main(["schedule", "tpm"]) == 0
    assert "delay edges:" in capsys.readouterr().out
    assert main(["layers"]) == 0
    listing = capsys.readouterr().out
    for name in ("photoreceptor", "denoise", "competition", "alarm", "feed_forward_inhibition"):
        assert name in listing
    assert main(["layers", "photoreceptor"]) == 0
    assert "3.1" in capsys.readouterr().out


def test_installed_command_exists():
    proc = subprocess.run([sys.executable, "-m", "loomgraph.cli", "--help"], capture_output=True, text=True)
    assert proc.returncode == 0 and "run" in proc.stdout
