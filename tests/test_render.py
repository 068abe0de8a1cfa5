"""``loomgraph render DIR``: probes.npz as a PNG strip (Fig. 3.8), an MP4 or a GIF."""

import av
import numpy as np
import pytest
from PIL import Image

from loomgraph.cli import main
from loomgraph.plotting.probes import colourise, load_probes, pick_frames

PROBES = ["on_off.on", "on_off.off", "denoise_off.d", "competition.mp"]


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    argv = ["run", "tpm", "stimulus:looming:approach_frames=12,leading_frames=2", "--size", "24x32",
            "--out", str(out), "--no-plot"]
    for p in PROBES:
        argv += ["--probe", p]
    assert main(argv) == 0
    return out


def test_probes_split_into_maps_and_scalars(run_dir):
    probes = load_probes(run_dir)
    assert list(probes.frames) == PROBES[:3] and list(probes.scalars) == ["competition.mp"]
    assert probes.length == 14


def test_png_strip_has_a_row_per_layer(run_dir, capsys):
    assert main(["render", str(run_dir)]) == 0
    image = Image.open(run_dir / "probes.png")
    assert image.format == "PNG" and image.width > 300
    assert "probes.png" in capsys.readouterr().out


def test_mp4_has_one_frame_per_input_frame(run_dir):
    out = run_dir / "layers.mp4"
    assert main(["render", str(run_dir), "--out", str(out), "--probe", "on_off.off",
                 "--probe", "denoise_off.d"]) == 0
    with av.open(str(out)) as container:
        frames = [f for f in container.decode(video=0)]
    assert len(frames) == 14
    assert frames[0].width >= 2 * 2 * 32                   # two tiles, scale 2


def test_gif(run_dir):
    out = run_dir / "layers.gif"
    assert main(["render", str(run_dir), "--out", str(out), "--fps", "5"]) == 0
    image = Image.open(out)
    assert image.n_frames == 14


def test_colour_scale_is_shared_over_the_clip():
    stack = np.zeros((2, 3, 3), np.float32)
    stack[0, 1, 1], stack[1, 1, 1] = 10.0, 5.0
    rgb = colourise(stack)
    assert rgb.shape == (2, 3, 3, 3) and rgb.dtype == np.uint8
    assert rgb[0, 1, 1].sum() > rgb[1, 1, 1].sum()         # brighter where larger


def test_pick_frames_spreads_evenly():
    assert pick_frames(10, 4) == [0, 3, 6, 9]
    assert pick_frames(3, 8) == [0, 1, 2]


@pytest.mark.parametrize("extra, message", [
    (["--probe", "nope.x"], "not in probes.npz"),
    (["--format", "png", "--frame", "99"], "frames 0…13"),
    (["--out", "x.bmp"], "choose one of png, gif, mp4"),
])
def test_bad_input(run_dir, extra, message, capsys):
    assert main(["render", str(run_dir), *extra]) == 2
    assert message in capsys.readouterr().err


def test_folder_without_probes(tmp_path, capsys):
    assert main(["render", str(tmp_path)]) == 2
    assert "no probes.npz" in capsys.readouterr().err


def test_scalar_only_probes_cannot_make_a_video(run_dir, capsys):
    assert main(["render", str(run_dir), "--probe", "competition.mp", "--out",
                 str(run_dir / "x.gif")]) == 2
    assert "frame probe" in capsys.readouterr().err
