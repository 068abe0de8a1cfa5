"""Fuzzing graph and sweep files: every mutation of every graph in graphs/ and graphs/combos/
(through ``loomgraph validate``) and of every example sweep in examples/sweeps/ (through
``loomgraph sweep FILE --dry-run``) either loads or fails with exit status 2 and one clear
line — never a traceback.

The number of examples is bounded for CI; set LOOMGRAPH_FUZZ_EXAMPLES for a nightly-size run.
"""

import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from loomgraph.cli import main

from ..conftest import GRAPHS, REPO

NIGHTLY = os.environ.get("LOOMGRAPH_FUZZ_EXAMPLES")
EXAMPLES = int(NIGHTLY or "60")
GRAPH_FILES = sorted(GRAPHS.glob("*.yaml")) + sorted((GRAPHS / "combos").glob("*.yaml"))
SWEEP_FILES = sorted((REPO / "examples" / "sweeps").glob("*.yaml"))
JUNK = ["", "-1", "0", "1.5", "1e999", "nan", "inf", "-inf", "off", "yes", "~", "null", "[", "]",
        "{", "}", ":", "- x", "abc", "$nope", "$fps", "photoreceptor.p", "nmp", "'quoted'",
        "[1, 2]", "{a: 1}", "!!python/object:os.system", "&a", "*a", "\t", "ü", "1" * 400]

mutation = st.one_of(
    st.tuples(st.just("delete"), st.integers(0, 10_000)),
    st.tuples(st.just("duplicate"), st.integers(0, 10_000)),
    st.tuples(st.just("swap"), st.integers(0, 10_000), st.integers(0, 10_000)),
    st.tuples(st.just("value"), st.integers(0, 10_000), st.sampled_from(JUNK)),
    st.tuples(st.just("truncate"), st.floats(0, 1)),
    st.tuples(st.just("indent"), st.integers(0, 10_000), st.integers(-4, 4)),
)


def mutate(text: str, mutations) -> str:
    lines = text.splitlines()
    for m in mutations:
        if not lines:
            break
        kind = m[0]
        i = m[1] % len(lines) if kind != "truncate" else 0
        if kind == "delete":
            del lines[i]
        elif kind == "duplicate":
            lines.insert(i, lines[i])
        elif kind == "swap":
            j = m[2] % len(lines)
            lines[i], lines[j] = lines[j], lines[i]
        elif kind == "value":
            head, sep, _ = lines[i].partition(": ")
            lines[i] = f"{head}{sep or ': '}{m[2]}"
        elif kind == "truncate":
            cut = int(len("\n".join(lines)) * m[1])
            lines = "\n".join(lines)[:cut].splitlines()
        elif kind == "indent":
            lines[i] = (" " * max(0, m[2]) + lines[i]) if m[2] >= 0 else lines[i][-m[2]:]
    return "\n".join(lines) + "\n"


def _settings(examples):
    return settings(max_examples=examples, deadline=None, derandomize=NIGHTLY is None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])


def _assert_clean(code, err, target, several=False):
    """Exit 0, or 2 with one line per error: one error, or with ``several`` (`validate`
    reports every error of a file) several, each one line, then the count."""
    assert code in (0, 2), err
    if code == 2:
        lines = err.splitlines()
        assert "Traceback" not in err, err
        if several and len(lines) > 1:
            assert lines[-1] == f"{target}: {len(lines) - 1} errors", err
            lines = lines[:-1]
        assert len(lines) == 1 or several, err
        assert all(line.startswith("loomgraph: error:") for line in lines), err


@pytest.mark.parametrize("path", GRAPH_FILES,
                         ids=lambda p: p.stem if p.parent == GRAPHS else f"combos/{p.stem}")
def test_mutated_graph_files_load_or_fail_cleanly(path, tmp_path_factory, capfd):
    original = path.read_text()
    folder = tmp_path_factory.mktemp(path.stem)
    # the combos are generated from one template: a third of the budget each is plenty
    examples = EXAMPLES if path.parent == GRAPHS or NIGHTLY else max(10, EXAMPLES // 3)

    @_settings(examples)
    @given(st.lists(mutation, min_size=1, max_size=4))
    def check(mutations):
        target = folder / path.name
        target.write_text(mutate(original, mutations))
        capfd.readouterr()
        code = main(["validate", str(target)])
        _assert_clean(code, capfd.readouterr().err.strip(), target, several=True)

    check()


@pytest.mark.parametrize("path", SWEEP_FILES, ids=lambda p: p.stem)
def test_mutated_sweep_files_load_or_fail_cleanly(path, tmp_path_factory, capfd):
    original = path.read_text()
    folder = tmp_path_factory.mktemp(path.stem)
    out = folder / "out"

    @_settings(EXAMPLES)
    @given(st.lists(mutation, min_size=1, max_size=4))
    def check(mutations):
        # the example sweeps name graphs from graphs/ and no relative paths, so a copy works
        target = folder / path.name
        target.write_text(mutate(original, mutations))
        capfd.readouterr()
        code = main(["sweep", str(target), "--dry-run", "--out", str(out)])
        _assert_clean(code, capfd.readouterr().err.strip(), target)

    check()


RECURSIVE = "loomgraph: 1\nname: x\nparams: &a\n  k: *a\ninputs: {luminance: frame}\nnodes: {}\n"


def _laughs():
    lines = ["loomgraph: 1", "name: x", "a0: &a0 [" + ",".join(["lol"] * 9) + "]"]
    lines += [f"a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, 9)]
    return "\n".join(lines + ["inputs: {luminance: frame}", "nodes: {}"]) + "\n"


@pytest.mark.parametrize("text,fragment", [(RECURSIVE, "alias refers to a value that contains it"),
                                           (_laughs(), "expands to more than")],
                         ids=["recursive_alias", "billion_laughs"])
@pytest.mark.parametrize("command", ["validate", "sweep"])
def test_yaml_aliases_found_by_fuzzing(tmp_path, capfd, text, fragment, command):
    """Fuzzing found `&a` on a value holding `*a`: a RecursionError traceback."""
    path = tmp_path / "g.yaml"
    path.write_text(text.replace("loomgraph: 1", "sweep: 1") if command == "sweep" else text)
    capfd.readouterr()
    args = ["validate", str(path)] if command == "validate" else \
        ["sweep", str(path), "--dry-run", "--out", str(tmp_path / "o")]
    assert main(args) == 2
    err = capfd.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and fragment in err, err
