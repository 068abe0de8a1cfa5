"""Shared fixtures: paths to the repository's graphs and the real crash clips."""

import os
import signal
from pathlib import Path

import pytest

# A test suite started in the background by a non-interactive shell (`pytest ... &`, nohup, some
# CI wrappers) inherits SIGINT ignored, and so would every `loomgraph` it starts: the tests that
# Ctrl-C a run would see it finish instead.  Catching SIGINT here (as a foreground run does)
# gives the children the default disposition back: a caught signal is reset at exec, an ignored
# one is not.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)

REPO = Path(__file__).resolve().parents[1]
GRAPHS = REPO / "graphs"
# beside the checkout, or where LOOMGRAPH_CRASH_DIR points (as for the command line)
CRASH = Path(os.environ.get("LOOMGRAPH_CRASH_DIR") or REPO.parent / "shared" / "data" / "crash")


@pytest.fixture
def crash_dir():
    if not CRASH.is_dir():
        pytest.skip("the crash clips (../shared/data/crash, or $LOOMGRAPH_CRASH_DIR) are not there")
    return CRASH


@pytest.fixture
def tpm_text():
    return (GRAPHS / "tpm.yaml").read_text()
