"""Odd parameters: random ``--set NODE.PARAM=VALUE`` overrides (extreme numbers, NaN, inf, junk
strings, wrong types, unknown names) on the thesis graphs either run to a valid result.json or
fail with exit status 2 and one line.  LOOMGRAPH_FUZZ_EXAMPLES sets the nightly count.
"""

import json
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import loomgraph
from loomgraph.cli import main

from ..conftest import GRAPHS

NIGHTLY = os.environ.get("LOOMGRAPH_FUZZ_EXAMPLES")
EXAMPLES = int(NIGHTLY or "25")
VALUES = ["0", "-0", "1", "-1", "2", "0.5", "1e-300", "1e300", "-1e300", "1e308", "1e309",
          "nan", "inf", "-inf", "100000", "99999999999999999999", "true", "false", "off", "",
          "abc", "[1, 2]", "{a: 1}", "null", "sigmoid", "ring8", "sum", "$t_c", "$nope", "0x10",
          "1_000", "3.", ".5", "1e3"]
GRAPH_NAMES = ["tpm", "yue_rind_2006", "fu_2018", "dlmce", "dim_light_lgmd"]


def settable(graph):
    keys = [f"{n}.{p}" for n, node in graph.nodes.items() for p in node.layer.Params.model_fields]
    return keys + list(getattr(graph, "params", {}) or {}) + ["nope.x", "nmp.nope", "nmp"]


@pytest.mark.parametrize("name", GRAPH_NAMES)
def test_odd_overrides_run_or_fail_in_one_line(name, tmp_path_factory, capfd):
    graph = loomgraph.load(GRAPHS / f"{name}.yaml")
    keys = settable(graph)
    out = tmp_path_factory.mktemp(name)

    @settings(max_examples=EXAMPLES, deadline=None, derandomize=NIGHTLY is None,
              suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
    @given(st.lists(st.tuples(st.sampled_from(keys), st.sampled_from(VALUES)), min_size=1,
                    max_size=3))
    def check(overrides):
        args = ["run", name, "stimulus:looming:approach_frames=12,leading_frames=2", "--size",
                "24x32", "--quiet", "--no-plot", "--out", str(out)]
        for key, value in overrides:
            args += ["--set", f"{key}={value}"]
        (out / "result.json").unlink(missing_ok=True)
        capfd.readouterr()
        code = main(args)
        err = capfd.readouterr().err.strip()
        assert code in (0, 2), err
        if code == 2:
            lines = err.splitlines()
            assert len(lines) == 1 and lines[0].startswith("loomgraph: error:"), err
        else:
            json.loads((out / "result.json").read_text())     # strict JSON, no NaN

    check()


@pytest.mark.parametrize("name,override,code", [
    ("tpm", "denoise_on.delta_c=1e-300", 2),        # rounded to 0 in float32: divided by zero
    ("yue_rind_2006", "photoreceptor.mu=1e3", 0),   # e^{μ} overflowed while making the weights
])
def test_overrides_fuzzing_found(name, override, code, tmp_path, capfd):
    capfd.readouterr()
    assert main(["run", name, "stimulus:looming:approach_frames=12,leading_frames=2", "--size",
                 "24x32", "--quiet", "--no-plot", "--out", str(tmp_path), "--set",
                 override]) == code
    err = capfd.readouterr().err.strip()
    assert (err == "") if code == 0 else (len(err.splitlines()) == 1), err
