"""Output and input paths that cannot work give one line and exit 2 for every command.

Each case is a command whose output goes to a folder that cannot be created (under a regular
file, or under /proc), or whose input is a file where a folder is expected.  Three of these
ended in tracebacks before (reproduce, enhance, report).
"""

import numpy as np
import pytest

from loomgraph.cli import main

CASES = [
    ["run", "tpm", "stimulus:looming", "--size", "24x32", "--quiet", "--out", "{file}/out"],
    ["run", "tpm", "stimulus:looming", "--size", "24x32", "--quiet", "--out", "{file}"],
    ["reproduce", "chapter3", "--quick", "--out", "{file}/r"],
    ["reproduce", "chapter3", "--quick", "--out", "/proc/no/such"],
    ["stimuli", "looming", "--out", "{file}/a.npy"],
    ["enhance", "{image}", "--method", "clahe", "--out", "/proc/no/such/e.png"],
    ["enhance", "{image}", "--method", "clahe", "--out", "{file}/e.png"],
    ["report", "{file}"],
    ["report", "{tmp}"],
    ["render", "{file}"],
    ["sweep", "{sweep}", "--out", "{file}/s"],
    ["validate", "{tmp}"],
    ["schedule", "{file}"],
    ["combine", "md", "clahe", "--out", "/proc/no/such.yaml"],
]


@pytest.fixture
def paths(tmp_path):
    import cv2
    file = tmp_path / "a_file"
    file.write_text("x")
    image = tmp_path / "dark.png"
    cv2.imwrite(str(image), np.full((24, 32), 20, np.uint8))
    sweep = tmp_path / "s.yaml"
    sweep.write_text("sweep: 1\nname: s\nrun: {size: [24, 32]}\nmodels: {A: {graph: tpm}}\n"
                     "datasets: {d: {stimulus: looming}}\n")
    return {"file": str(file), "image": str(image), "sweep": str(sweep), "tmp": str(tmp_path)}


@pytest.mark.parametrize("args", CASES, ids=lambda a: " ".join(a[:2]) + " " + a[-1])
def test_a_bad_path_is_one_line(paths, capfd, args):
    argv = [a.format(**paths) for a in args]
    capfd.readouterr()
    code = main(argv)
    err = capfd.readouterr().err.strip()
    assert code == 2, err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("loomgraph: error:"), err
