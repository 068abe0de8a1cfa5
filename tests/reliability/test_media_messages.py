"""What the user reads about a bad or doubtful input is loomgraph's own one line (issue 13).

* OpenCV, libpng and FFmpeg print their own stderr lines (a corrupt PNG, a float TIFF, a
  refused stream URL); they are captured, so the error is the only line, and it quotes the
  decoder's reason.
* A video with no header (the tail half of an .mp4) runs on the frames that decode at a
  guessed 25 fps: one warning line says the rate and the frame count were guessed.
"""

import json
import subprocess
import sys

import numpy as np
import pytest

from ..conftest import REPO


def loomgraph_run(*args, out):
    proc = subprocess.run([sys.executable, "-m", "loomgraph", "run", "tpm", *map(str, args),
                           "--size", "24x32", "--quiet", "--no-plot", "--out", str(out)],
                          cwd=REPO, capture_output=True, text=True, timeout=240)
    return proc.returncode, [line for line in proc.stderr.splitlines() if line.strip()]


def image_folder(root, name, write_bad):
    import cv2
    folder = root / name
    folder.mkdir()
    for i in range(3):
        cv2.imwrite(str(folder / f"f{i}.png"), np.full((8, 8), 40 * i, np.uint8))
    write_bad(folder)
    return folder


def _corrupt_png(folder):
    data = (folder / "f1.png").read_bytes()
    (folder / "f1.png").write_bytes(data[:-20] + b"\0" * 4 + data[-16:])   # IDAT checksum


def _float_tiff(folder):
    import cv2
    for path in folder.iterdir():
        path.unlink()
    for i in range(3):
        cv2.imwrite(str(folder / f"f{i}.tif"), np.full((8, 8), 40.5 * i, np.float32))


@pytest.mark.parametrize("name,write_bad,reason", [
    ("corrupt_png", _corrupt_png, "incorrect data check"),       # libpng printed it itself
    ("float_tiff", _float_tiff, "32-bit samples"),               # OpenCV's [ WARN ] line
])
def test_a_decoder_message_is_folded_into_the_one_error_line(tmp_path, name, write_bad, reason):
    folder = image_folder(tmp_path, name, write_bad)
    code, lines = loomgraph_run(folder, out=tmp_path / "out")
    assert code == 2
    assert len(lines) == 1 and lines[0].startswith("loomgraph: error:"), lines
    assert "cannot decode this image" in lines[0] and reason in lines[0]


def test_a_refused_stream_url_is_one_line(tmp_path):
    code, lines = loomgraph_run("http://127.0.0.1:9/clip.mp4", out=tmp_path / "out")
    assert code == 2
    assert len(lines) == 1 and "OpenCV cannot open the stream" in lines[0], lines


@pytest.fixture(scope="module")
def noisy_video(tmp_path_factory):
    """120 frames of noise at 30 fps, a key frame every 10: its second half decodes alone."""
    import av
    path = tmp_path_factory.mktemp("video") / "noise.mp4"
    rng = np.random.default_rng(0)
    with av.open(str(path), "w") as container:
        stream = container.add_stream("mpeg4", rate=30)
        stream.width, stream.height, stream.pix_fmt = 64, 48, "yuv420p"
        stream.codec_context.gop_size = 10
        for _ in range(120):
            image = rng.integers(0, 255, (48, 64, 3), dtype=np.uint8)
            for packet in stream.encode(av.VideoFrame.from_ndarray(image, format="rgb24")):
                container.mux(packet)
        for packet in stream.encode():
            container.mux(packet)
    return path


def test_a_video_without_header_warns_that_its_rate_was_guessed(tmp_path, noisy_video):
    data = noisy_video.read_bytes()
    tail = tmp_path / "tail.mp4"
    tail.write_bytes(data[len(data) // 2:])
    code, lines = loomgraph_run(tail, out=tmp_path / "out")
    assert code == 0, lines
    assert len(lines) == 1 and lines[0].startswith("loomgraph: warning:"), lines
    assert "no header" in lines[0] and "guessed" in lines[0] and "--fps" in lines[0]
    result = json.loads((tmp_path / "out" / "result.json").read_text())
    assert 0 < result["frames"] < 120 and result["frames_expected"] is None
    # the whole file records its rate and count: no warning
    code, lines = loomgraph_run(noisy_video, out=tmp_path / "whole")
    assert code == 0 and lines == []
