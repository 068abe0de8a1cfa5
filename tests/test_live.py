"""Live input: VideoCapture sources, --realtime pacing, alarms as they happen, latency, Ctrl-C."""

import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest

from loomgraph.io import live
from loomgraph.io.faults import STOP_AT
from loomgraph.cli import main
from loomgraph.stimuli import generate

from .conftest import REPO


def write_video(path, frames, fps=30):
    import av
    with av.open(str(path), "w") as container:
        stream = container.add_stream("mpeg4", rate=fps)
        stream.height, stream.width = frames.shape[1:3]
        stream.pix_fmt = "yuv420p"
        stream.bit_rate = 4_000_000
        for frame in frames:
            rgb = np.repeat(np.clip(frame, 0, 255).astype(np.uint8)[..., None], 3, axis=2)
            for packet in stream.encode(av.VideoFrame.from_ndarray(rgb, format="rgb24")):
                container.mux(packet)
        for packet in stream.encode():
            container.mux(packet)
    return path


@pytest.fixture(scope="module")
def looming_video(tmp_path_factory):
    frames = generate("looming", {"approach_frames": 40, "leading_frames": 10, "hold_frames": 10},
                      size=(96, 128))
    return write_video(tmp_path_factory.mktemp("video") / "looming.mp4", frames)


def test_live_inputs_are_recognised():
    assert live.is_live("camera:0") and live.is_live("/dev/video2")
    assert live.is_live("rtsp://host/stream") and live.is_live("HTTP://host/x.mjpg")
    assert not live.is_live("clip.mp4") and not live.is_live("stimulus:looming")


def test_a_video_read_through_videocapture_gives_every_frame(looming_video):
    source = live.open_capture(str(looming_video))
    assert source.fps == pytest.approx(30) and (source.height, source.width) == (96, 128)
    frames = list(source)
    assert len(frames) == 60 and frames[0].shape == (96, 128, 3)
    assert sorted(source.arrivals) == list(range(60))


def test_live_run_prints_alarms_as_they_happen_and_reports_latency(looming_video, tmp_path,
                                                                    capsys):
    out = tmp_path / "live"
    assert main(["run", "tpm", str(looming_video), "--live", "--out", str(out)]) == 0
    printed = capsys.readouterr().out.splitlines()
    alarm_lines = [i for i, line in enumerate(printed) if line.startswith("ALARM at frame")]
    summary = next(i for i, line in enumerate(printed) if line.startswith("tpm on "))
    assert alarm_lines and alarm_lines[0] < summary          # printed before the run ended
    result = json.loads((out / "result.json").read_text())
    assert result["frames"] == 60
    onset = int(printed[alarm_lines[0]].split()[3])
    assert onset == result["alarm_frame"]
    assert f"frame {onset}" in (out / "alarms.log").read_text()
    latency = (out / "latency.csv").read_text().splitlines()
    assert latency[0] == "frame,latency_ms" and len(latency) == 61
    assert all(0 <= float(line.split(",")[1]) < 5000 for line in latency[1:])
    assert any(line.startswith("latency (arrival → processed) over 60 frames") for line in printed)


def test_realtime_paces_a_video_at_its_frame_rate(looming_video, tmp_path, capsys):
    start = time.perf_counter()
    assert main(["run", "tpm", str(looming_video), "--realtime", "--out", str(tmp_path)]) == 0
    elapsed = time.perf_counter() - start
    assert elapsed >= 59 / 30
    assert "ALARM at frame" in capsys.readouterr().out
    assert json.loads((tmp_path / "result.json").read_text())["frames"] == 60


def test_alarm_log_reports_onsets_only(tmp_path, capsys):
    source = live.LiveSource("cam", 30.0, None, lambda: [])
    log = live.AlarmLog(source, 30.0, log_path=tmp_path / "alarms.log")
    flags = [False, True, True, False, True]
    for t, flag in enumerate(flags):
        source.arrivals[t] = time.perf_counter()
        log({"out:alarm": np.array([[flag]]), "out:nmp": np.array([[0.5]])}, t)
    assert log.onsets == [1, 4] and len(log.latencies) == 5
    assert capsys.readouterr().out.count("ALARM") == 2
    assert (tmp_path / "alarms.log").read_text().count("ALARM at frame") == 2


def test_ctrl_c_stops_cleanly_and_writes_the_results_so_far(tmp_path):
    frames = generate("looming", {"approach_frames": 100, "leading_frames": 50}, size=(48, 64))
    video = write_video(tmp_path / "long.mp4", frames)          # 150 frames: 5 s at 30 fps
    out = tmp_path / "out"
    # Ctrl-C once 30 frames are done: the run stops itself at that step (loomgraph.io.faults)
    # rather than at a moment a sleep guesses, which a loaded machine may not have reached
    proc = subprocess.Popen([sys.executable, "-m", "loomgraph", "run", "tpm", str(video),
                             "--realtime", "--size", "48x64", "--out", str(out)],
                            cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, STOP_AT: "frames 30=INT"})
    try:
        stdout, stderr = proc.communicate(timeout=300)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert "as it comes" in stdout, stdout + stderr
    assert proc.returncode == 130, stderr
    assert "interrupted: stopped after 30 frames" in stderr and "Traceback" not in stderr
    result = json.loads((out / "result.json").read_text())
    assert result["frames"] == 30
    assert len(result["outputs"]["nmp"]) == result["frames"]
    assert len((out / "latency.csv").read_text().splitlines()) == result["frames"] + 1


def test_a_missing_camera_is_one_clear_error(capsys):
    assert main(["run", "tpm", "camera:7", "--out", "/tmp/never"]) == 2
    assert main(["run", "tpm", "camera:front", "--out", "/tmp/never"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(e.startswith("loomgraph: error: camera:") for e in err)
    assert "camera:N" in err[1]
