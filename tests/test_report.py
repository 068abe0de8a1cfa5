"""``loomgraph report``: one self-contained HTML file, checked in headless Chromium."""

import re
import shutil
import subprocess
import tempfile

import pytest

from loomgraph.cli import main
from loomgraph.sweep import Store, load_sweep
from loomgraph.sweep.tables import write_tables
from loomgraph.sweep.tasks import execute_task

from .sweep.conftest import QUICK_SWEEP

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")

# Written into a copy of the report: counts what the browser rendered.
CHECK_SCRIPT = """
<script>
window.addEventListener('load', function () {
  var images = Array.prototype.slice.call(document.images);
  var decoded = images.filter(function (i) { return i.complete && i.naturalWidth > 0; });
  var out = document.createElement('div');
  out.id = 'render-check';
  out.setAttribute('data-images', images.length);
  out.setAttribute('data-decoded', decoded.length);
  out.setAttribute('data-tables', document.querySelectorAll('table').length);
  out.setAttribute('data-summary-rows', document.querySelectorAll('table.summary tbody tr').length);
  out.setAttribute('data-min-width', Math.min.apply(null, decoded.map(function (i) { return i.naturalWidth; })));
  document.body.appendChild(out);
});
</script>
"""


@pytest.fixture(scope="module")
def sweep_folder(tmp_path_factory):
    """A finished sweep folder, run in this process (no Dask) to keep the test quick."""
    folder = tmp_path_factory.mktemp("report")
    path = folder / "sweep.yaml"
    path.write_text(QUICK_SWEEP)
    sweep = load_sweep(path)
    store = Store(folder / "out")
    store.prepare(sweep.name, sweep.text, sweep.plan())
    for task in sweep.tasks:
        execute_task(task, str(store.root), "test-run")
    write_tables(store, sweep.plan())
    return store.root


@pytest.fixture(scope="module")
def report(sweep_folder):
    assert main(["report", str(sweep_folder)]) == 0
    return sweep_folder / "report.html"


def test_the_report_is_self_contained(report):
    text = report.read_text()
    assert text.startswith("<!DOCTYPE html>")
    assert not re.search(r"""(src|href)=['"](?!data:)""", text), "the report links to a file"
    assert "<script" not in text
    for heading in ("Summary", "Ablation", "NMP curves", "Probed layers", "Trends and sensitivity"):
        assert f"<h2>{heading}</h2>" in text, heading
    assert "What the thesis reports" in text and "Fig. 3.9" in text
    assert "remove: denoise_on" in text          # the models' edits are shown


def test_report_on_a_folder_that_is_not_a_sweep(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    assert "no plan.json" in capsys.readouterr().err


@pytest.mark.skipif(CHROMIUM is None, reason="needs Debian's chromium (installed by .ci/run)")
def test_tables_and_figures_render_in_chromium(report, tmp_path):
    page = tmp_path / "checked.html"
    page.write_text(report.read_text().replace("</body>", CHECK_SCRIPT + "</body>"))
    profile = tempfile.mkdtemp(prefix="chromium-profile-")
    flags = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             "--no-first-run", f"--user-data-dir={profile}", "--virtual-time-budget=10000"]
    try:
        dom = subprocess.run(flags + ["--dump-dom", page.as_uri()], capture_output=True, text=True,
                             timeout=120).stdout
        shot = tmp_path / "shot.png"
        subprocess.run(flags + [f"--screenshot={shot}", "--window-size=1280,2000", report.as_uri()],
                       capture_output=True, timeout=120)
    finally:
        shutil.rmtree(profile, ignore_errors=True)
    check = re.search(r'<div id="render-check"([^>]*)>', dom)
    assert check, dom[-2000:]
    attrs = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', check.group(1)))
    expected_images = report.read_text().count("<img ")
    assert int(attrs["images"]) == expected_images > 10
    assert attrs["decoded"] == attrs["images"], attrs          # every PNG decoded
    assert int(attrs["min-width"]) > 0
    assert int(attrs["tables"]) >= 5
    assert int(attrs["summary-rows"]) == 4 * 3      # 4 model/point pairs × (2 datasets + all)
    # and the page is not blank
    import cv2
    image = cv2.imread(str(shot))
    assert image is not None and image.std() > 10
