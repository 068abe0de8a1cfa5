"""Media faults: each is one clear InputError line (exit 2), or a documented skip with a warning.

The decisions are listed in docs/errors.md ("Faulty inputs").  Every case runs through
``loomgraph run`` in-process, so the exit status and the printed line are what a user sees.
"""

import os
import signal
import zipfile

import av
import cv2
import numpy as np
import pytest

from loomgraph.cli import main


def encode(path, frames, *, fmt=None, codec="mpeg4", options=None):
    h, w = frames[0].shape[:2]
    with av.open(str(path), "w", format=fmt, options=options or {}) as c:
        s = c.add_stream(codec, rate=30)
        s.width, s.height, s.pix_fmt = w, h, "yuv420p"
        for img in frames:
            for p in s.encode(av.VideoFrame.from_ndarray(img, format="rgb24")):
                c.mux(p)
        for p in s.encode():
            c.mux(p)


def clip(n, h=48, w=64):
    out = []
    for i in range(n):
        img = np.full((h, w, 3), 40, np.uint8)
        r = 3 + i
        cv2.circle(img, (w // 2, h // 2), r, (220, 220, 220), -1)
        out.append(img)
    return out


@pytest.fixture(scope="module")
def media(tmp_path_factory):
    d = tmp_path_factory.mktemp("media")
    encode(d / "good.mp4", clip(30))
    data = (d / "good.mp4").read_bytes()
    (d / "truncated.mp4").write_bytes(data[: len(data) // 2])           # index (moov) lost
    encode(d / "fast.mp4", clip(30), options={"movflags": "faststart"})
    fast = (d / "fast.mp4").read_bytes()
    (d / "truncated_faststart.mp4").write_bytes(fast[: len(fast) * 2 // 3])
    corrupt = bytearray(data)
    rng = np.random.default_rng(0)
    corrupt[len(data) // 3: len(data) // 3 + 400] = rng.integers(0, 256, 400, dtype=np.uint8).tobytes()
    (d / "corrupt.mp4").write_bytes(bytes(corrupt))
    (d / "garbage.mkv").write_bytes(rng.integers(0, 256, 5000, dtype=np.uint8).tobytes())
    # a video whose frame size changes mid-stream: two MPEG-TS segments back to back
    encode(d / "a.ts", clip(10, 48, 64), fmt="mpegts", codec="mpeg2video")
    encode(d / "b.ts", clip(10, 32, 40), fmt="mpegts", codec="mpeg2video")
    (d / "size_change.mkv").write_bytes((d / "a.ts").read_bytes() + (d / "b.ts").read_bytes())
    for name in ("zero.mp4", "zero.npy", "zero.npz"):
        (d / name).write_bytes(b"")
    np.save(d / "frames.npy", np.zeros((4, 8, 8), np.uint8))
    npy = (d / "frames.npy").read_bytes()
    (d / "truncated.npy").write_bytes(npy[: len(npy) - 100])
    np.savez(d / "frames.npz", frames=np.zeros((4, 8, 8), np.uint8))
    npz = (d / "frames.npz").read_bytes()
    (d / "truncated.npz").write_bytes(npz[: len(npz) // 2])
    np.savez(d / "two.npz", a=np.zeros((2, 8, 8)), b=np.zeros((2, 4, 4)))
    with zipfile.ZipFile(d / "ragged.npz", "w") as z:    # an npz cannot hold ragged frames
        z.writestr("frames.npy", b"not an array header")
    folders = {"mixed": ["a.png", "notes.txt", "b.png"], "sizes": ["a.png", "small.png"],
               "bad_image": ["a.png", "b.png", "c.png"], "only_text": ["notes.txt"],
               "empty": [], "broken_link": ["a.png", "b.png"]}
    for name, files in folders.items():
        f = d / name
        f.mkdir()
        for i, fname in enumerate(files):
            if fname.endswith(".txt"):
                (f / fname).write_text("not an image")
            else:
                h = 12 if fname == "small.png" else 24
                cv2.imwrite(str(f / fname), np.full((h, 32), 30 * i, np.uint8))
    (d / "bad_image" / "c.png").write_bytes(b"\x89PNG garbage")
    os.symlink(d / "nowhere.png", d / "broken_link" / "c.png")
    (d / "sub").mkdir()
    cv2.imwrite(str(d / "sub" / "a.png"), np.zeros((24, 32), np.uint8))
    (d / "sub" / "nested").mkdir()
    os.symlink(d / "nowhere.mp4", d / "broken.mp4")
    (d / "folder.npy").mkdir()
    os.mkfifo(d / "fifo.npy")
    os.mkfifo(d / "fifo.mp4")
    fifo_folder = d / "fifo_images"
    fifo_folder.mkdir()
    cv2.imwrite(str(fifo_folder / "a.png"), np.zeros((24, 32), np.uint8))
    os.mkfifo(fifo_folder / "b.png")
    (d / "image.png").write_bytes((d / "mixed" / "a.png").read_bytes())
    (d / "frames.txt").write_text("hello")
    return d


# (input, expected message fragment) — an error: exit 2, one line
ERRORS = [
    ("truncated.mp4", "not a decodable video"),
    ("corrupt.mp4", "decoding failed at frame"),
    ("garbage.mkv", "not a decodable video"),
    ("size_change.mkv", "but frame 0 is 48x64; all frames must have the same size"),
    ("zero.mp4", "not a decodable video"),
    ("zero.npy", "not a readable .npy array"),
    ("zero.npz", "not a readable .npz archive"),
    ("truncated.npy", "not a readable .npy array"),
    ("truncated.npz", "truncated.npz"),
    ("two.npz", "several arrays"),
    ("ragged.npz", "ragged.npz"),
    ("sizes", "all frames must have the same size"),
    ("bad_image", "cannot decode this image"),
    ("broken_link", "cannot open"),
    ("only_text", "contains no images"),
    ("empty", "contains no images"),
    ("broken.mp4", "no such file or folder"),
    ("folder.npy", "contains no images"),
    ("fifo.npy", "is a FIFO, not a regular file"),
    ("fifo.mp4", "is a FIFO, not a regular file"),
    ("fifo_images", "is a FIFO, not a regular file"),
    ("image.png", "give the folder that holds them"),
    ("frames.txt", "unsupported input type"),
    ("missing.mp4", "no such file or folder"),
]

# (input, warning fragment) — runs, with a warning on stderr
SKIPS = [
    ("mixed", "skipping file that is not an image"),
    ("sub", "skipping sub-folder"),
    ("truncated_faststart.mp4", r"decoded \d+ of the 30 frames the container records"),
]


def run_cli(path, out, capfd):
    capfd.readouterr()
    code = main(["run", "tpm", str(path), "--size", "24x32", "--quiet", "--no-plot",
                 "--out", str(out)])
    return code, capfd.readouterr().err


def _hung(signum, frame):
    raise AssertionError("the input hung (a FIFO opened for reading waits for a writer)")


@pytest.mark.parametrize("name,fragment", ERRORS, ids=[e[0] for e in ERRORS])
def test_a_faulty_input_is_one_clear_error(media, tmp_path, capfd, name, fragment):
    previous = signal.signal(signal.SIGALRM, _hung)
    signal.alarm(60)
    try:
        code, err = run_cli(media / name, tmp_path / "out", capfd)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    lines = [line for line in err.strip().splitlines()
             if line.startswith("loomgraph: error:")]
    assert code == 2, err
    assert len(lines) == 1 and "Traceback" not in err, err
    assert fragment in lines[0], lines[0]
    assert not (tmp_path / "out" / "result.json").exists()


@pytest.mark.parametrize("name,fragment", SKIPS, ids=[s[0] for s in SKIPS])
def test_a_documented_skip_runs_with_a_warning(media, tmp_path, capfd, name, fragment):
    with pytest.warns(UserWarning, match=fragment):
        code, err = run_cli(media / name, tmp_path / "out", capfd)
    assert code == 0, err
    assert (tmp_path / "out" / "result.json").exists()


def test_the_good_video_runs(media, tmp_path, capfd):
    code, err = run_cli(media / "good.mp4", tmp_path / "out", capfd)
    assert code == 0, err
