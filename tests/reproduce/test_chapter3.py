"""``loomgraph reproduce chapter3 --quick`` runs every chapter-3 section and writes its outputs."""

import csv

import pytest

from loomgraph import reproduce
from loomgraph.cli import main

SYNTHETIC = ["chapter3_01_on_off_responses", "chapter3_02_noise", "chapter3_03_gratings",
             "chapter3_04_panning", "chapter3_05_synthetic_comparison"]
FIGURES = {"fig3_7_on_off", "fig3_9_noise", "fig3_10_gratings", "fig3_11_panning",
           "fig3_12_synthetic"}
TABLES = {"fig3_7_on_off", "fig3_9_noise", "fig3_10_gratings", "fig3_11_panning", "table3_2",
          "table3_2_sequences"}


def test_sections_are_registered_in_thesis_order():
    sections = reproduce.chapters()["chapter3"]
    mine = [s for s in sections if s in SYNTHETIC + ["chapter3_06_crash_clips"]]
    assert mine == SYNTHETIC + ["chapter3_06_crash_clips"]


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    options = reproduce.Options(out_dir=out, quick=True)
    report = reproduce.reproduce("chapter3", options, only=SYNTHETIC, log=lambda *a: None)
    return out / "chapter3", report.read_text()


def test_quick_synthetic_sections_write_tables_and_figures(quick_report):
    folder, text = quick_report
    for name in FIGURES:
        assert (folder / f"{name}.png").read_bytes()[:4] == b"\x89PNG", name
    for name in TABLES:
        assert (folder / f"{name}.csv").exists(), name
    assert "Table 3.2" in text and "Fig. 3.9" in text and "Fig. 3.10" in text
    assert text.count("**Thesis") >= 4                  # the thesis' figure beside each one


def test_quick_table_3_2_has_tpm_without_false_alarms(quick_report):
    folder, _ = quick_report
    rows = {r["model"]: r for r in csv.DictReader((folder / "table3_2.csv").open())}
    assert float(rows["TPM"]["F_A"]) == 0.0
    assert float(rows["TPM"]["D_R"]) == 1.0
    assert set(rows) == {"TPM", "TCM1", "TCM2"}


def test_quick_crash_section_scores_clips(crash_dir, tmp_path, capsys):
    code = main(["reproduce", "chapter3", "--quick", "--only", "chapter3_06", "--out", str(tmp_path),
                 "--crash-dir", str(crash_dir)])
    assert code == 0
    rows = list(csv.DictReader((tmp_path / "chapter3" / "crash_clips.csv").open()))
    assert [r["model"] for r in rows] == ["TPM", "TCM1"]
    assert {"D_R", "F_A", "accuracy", "balanced accuracy"} <= set(rows[0])
    assert "report:" in capsys.readouterr().out
