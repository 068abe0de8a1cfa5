"""The crash-clip labels and the scoring rule of ../shared/data/crash/README.md."""

from loomgraph.crash import Clip, Outcome, load_clips, score, summarize_outcomes


def test_scoring_rule():
    assert score(None, 100, collision=True) == "FN"
    assert score(49, 100, collision=True) == "premature"
    assert score(50, 100, collision=True) == "TP"
    assert score(None, 100, collision=False) == "TN"
    assert score(3, 100, collision=False) == "FP"


def test_summary_counts_premature_alarms_as_misses():
    clip = lambda n, c: Clip(n, None, c, "day")
    outcomes = [Outcome(clip("a", True), 100, 80), Outcome(clip("b", True), 100, 10),
                Outcome(clip("c", False), 100, None), Outcome(clip("d", False), 100, 5)]
    s = summarize_outcomes(outcomes)
    assert (s.tp, s.fn, s.fp, s.tn) == (1, 1, 1, 1)
    assert s.d_r == 0.5 and s.f_a == 0.5 and s.accuracy == 0.5 and s.balanced_accuracy == 0.5


def test_the_twelve_labelled_clips(crash_dir):
    clips = load_clips(crash_dir)
    assert len(clips) == 12
    assert sum(c.collision for c in clips) == 9
    assert {c.name for c in clips if c.light == "night"} == {"c01", "nc15"}
