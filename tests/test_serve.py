"""`loomgraph serve` in a real browser (Playwright driving Debian's Chromium), and its server.

Every wait is for a condition on the page (generous timeouts: the machine is shared), never
a fixed sleep.  Where Chromium cannot start the browser tests fail, naming the reason.
Set LOOMGRAPH_SCREENSHOTS=DIR to save the page's screenshots into DIR (docs/img/serve/).
"""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from loomgraph import load
from loomgraph.cli import main
from loomgraph.edits import canonical
from loomgraph.model.errors import ParameterError
from loomgraph.io.inputs import open_input
from loomgraph.serve.cli import split_arguments
from loomgraph.serve.frames import Scale, decode, encode
from loomgraph.serve.server import BackgroundServer, open_session

CHROMIUM = os.environ.get("LOOMGRAPH_CHROMIUM", "/usr/bin/chromium")
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--no-first-run"]
WAIT = 60_000          # ms: a condition the page must reach (a loaded machine is slow)
SHOTS = os.environ.get("LOOMGRAPH_SCREENSHOTS")


# ---------------------------------------------------------------------------- fixtures

@pytest.fixture(scope="session")
def browser_type_launch_args():
    """pytest-playwright launches this Chromium (never a downloaded browser)."""
    if not Path(CHROMIUM).is_file():
        pytest.fail(f"no browser: {CHROMIUM} does not exist; install Debian's chromium "
                    "(apt-get install chromium) or set LOOMGRAPH_CHROMIUM")
    return {"executable_path": CHROMIUM, "args": FLAGS, "headless": True}


@pytest.fixture(scope="session")
def browser_context_args():
    return {"viewport": {"width": 1400, "height": 1000}}


@pytest.fixture
def serve(tmp_path):
    """Start a server on a free port: serve(["tpm"], "stimulus:looming") → its URL."""
    servers = []

    def start(graphs=("tpm",), source="stimulus:looming", host="127.0.0.1"):
        session = open_session([load(g) for g in graphs], source, out_dir=tmp_path / "variants")
        server = BackgroundServer(session, host=host, port=0)
        servers.append(server)
        return server

    yield start
    for server in servers:
        server.stop()
        assert not server.thread.is_alive()


def open_page(page, server):
    page.goto(server.url)
    page.wait_for_selector("#status[data-connected='1']", timeout=WAIT)
    page.wait_for_function("() => window.loomgraph.graphs.length > 0", timeout=WAIT)
    return page


def shot(page, name: str) -> None:
    if SHOTS:
        Path(SHOTS).mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(Path(SHOTS) / name), full_page=True)


def trace_at(page, record: str, t: int, graph: int = 0):
    return page.evaluate(
        "([r, t, g]) => { const s = window.loomgraph.traces[g] && window.loomgraph.traces[g][r];"
        " if (!s) return null; const i = s.t.indexOf(t); return i < 0 ? null : s.v[i]; }",
        [record, t, graph])


def wait_frames(page, n: int) -> None:
    """Wait until the run has processed ``n`` more frames.  Counted across passes: the
    stimulus loops (t back to 0 each pass), and on a loaded machine the page may first see
    the run near the end of a pass, past which ``t + n`` never comes."""
    start = page.evaluate("() => [window.loomgraph.state.pass || 0, window.loomgraph.state.t]")
    page.wait_for_function(
        "([p0, t0, n]) => { const s = window.loomgraph.state;"
        " return ((s.pass || 0) - p0) * s.n_frames + s.t - t0 >= n; }",
        arg=[*start, n], timeout=WAIT)


def pause_at(page, t: int) -> None:
    """Pause, then seek to frame ``t`` (the page's run then holds frames 0 … t-1)."""
    if page.evaluate("() => window.loomgraph.state.playing"):
        page.click("#play")
    page.wait_for_function("() => !window.loomgraph.state.playing", timeout=WAIT)
    page.locator("#seek").fill(str(t))
    page.wait_for_function(f"() => window.loomgraph.state.t === {t} && "
                           "!window.loomgraph.state.playing", timeout=WAIT)


# ---------------------------------------------------------------------------- the page

def test_the_page_draws_the_graph_and_its_outputs_live(serve, page):
    server = serve()
    open_page(page, server)
    graph = load("tpm")
    assert page.locator("g.node.kind-node").count() == len(graph.nodes)
    delays = [e for e in graph.edges if e.delay]
    assert page.locator("path.edge.delay").count() == len(delays) > 0
    assert page.locator("text.delay-label").first.text_content() == "z⁻¹"
    assert "photoreceptor" in page.locator("g.node[data-node='photoreceptor']").text_content()
    # the outputs are traced as they come, the input frame beside them
    wait_frames(page, 5)
    page.wait_for_function("() => Number(document.querySelector("
                           "\"canvas[data-output='nmp']\").dataset.points) > 3", timeout=WAIT)
    page.wait_for_function("() => Number(document.getElementById('input-canvas')"
                           ".dataset.frames) > 3", timeout=WAIT)
    assert page.locator("canvas[data-output='alarm']").count() == 1
    shot(page, "graph.png")


def test_clicking_a_node_shows_its_live_image(serve, page):
    open_page(page, serve())
    page.click("g.node[data-node='photoreceptor']")
    canvas = "document.getElementById('frame-0-probe:photoreceptor.p')"
    page.wait_for_function(f"() => {canvas} && Number({canvas}.dataset.frames) > 0", timeout=WAIT)
    seen = int(page.evaluate(f"() => Number({canvas}.dataset.t)"))
    # live: later frames replace it (the stimulus loops, so "later" is a new frame index or pass)
    page.wait_for_function(f"() => Number({canvas}.dataset.frames) > 5 && "
                           f"Number({canvas}.dataset.t) !== {seen}", timeout=WAIT)
    # at frame 24 the looming disk's edge changes the photoreceptor: the image is not one colour
    pause_at(page, 25)
    page.wait_for_function(f"() => Number({canvas}.dataset.t) === 24", timeout=WAIT)
    colours = page.evaluate(f"""() => {{
        const c = {canvas}; const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        const seen = new Set(); for (let i = 0; i < d.length; i += 4) seen.add(d[i] * 65536 +
        d[i + 1] * 256 + d[i + 2]); return seen.size; }}""")
    assert colours > 1
    labels = page.locator("[id='bar-0-probe:photoreceptor.p'] span")
    page.wait_for_function("() => document.getElementById('bar-0-probe:photoreceptor.p')"
                           ".children[2].textContent !== ''", timeout=WAIT)
    assert float(labels.nth(2).text_content()) > 0
    assert page.locator(".param[data-key='photoreceptor.alpha']").count() == 1
    shot(page, "node.png")


def test_moving_a_slider_changes_the_nmp_trace(serve, page):
    open_page(page, serve())
    pause_at(page, 25)
    before = trace_at(page, "out:nmp", 20)
    assert before is not None
    page.click("g.node[data-node='photoreceptor']")
    page.locator(".param[data-key='photoreceptor.alpha'] input[type=range]").fill("0.5")
    page.wait_for_function("() => window.loomgraph.graphs[0].overrides['photoreceptor.alpha']"
                           " !== undefined", timeout=WAIT)
    page.wait_for_function(
        f"() => {{ const s = window.loomgraph.traces[0]['out:nmp']; const i = s.t.indexOf(20);"
        f" return i >= 0 && s.v[i] !== {before!r}; }}", timeout=WAIT)
    expected = load("tpm").with_params({"photoreceptor.alpha": "0.5"}).run(
        open_input("stimulus:looming", (96, 128), 30.0)).outputs["nmp"]
    assert trace_at(page, "out:nmp", 20) == float(expected[20])
    assert "replayed from frame 0" in page.text_content("#message")


def test_side_by_side_shows_two_traces(serve, page):
    # a translating object: the competition rejects it, the sum does not (thesis Fig. 3.9)
    open_page(page, serve(("tpm", "tpm_no_competition"), "stimulus:translating"))
    assert page.locator("#legend span").all_text_contents() == ["tpm", "tpm_no_competition"]
    pause_at(page, 30)
    page.wait_for_function("() => document.querySelector(\"canvas[data-output='nmp']\")"
                           ".dataset.series === '2'", timeout=WAIT)
    a = page.evaluate("() => window.loomgraph.traces[0]['out:nmp'].v")
    b = page.evaluate("() => window.loomgraph.traces[1]['out:nmp'].v")
    assert len(a) == len(b) == 30
    assert a != b             # the ablation answers differently to the same input
    for i, name in enumerate(("tpm", "tpm_no_competition")):
        expected = load(name).run(open_input("stimulus:translating", (96, 128), 30.0))
        assert np.array_equal(np.array(a if i == 0 else b), expected.outputs["nmp"][:30])
    page.click("#tabs button:nth-child(2)")
    assert page.get_attribute("#graph-svg", "data-graph") == "tpm_no_competition"
    shot(page, "side_by_side.png")


def test_save_as_variant_reproduces_the_run_bit_for_bit(serve, page, capsys):
    server = serve()
    open_page(page, server)
    page.click("g.node[data-node='photoreceptor']")
    page.locator(".param[data-key='photoreceptor.alpha'] input.value").fill("0.1")
    page.locator(".param[data-key='photoreceptor.alpha'] input.value").press("Enter")
    page.wait_for_function("() => window.loomgraph.graphs[0].overrides['photoreceptor.alpha']"
                           " === '0.1'", timeout=WAIT)
    page.click("g.node[data-node='competition']")
    page.select_option(".param[data-key='competition.mode'] select", "sum")
    page.wait_for_function("() => window.loomgraph.graphs[0].overrides['competition.mode']"
                           " === 'sum'", timeout=WAIT)
    pause_at(page, 30)
    page.fill("#variant-name", "tpm_slower")
    page.click("#save")
    page.wait_for_selector("#saved:not([hidden])", timeout=WAIT)
    path = Path(page.get_attribute("#saved", "data-path"))
    assert path.name == "tpm_slower.yaml" and path.is_file()
    text = path.read_text()
    assert "base: tpm" in text and "edits:" in text
    variant = load(path)
    assert variant.name == "tpm_slower"
    assert canonical(variant) == canonical(load("tpm").with_params(
        {"photoreceptor.alpha": "0.1", "competition.mode": "sum"}))
    assert main(["show", str(path)]) == 0
    shown = capsys.readouterr().out
    assert "alpha: 0.1" in shown and "mode: sum" in shown
    # the page's run (frames 0 … 29) against the variant run as `loomgraph run` runs it
    with urllib.request.urlopen(server.url + "api/history/0.npz") as response:
        history = np.load(io.BytesIO(response.read()))
    assert int(history["t0"]) == 0
    result = variant.run(open_input("stimulus:looming", variant.size, variant.fps))
    for name, values in result.outputs.items():
        page_values = history[f"out__{name}"]
        assert len(page_values) == 30
        assert np.array_equal(page_values, values[:30].astype(np.float64)), name


def test_a_bad_value_shows_the_command_lines_error(serve, page, capsys):
    open_page(page, serve())
    assert main(["schedule", "tpm", "--set", "photoreceptor.alpha=-1"]) == 2
    expected = capsys.readouterr().err.strip()
    assert expected.startswith("loomgraph: error:") and "alpha" in expected
    page.click("g.node[data-node='photoreceptor']")
    box = page.locator(".param[data-key='photoreceptor.alpha'] input.value")
    box.fill("-1")
    box.press("Enter")
    error = page.locator(".param[data-key='photoreceptor.alpha'] .err")
    error.wait_for(state="visible", timeout=WAIT)
    page.wait_for_function("() => document.querySelector(\".param[data-key='photoreceptor.alpha']"
                           " .err\").textContent !== ''", timeout=WAIT)
    assert error.text_content() == expected
    assert page.text_content("#error") == expected
    # the run goes on with the old value
    assert page.evaluate("() => window.loomgraph.graphs[0].overrides") == {}


def test_a_reload_reconnects_and_other_tabs_do_not_stop_the_run(serve, page, context):
    server = serve()
    open_page(page, server)
    others = [open_page(context.new_page(), server) for _ in range(3)]
    for other in others:
        other.close()
    page.reload()
    page.wait_for_selector("#status[data-connected='1']", timeout=WAIT)
    updates = page.evaluate("() => window.loomgraph.updates")
    page.wait_for_function(f"() => window.loomgraph.updates > {updates} + 5", timeout=WAIT)
    page.wait_for_function("() => Number(document.getElementById('input-canvas').dataset.frames)"
                           " > 3", timeout=WAIT)


# ---------------------------------------------------------------------------- the server

def test_binding_beyond_loopback_needs_the_token(serve):
    server = serve(host="127.0.0.2")          # not in the loopback names: a token is required
    assert server.token and f"?token={server.token}" in server.url
    bare = server.url.split("?")[0]
    with pytest.raises(urllib.error.HTTPError) as refused:
        urllib.request.urlopen(bare)
    assert refused.value.code == 403
    with urllib.request.urlopen(server.url) as response:
        assert b"loomgraph serve" in response.read()
    with pytest.raises(urllib.error.HTTPError) as refused:
        urllib.request.urlopen(bare + "api/history/0.npz")
    assert refused.value.code == 403


@pytest.mark.parametrize("name", ["static/..%2Fapp.py", "static/%2e%2e%2fsession.py",
                                  "static/../../pyproject.toml", "static/other.js",
                                  "api/history/7.npz", "etc/passwd"])
def test_requests_for_other_files_are_refused(serve, name):
    server = serve()
    with pytest.raises(urllib.error.HTTPError) as refused:
        urllib.request.urlopen(server.url + name)
    assert refused.value.code == 404


def test_a_graph_that_raises_shows_the_error_and_the_run_lives_on(tmp_path):
    from loomgraph.serve.session import Session

    class Failing:
        name, fps, n_frames = "failing", 30.0, None

        def __iter__(self):
            yield np.zeros((96, 128), np.float32)
            raise RuntimeError("decoder fell over")

    events = []
    session = Session([load("tpm")], Failing(), out_dir=tmp_path,
                      publish=lambda msg, topic: events.append(msg))
    session.start()
    try:
        wait_until(lambda: session.error, "the error")
        assert "decoder fell over" in session.error and session.error.startswith("loomgraph: error:")
        assert any(isinstance(m, dict) and m.get("error") == session.error for m in events)
        assert session._thread.is_alive() and not session.playing
        session.command({"type": "play"})
        wait_until(lambda: session.passes >= 1 and session.t >= 1, "the next pass")
    finally:
        session.stop()
    assert not session._thread.is_alive()


def test_ctrl_c_stops_the_server_cleanly(tmp_path):
    proc = subprocess.Popen([sys.executable, "-m", "loomgraph", "serve", "tpm", "--port", "0",
                             "--out", str(tmp_path)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        lines = []
        for line in proc.stdout:
            lines.append(line)
            if "open http://127.0.0.1:" in line:
                break
        assert any("open http://127.0.0.1:" in line for line in lines), lines
        url = lines[-1].split("open ", 1)[1].split()[0]
        with urllib.request.urlopen(url) as response:
            assert response.status == 200
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=120)
        assert proc.returncode == 130             # as an interrupted `loomgraph run`
        assert out.strip().endswith("loomgraph serve: stopped")
        assert "Traceback" not in err, err
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_a_missing_extra_names_the_install(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "starlette", None)
    assert main(["serve", "tpm"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("loomgraph: error:") and "pip install 'loomgraph[serve]'" in err
    assert len(err.splitlines()) == 1


def test_graphs_then_an_optional_source():
    assert split_arguments([], None) == (["tpm"], None)
    assert split_arguments(["tpm"], None) == (["tpm"], None)
    assert split_arguments(["tpm", "tpm_no_competition"], None) == (["tpm", "tpm_no_competition"],
                                                                     None)
    assert split_arguments(["tpm", "stimulus:looming"], None) == (["tpm"], "stimulus:looming")
    assert split_arguments(["tpm", "clip.mp4"], None) == (["tpm"], "clip.mp4")
    assert split_arguments(["tpm", "tpm_g"], 0) == (["tpm", "tpm_g"], None)
    with pytest.raises(ParameterError, match="not both"):
        split_arguments(["tpm", "stimulus:looming"], 0)


def test_a_frame_travels_as_levels_on_its_scale():
    values = np.array([[-2.0, 0.0], [1.0, 2.0]], np.float32)
    scale = Scale()
    scale.update(values)
    head, levels = decode(encode({"graph": 0, "record": "probe:x.y", "t": 3}, values, scale))
    assert (head["lo"], head["hi"], head["signed"], head["t"]) == (-2.0, 2.0, True, 3)
    assert levels.tolist() == [[0, 127], [191, 255]]
    scale.update(values / 4)              # the scale only widens: frames compare by eye
    assert (scale.lo, scale.hi) == (-2.0, 2.0)
    assert json.loads(json.dumps(head)) == head


def test_graph_serve_shows_the_page_in_a_notebook_iframe(page, tmp_path):
    served = load("tpm").serve(others=[load("tpm_no_competition")], out_dir=tmp_path)
    try:
        cell = served._repr_html_()
        assert f'<iframe src="{served.url}"' in cell
        page.set_content(f"<html><body>{cell}</body></html>")
        inner = page.frame_locator("iframe")
        inner.locator("#status[data-connected='1']").wait_for(timeout=WAIT)
        inner.locator("#legend span").nth(1).wait_for(timeout=WAIT)
        assert inner.locator("#legend span").all_text_contents() == ["tpm",
                                                                      "tpm_no_competition"]
    finally:
        served.stop()
    assert not served.server.thread.is_alive()


def test_a_slow_page_gets_the_ticks_joined_and_only_the_newest_state():
    from loomgraph.serve.app import merge_events
    tick = lambda t0, n, p=0: {"type": "tick", "t0": t0, "n": n, "pass": p, "arrived": t0,
                               "graphs": [{"out:nmp": list(range(t0, t0 + n))}]}
    events = [tick(0, 2), {"type": "state", "t": 2}, tick(2, 1), {"type": "state", "t": 3},
              {"type": "history", "t0": 0}, tick(0, 1, p=1), {"type": "state", "t": 1}]
    merged = merge_events(events)
    assert [e["type"] for e in merged] == ["tick", "history", "tick", "state"]
    assert merged[0]["graphs"] == [{"out:nmp": [0, 1, 2]}] and merged[0]["n"] == 3
    assert merged[-1] == {"type": "state", "t": 1}
    assert events[0]["graphs"] == [{"out:nmp": [0, 1]}]     # shared with other pages: untouched


def wait_until(condition, what: str, limit: float = 120.0) -> None:
    """Poll ``condition`` (a generous limit guards against a hang, not a slow machine)."""
    import time
    deadline = time.monotonic() + limit
    while not condition():
        if time.monotonic() > deadline:
            pytest.fail(f"gave up waiting for {what}")
        time.sleep(0.02)


def test_a_live_source_restarts_on_a_change_and_cannot_seek(tmp_path):
    from loomgraph.io import live
    from loomgraph.serve.session import Session
    from loomgraph.stimuli import generate

    from .test_live import write_video
    video = write_video(tmp_path / "looming.mp4", generate(
        "looming", {"approach_frames": 30, "leading_frames": 5, "hold_frames": 5}, size=(96, 128)))
    events, replies = [], []
    session = Session([load("tpm")], live.open_capture(str(video)), live=True, out_dir=tmp_path,
                      publish=lambda msg, topic: events.append(msg))
    session.playing = False
    session.start()
    try:
        for _ in range(5):
            session.command({"type": "step"})
        wait_until(lambda: session.t == 5, "five frames")
        session.command({"type": "seek", "t": 0})
        wait_until(lambda: session.message == "a camera cannot seek", "the seek's refusal")
        assert session.t == 5
        session.command({"type": "set", "graph": 0, "key": "photoreceptor.alpha", "value": "0.1"},
                        replies.append)
        wait_until(lambda: replies, "the change's answer")
        assert replies == [{"type": "applied", "graph": 0, "key": "photoreceptor.alpha"}]
        assert session.t == 0 and "restarted at this camera frame" in session.message
        assert session.runs[0].graph.nodes["photoreceptor"].params.alpha == 0.1
        session.command({"type": "speed", "value": "fast"})
        session.command({"type": "play"})
        wait_until(lambda: session.message == "the camera stopped sending frames",
                   "the end of the video")
        assert not session.playing and session.passes == 0
        assert session.t == 40 - 5       # the frames after the change, from frame 0 again
    finally:
        session.stop()


def test_check_opens_everything_but_the_server_and_exits(capsys):
    assert main(["serve", "tpm", "tpm_no_competition", "stimulus:translating", "--check"]) == 0
    out = capsys.readouterr().out
    assert "would serve tpm, tpm_no_competition on stimulus:translating" in out


def test_check_still_refuses_a_bad_input(capsys):
    assert main(["serve", "tpm", "stimulus:no_such_stimulus", "--check"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("loomgraph: error:") and len(err.splitlines()) == 1
