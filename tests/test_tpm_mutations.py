"""Mutation check: each key parameter of graphs/tpm.yaml, changed, fails at least one TPM
behaviour check (tests/tpm_checks.py), so a wrong constant cannot pass the suite unseen.

The mutations are the ones issue 11 lists: W8 for RING8, n_p 3 → 1, λ 50 → 40,
T_c 10 → 0, the lateral-inhibition delay 1 → 2, T_s 0.7 → 0.6.  docs/fidelity.md gives the
table of which checks each one fails; W8, n_p and λ fail only the NMP-curve checks (the
thesis' alarm / no-alarm outcomes are robust to them).  Cost: about 10 s on 2 cores."""

import re

import pytest

import loomgraph

from .conftest import GRAPHS
from .tpm_checks import BEHAVIOUR

TPM = (GRAPHS / "tpm.yaml").read_text()


def _with_li_delay(delay: int):
    text, n = re.subn(r"(x: \{from: denoise_(?:on|off)\.d, delay: )1\}", rf"\g<1>{delay}}}", TPM)
    assert n == 2, "tpm.yaml's lateral-inhibition edges moved: update the mutation"
    return loomgraph.loads(text)


def _tpm():
    return loomgraph.loads(TPM)


MUTATIONS = {
    "W8 for RING8": lambda: _tpm().with_params({"lateral_on.weights": "w8",
                                                "lateral_off.weights": "w8"}),
    "n_p 3 -> 1": lambda: _tpm().with_params({"photoreceptor.n_p": 1}),
    "lambda 50 -> 40": lambda: _tpm().with_params({"lam": 40}),
    "T_c 10 -> 0": lambda: _tpm().with_params({"t_c": 0}),
    "LI delay 1 -> 2": lambda: _with_li_delay(2),
    "T_s 0.7 -> 0.6": lambda: _tpm().with_params({"spiking.threshold": 0.6}),
}


def failed_checks(graph):
    failed = []
    for name, check in BEHAVIOUR.items():
        try:
            check(graph)
        except AssertionError as exc:
            failed.append(f"{name} ({exc})")
    return failed


def test_tpm_itself_passes_every_check():
    assert failed_checks(_tpm()) == []


@pytest.mark.parametrize("mutation", MUTATIONS)
def test_every_mutation_fails_a_behaviour_check(mutation):
    graph = MUTATIONS[mutation]()
    assert failed_checks(graph), f"{mutation}: tpm.yaml mutated this way passes every check"


def test_the_mutations_change_the_graph():
    """Guards the mutation check itself: each mutant differs from tpm.yaml in its parameters
    or its edges."""
    base = _tpm()
    for name, make in MUTATIONS.items():
        mutant = make()
        params = any(mutant.nodes[n].params != base.nodes[n].params for n in base.nodes)
        assert params or name.startswith("LI delay"), name
