"""The Python package against the tool (CYLSTAB_BIN, bin/cylstab) and known
values: the same figures, the same tables, the same messages; errors,
threads, Ctrl-C, and no leak over 10^4 calls."""

import csv
import gc
import json
import math
import os
import signal
import subprocess
import sys
import threading

import numpy as np
import pytest

import cylstab

BIN = os.environ.get("CYLSTAB_BIN", "bin/cylstab")


def cli(*args):
    """The tool's exit code, standard output and standard error."""
    p = subprocess.run([BIN, *args], capture_output=True, text=True,
                       check=False)
    return p.returncode, p.stdout, p.stderr


def cli_json(*args):
    rc, out, err = cli(*args, "--json")
    assert rc == 0, err
    return json.loads(out)


def same_cell(text, value):
    """A CSV cell as the tool wrote it against the array's value: the same
    double (the tool writes the shortest text that reads back to it), or
    the same text."""
    if isinstance(value, str):
        return text == value
    v = float(text)
    return (math.isnan(v) and math.isnan(value)) or v == value


# ---- the figures of the tool ----

def test_hopf_points_should_be_the_tools():
    pts = cylstab.hopf((0.5, 3.5))
    # the two Hopf points of the default parameters (docs/model.md), to
    # the 10 digits quoted there; refined to 1e-10 by the scan
    assert [round(p["nu"], 10) for p in pts] == [1.4513396143, 2.8760564458]
    assert [p["criticality"] for p in pts] == ["supercritical"] * 2
    assert pts == cli_json("hopf", "--nu", "0.5:3.5")


@pytest.mark.parametrize("nu, want", [(1.0, "yaw-only"),
                                      (2.28, "constant-roll"),
                                      (2.6, "beating")])
def test_regime_should_be_the_papers_and_the_tools(nu, want):
    r = cylstab.regime(nu)
    assert r["regime"] == want
    assert r == cli_json("regime", "--nu", repr(nu))


def test_stability_equilibria_params_should_be_the_tools_json():
    assert cylstab.stability(2.28) == cli_json("stability", "--nu", "2.28")
    assert cylstab.equilibria(1.0) == cli_json("equilibria", "--nu", "1.0")
    s = {"delta": 120, "model": "large"}
    p = cylstab.params(set=s, nu=2.6)
    assert p == cli_json("params", "--set", "delta=120", "--set",
                         "model=large", "--nu", "2.6")
    assert p["parameters"]["model"]["model"] == "large"


def test_params_file_and_velocity_should_be_options(tmp_path):
    ini = tmp_path / "p.ini"
    ini.write_text("[damping]\nmu = 1.5\n")
    p = cylstab.params(params=str(ini))
    assert p["parameters"]["damping"]["mu"] == 1.5
    # velocity: the speed in m/s, converted as the tool does
    a = cylstab.stability(velocity=7.1)
    assert a == cli_json("stability", "--velocity", "7.1")


def test_map_should_be_the_tools_csv_read_back(tmp_path):
    path = tmp_path / "map.csv"
    rc, out, err = cli("map", "--nu", "2.5:2.6:0.02", "--sweep", "both",
                       "--out", str(path), "--json")
    assert rc == 0, err
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    table, summary = cylstab.map((2.5, 2.6, 0.02), sweep="both",
                                 summary=True)
    assert list(table.dtype.names) == rows[0]
    assert len(table) == len(rows) - 1 == 12
    for row, rec in zip(rows[1:], table):
        for text, name in zip(row, rows[0]):
            assert same_cell(text, rec[name].item()), (name, text, rec[name])
    want = json.loads(out)
    del want["file"]  # the CSV went to a temporary file
    assert summary == want
    assert table.dtype["valid"] == np.int64
    assert set(table["sweep"]) == {"up", "down"}


def test_simulate_should_have_the_csv_columns():
    t = cylstab.simulate(1.0, 5)
    assert t.dtype.names == ("tau", "theta", "dtheta", "gamma", "dgamma",
                             "beta", "dbeta", "t_s", "wx", "wy", "wz")
    # dt_out 0.1 by default: tau 0, 0.1, ..., 5 from the default start
    assert len(t) == 51
    assert t["tau"][-1] == 5
    assert t["beta"][0] == 0.01


def table_should_be_the_csv(table, path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    assert list(table.dtype.names) == rows[0]
    assert len(table) == len(rows) - 1
    for row, rec in zip(rows[1:], table):
        for text, name in zip(row, rows[0]):
            assert same_cell(text, rec[name].item()), (name, text, rec[name])


def without(d, *keys):
    return {k: v for k, v in d.items() if k not in keys}


def test_orbit_should_be_the_tools_json():
    assert cylstab.orbit(2.28) == cli_json("orbit", "--nu", "2.28")


def test_continue_branch_should_be_the_tools_csv_and_json(tmp_path):
    path = tmp_path / "c.csv"
    want = cli_json("continue", "--from", "hopf", "--nu0", "2.876", "--nu",
                    "2.8:2.9", "--out", str(path))
    table, summary = cylstab.continue_branch("hopf", nu0=2.876, nu=(2.8, 2.9),
                                             summary=True)
    table_should_be_the_csv(table, path)
    assert summary == without(want, "file")
    # the branch starts at the roll pair's Hopf point
    assert round(summary["hopf"]["nu"], 10) == 2.8760564458
    assert table.dtype["n_unstable"] == np.int64


def test_curve_should_be_the_tools_csv(tmp_path):
    path = tmp_path / "h.csv"
    want = cli_json("curve", "hopf", "--nu0", "2.87", "--par", "mu", "--range",
                    "1.5:2.5", "--out", str(path))
    table, summary = cylstab.curve("hopf", nu0=2.87, par="mu",
                                   range=(1.5, 2.5), summary=True)
    table_should_be_the_csv(table, path)
    assert summary == without(want, "file")


def test_spectrum_should_be_the_tools_csv(tmp_path):
    path = tmp_path / "s.csv"
    cli_json("spectrum", "--nu", "1:2:0.25", "--out", str(path))
    table_should_be_the_csv(cylstab.spectrum((1, 2, 0.25)), path)


TARGET = ("[free]\ndelta = 10:400\n[observed]\n"
          "edge.constant-roll.beating = 2.30\n")


def test_fit_should_be_the_tools_json(tmp_path):
    target = tmp_path / "t.ini"
    target.write_text(TARGET)
    got = cylstab.fit(str(target), max_evals=8, no_profiles=True)
    want = cli_json("fit", "--target", str(target), "--max-evals", "8",
                    "--no-profiles")
    # the same fit but for its wall time
    assert without(got, "seconds", "seconds_fit") == without(
        want, "seconds", "seconds_fit")
    assert got["evaluations"] == 8


def test_record_should_be_the_tools_json(tmp_path):
    rec = tmp_path / "r.txt"
    truth = cylstab.simulate(2.28, format="gy521", samples=3000, seed=1,
                             out=rec)
    assert truth["regime"] == "constant-roll"
    assert cylstab.record(rec, 2.28) == cli_json("record", str(rec), "--nu",
                                                 "2.28")


def test_velocity_and_lists_should_be_the_tools_options(tmp_path):
    # a range in m/s (each end and the step divided by sqrt(g l)), a
    # list of numbers as a,b,c
    path = tmp_path / "v.csv"
    cli_json("map", "--velocity", "8.0:8.4:0.2", "--out", str(path))
    table_should_be_the_csv(cylstab.map(velocity=(8.0, 8.4, 0.2)), path)
    assert cylstab.hopf(velocity=(2, 10)) == cli_json("hopf", "--velocity",
                                                      "2:10")
    path = tmp_path / "s.csv"
    cli_json("simulate", "--nu", "1", "--t-end", "2", "--y0",
             "0,0,0,0,0.02,0", "--out", str(path))
    t = cylstab.simulate(1, 2, y0=[0, 0, 0, 0, 0.02, 0])
    table_should_be_the_csv(t, path)
    assert t["beta"][0] == 0.02


def test_a_failed_run_should_leave_out_as_it_was(tmp_path):
    out = tmp_path / "m.csv"
    out.write_text("the previous file\n")
    with pytest.raises(cylstab.InputError):
        cylstab.map((2.5, 2.6, 0.02), sweep="sideways", out=out)
    timer = interrupt_soon()
    with pytest.raises(KeyboardInterrupt):
        cylstab.map((0.5, 3.5, 0.0005), out=out)
    timer.join()
    assert out.read_text() == "the previous file\n"
    assert os.listdir(tmp_path) == ["m.csv"]


# ---- errors ----

def test_bad_input_should_raise_input_error_with_the_tools_message(capfd):
    cases = [
        (lambda: cylstab.stability(0), ("stability", "--nu", "0")),
        (lambda: cylstab.map((2.5, 2.6)),
         ("map", "--nu", "2.5:2.6", "--out", "/dev/null")),
        (lambda: cylstab.params(set={"delta": "x"}),
         ("params", "--set", "delta=x")),
        (lambda: cylstab.params(params="/nonexistent.ini"),
         ("params", "--params", "/nonexistent.ini")),
        (lambda: cylstab.map((2.5, 2.6, 0.1), sweep="sideways"),
         ("map", "--nu", "2.5:2.6:0.1", "--sweep", "sideways", "--out",
          "/dev/null")),
    ]
    for call, args in cases:
        with pytest.raises(cylstab.InputError) as e:
            call()
        assert isinstance(e.value, ValueError)
        assert e.value.exit_code == 2
        rc, _, err = cli(*args)
        assert rc == 2
        assert err.splitlines()[0] == "cylstab: %s: %s" % (args[0],
                                                           e.value.message)
    # nothing printed, on either descriptor
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_solver_failure_should_raise_solver_error(capfd):
    with pytest.raises(cylstab.SolverError) as e:
        cylstab.orbit(1.0, set={"orbit_window": 1})
    assert isinstance(e.value, RuntimeError)
    assert e.value.exit_code == 1
    rc, _, err = cli("orbit", "--nu", "1", "--set", "orbit_window=1")
    assert rc == 1
    assert err.splitlines()[0] == "cylstab: orbit: " + e.value.message
    assert "no periodic recurrence" in str(e.value)
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_unknown_keyword_should_be_the_tools_unknown_option():
    with pytest.raises(cylstab.InputError) as e:
        cylstab.simulate(1.0, 5, bogus=1)
    assert "--bogus" in str(e.value)


# ---- threads ----

def test_map_threads_should_not_change_the_table():
    one = cylstab.map((2.5, 2.6, 0.02), sweep="both", threads=1)
    two = cylstab.map((2.5, 2.6, 0.02), sweep="both", threads=2)
    assert one.tobytes() == two.tobytes()


def test_python_threads_should_run_verbs_side_by_side():
    nus = [1.0, 1.5, 2.28, 2.6]
    want = [cylstab.stability(nu) for nu in nus]
    got = [None] * len(nus)

    def work(i):
        for _ in range(3):
            got[i] = cylstab.stability(nus[i])

    ts = [threading.Thread(target=work, args=(i,)) for i in range(len(nus))]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert got == want


def test_the_gil_should_be_released_during_a_computation(tmp_path):
    # the map's output exists as a temporary (NAME.tmp.XXXXXX) only inside
    # the one call into the library; this thread seeing it proves that it
    # ran Python code while that call computed
    out = tmp_path / "m.csv"
    seen = []
    w = threading.Thread(target=cylstab.map, args=((1.0, 2.0, 0.01),),
                         kwargs={"out": out})
    w.start()
    while w.is_alive() and not seen:
        seen = [n for n in os.listdir(tmp_path) if ".tmp." in n]
    w.join()
    assert seen
    assert out.exists()


# ---- Ctrl-C ----

def interrupt_soon():
    """SIGINT to this process once the call below has started (Python runs
    its handler on the main thread, which raises KeyboardInterrupt)."""
    t = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    t.start()
    return t


@pytest.mark.parametrize("par", [None, "Jy=0.03:0.1:0.001"])
def test_keyboard_interrupt_should_stop_a_long_map(tmp_path, par):
    # 6000 speeds (a minute or more): stopped before the next speed or row
    before = set(os.listdir(tmp_path))
    timer = interrupt_soon()
    with pytest.raises(KeyboardInterrupt) as e:
        cylstab.map((0.5, 3.5, 0.0005), par=par, threads=1)
    timer.join()
    # the library's own report of the stop, not Python's plain interrupt
    assert str(e.value).startswith("map: ")
    assert "stopped on request" in str(e.value) or "interrupted" in str(
        e.value)
    assert set(os.listdir(tmp_path)) == before
    # and the next call runs as usual
    assert cylstab.regime(1.0)["regime"] == "yaw-only"


def test_keyboard_interrupt_should_stop_a_long_fit(tmp_path):
    target = tmp_path / "t.ini"
    target.write_text(TARGET)
    timer = interrupt_soon()
    with pytest.raises(KeyboardInterrupt) as e:
        # 5000 evaluations, about 0.1 s each: stopped before the next one
        cylstab.fit(str(target), max_evals=5000, no_profiles=True)
    timer.join()
    assert str(e.value) == "fit: stopped on request"


def test_an_interrupted_grid_should_resume_to_the_same_table(tmp_path):
    out = tmp_path / "g.csv"
    # 9 rows of 301 speeds, about 1.5 s: the interrupt at 0.3 s lands
    # within the run on a quiet or a loaded machine (5 rows of 151 speeds
    # could end before it)
    grid = dict(nu=(1.5, 3.0, 0.005), par={"Jy": (0.04, 0.08, 0.005)})
    timer = interrupt_soon()
    with pytest.raises(KeyboardInterrupt):
        cylstab.map(**grid, out=out)
    timer.join()
    table, summary = cylstab.map(**grid, out=out, resume=True, summary=True)
    assert summary["resumed_rows"] + summary["computed_rows"] == 9
    assert summary["computed_rows"] > 0
    assert table.tobytes() == cylstab.map(**grid).tobytes()
    assert os.listdir(tmp_path) == ["g.csv"]


# ---- reference counts, memory ----

def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGESIZE") // 1024


def test_ten_thousand_calls_should_leak_nothing():
    s = {"delta": 120}
    n_ref = sys.getrefcount(s)

    def calls(n):
        for i in range(n):
            if i % 2:
                cylstab.params(set=s)
            else:
                with pytest.raises(cylstab.InputError):
                    cylstab.params(set={"delta": -1})

    calls(500)  # warm up: allocators, caches
    gc.collect()
    objects, rss = len(gc.get_objects()), rss_kib()
    w = threading.Thread(target=calls, args=(10000,))
    w.start()
    w.join()
    gc.collect()
    assert sys.getrefcount(s) == n_ref
    # a leak of one JSON result (~4 KiB) or one message per call would be
    # 40 MiB here; the allocator's own slack stays far below 2 MiB
    assert len(gc.get_objects()) - objects < 100
    assert rss_kib() - rss < 2048


# ---- the example ----

def test_section4_example_should_draw_its_figure(tmp_path):
    # examples/python/section4.py on a coarse grid (31 speeds, both sweeps,
    # both models): the PNG and the beating bands it reports
    png = tmp_path / "s4.png"
    here = os.path.dirname(os.path.abspath(__file__))
    script = os.path.join(here, "..", "..", "examples", "python", "section4.py")
    p = subprocess.run([sys.executable, script, "--step", "0.1", "--threads",
                        "1", "--out", str(png)], capture_output=True,
                       text=True, check=False)
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""
    lines = p.stdout.splitlines()
    assert lines[0].startswith("system (10): beating (up sweep) ")
    assert lines[1].startswith("large-angle model: beating (up sweep) ")
    assert lines[2] == "wrote " + str(png)
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
