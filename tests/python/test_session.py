# Errors with the CLI's messages, cancellation, the GIL released during device work, renders, goals and searches.
import json
import threading
import time

import numpy as np
import pytest

import vishist
from conftest import NEGHIP, NEGHIP_TF, cli_error, run_cli, shared


def test_devices_lists_the_session_device(neghip_session):
    descriptions = [d.description for d in vishist.devices()]
    assert descriptions and neghip_session.device.description in descriptions


def test_missing_file_has_the_cli_message(tmp_path):
    missing = str(tmp_path / "nope.nhdr")
    with pytest.raises(vishist.Error) as e:
        vishist.Session(missing)
    assert str(e.value) == cli_error("histogram", missing)
    assert missing in str(e.value)


def test_bad_tf_file_has_the_cli_message(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"opacity": [[0, 0], [0.5, 1.5], [1, 1]]}')
    with pytest.raises(vishist.Error) as e:
        vishist.transfer_function(str(bad))
    assert str(e.value) == cli_error("histogram", NEGHIP, "--tf", bad)


def test_bad_settings_have_the_cli_message(neghip_session):
    with pytest.raises(vishist.Error) as e:
        neghip_session.histogram(None, range=(5, 1))
    assert str(e.value) == cli_error("histogram", NEGHIP, "--range", 5, 1)
    with pytest.raises(vishist.Error, match="--bins must be in 1..65536, got 0"):
        neghip_session.histogram(None, bins=0)
    with pytest.raises(vishist.Error, match="unknown setting 'binz'"):
        neghip_session.histogram(None, binz=3)
    with pytest.raises(vishist.Error, match="alpha"):
        vishist.transfer_function({"opacity": [[0, 0], [1, 2]]})


def test_bad_arrays_are_rejected_clearly():
    with pytest.raises(vishist.Error, match=r"uint8, uint16, int16 or float32.*float64"):
        vishist.volume(np.zeros((4, 4, 4)))
    with pytest.raises(vishist.Error, match="3D"):
        vishist.volume(np.zeros((4, 4), dtype=np.uint8))
    with pytest.raises(vishist.Error, match="NaN"):
        vishist.volume(np.full((4, 4, 4), np.nan, dtype=np.float32))
    with pytest.raises(vishist.Error, match="dims must be positive"):
        vishist.volume(np.zeros((0, 4, 4), dtype=np.uint8))


def test_cancellation_stops_a_sweep(neghip_session):
    calls = []

    def stop_after_first_block(done, total):
        calls.append(done)
        return done < 8

    with pytest.raises(vishist.Cancelled, match="cancelled after 8 of 72 views"):
        neghip_session.histogram(NEGHIP_TF, views=72, progress=stop_after_first_block)
    assert calls == [8]
    assert issubclass(vishist.Cancelled, vishist.Error)

    def raising(done, total):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        neghip_session.histogram(NEGHIP_TF, views=72, progress=raising)
    # The session still works after a cancelled call.
    assert neghip_session.histogram(NEGHIP_TF, views=2).visibility.shape == (2, 32)


def test_cancellation_stops_a_search(neghip_session):
    seen = []
    with pytest.raises(vishist.Cancelled):
        neghip_session.optimize(NEGHIP_TF, interval=(0.5, 1.0), scale=2.0, population=8, excluded=2, generations=50,
                                ray_spacing=2, progress=lambda done, total: seen.append((done, total)) or done < 20)
    assert seen[-1][0] < seen[-1][1] == 1 + 8 * 50


def test_gil_is_released_during_device_work():
    session = vishist.Session(shared("engine/engine.nhdr"))
    ticks = [0]
    running = threading.Event()
    stop = threading.Event()

    def count():
        running.set()
        while not stop.is_set():
            ticks[0] += 1

    thread = threading.Thread(target=count)
    thread.start()
    running.wait()
    start_ticks = ticks[0]
    t0 = time.perf_counter()
    session.histogram(None, views=16, ray_spacing=2)
    elapsed = time.perf_counter() - t0
    during = ticks[0] - start_ticks
    stop.set()
    thread.join()
    # With the GIL held for the whole call the other thread would not run at all (it gets no switch interval
    # while the main thread is inside C++); released, it counts freely for the call's duration.
    assert elapsed > 0.05
    assert during > 10000, (during, elapsed)


def test_render_matches_the_cli_png(neghip_session, tmp_path):
    cli_png = tmp_path / "cli.png"
    run_cli("render", NEGHIP, "--tf", NEGHIP_TF, "--yaw", 30, "--pitch", 20, "--size", 96, 80, "-o", cli_png)
    image = neghip_session.render(NEGHIP_TF, view=(30, 20), size=(96, 80))
    assert image.shape == (80, 96, 4) and image.dtype == np.float32
    rgb, alpha = image[..., :3], image[..., 3]
    assert alpha[0, 0] == 0.0 and alpha.max() > 0.5 and alpha.max() <= 1.0
    # Over a black background the colour is the premultiplied emission: never above the opacity (colours <= 1).
    assert np.all(rgb <= alpha[..., None] + 1e-5)
    # The 8-bit RGB the CLI wrote: the same rounding of the same floats.
    mine = tmp_path / "mine.png"
    vishist.save_png(image, str(mine))
    assert mine.read_bytes() == cli_png.read_bytes()
    # An opaque TF over a white background: A = 1 wherever the rays meet the volume's non-zero voxels.
    white = neghip_session.render({"opacity": [[0, 1], [1, 1]]}, view=(0, 0), size=(32, 32), background=(1, 1, 1))
    assert white[16, 16, 3] == pytest.approx(1.0, abs=1e-6)


def test_goal_and_distance_closed_forms():
    current = np.array([1.0, 2.0, 3.0, 4.0])
    assert vishist.goal(current, (0.5, 1.0), scale=2.0).tolist() == [1.0, 2.0, 6.0, 8.0]
    assert vishist.goal(current, (0.0, 0.2), add=-5.0).tolist() == [0.0, 2.0, 3.0, 4.0]
    assert vishist.distance([1, 0, 0], [0, 0, 1], "emd") == 2.0
    assert vishist.distance([1, 2, 3], [3, 2, 1], "l1") == 4.0
    with pytest.raises(vishist.Error, match="exactly one of scale and add"):
        vishist.goal(current, (0, 1))
    with pytest.raises(vishist.Error):
        vishist.distance([1, 2], [1, 2, 3])


def test_search_equals_the_cli(neghip_session, tmp_path):
    report = tmp_path / "report.json"
    run_cli("optimize", NEGHIP, "--tf", NEGHIP_TF, "--method", "ga", "--interval", 0.5, 1.0, "--scale", 2,
            "--population", 8, "--excluded", 2, "--generations", 4, "--seed", 3, "--ray-spacing", 2, "--metric", "l1",
            "-o", tmp_path / "cli_tf.json", "--report", report)
    with open(report) as f:
        cli = json.load(f)
    result = neghip_session.optimize(NEGHIP_TF, interval=(0.5, 1.0), scale=2.0, population=8, excluded=2, generations=4,
                                     seed=3, ray_spacing=2, metric="l1")
    mine = json.loads(result.report_json)
    for key in ("start", "goal", "result", "evaluations", "generations"):
        assert mine[key] == cli[key], key
    assert result.result_histogram.tolist() == cli["result"]["histogram"]
    assert result.result_distance == cli["result"]["distance"]
    result.save_tf(str(tmp_path / "mine_tf.json"))
    with open(tmp_path / "mine_tf.json") as f, open(tmp_path / "cli_tf.json") as g:
        assert json.load(f)["table"] == json.load(g)["table"]
    heuristic = neghip_session.optimize(NEGHIP_TF, method="heuristic", interval=(0.5, 1.0), scale=2.0, ray_spacing=2)
    assert heuristic.rows_are == "slice" and heuristic.table.shape[1] == 256


def test_python_example_runs(tmp_path):
    import os
    import subprocess
    import sys
    from conftest import ROOT
    p = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "histogram_plot.py"), "--out", str(tmp_path)],
                       capture_output=True, text=True, env=dict(os.environ), timeout=600)
    assert p.returncode == 0, p.stderr
    for expect in ("TF 3 (peak 0.8)", "sweep (72, 32)", "render (128, 128, 4)", "search: L1 distance"):
        assert expect in p.stdout, p.stdout
