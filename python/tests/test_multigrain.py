"""`import multigrain` against the command it wraps and against bad input: the exact solutions
equal `multigrain analytic`'s CSV to the last digit, `check` is the same dict as `multigrain
check --json`, the readers give the fixture's particles (native and HDF5 alike), every wrong
argument is a ValueError naming it, and a long call releases the GIL."""
import csv
import io
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import multigrain

MG = os.environ["MULTIGRAIN"]
FIXTURES = os.environ["MULTIGRAIN_FIXTURES"]
DUMP = os.path.join(FIXTURES, "phantom", "dustywave_K1000_00001")


def cli_csv(*args):
    out = subprocess.run([MG, "analytic", *args], check=True, capture_output=True, text=True).stdout
    rows = list(csv.reader(io.StringIO(out)))
    return {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}


def test_dustywave_equals_the_command_to_the_last_digit():
    py = multigrain.analytic.dustywave(x=[0, 0.25], t=1, K=1000)
    cli = cli_csv("dustywave", "--x", "0,0.25", "--t", "1", "--K", "1000")
    assert set(py) == set(cli)
    for name in cli:
        np.testing.assert_array_equal(py[name], cli[name], err_msg=name)


def test_every_problem_at_its_defaults_equals_the_command():
    for p in multigrain.problems():
        if p["name"] == "settling":
            continue  # 15 orbits of the reference column: covered with a short time below
        fn = getattr(multigrain.analytic, p["name"].replace("-", "_"))
        py = fn()
        cli = cli_csv(p["name"])
        for name in cli:
            np.testing.assert_array_equal(py[name], cli[name], err_msg=f"{p['name']} {name}")
    py = multigrain.analytic.settling(x=[1, 2], t=0.5, nz=100)
    cli = cli_csv("settling", "--x", "1,2", "--t", "0.5", "--nz", "100")
    for name in cli:
        np.testing.assert_array_equal(py[name], cli[name], err_msg=name)


def test_lists_and_underscored_names_are_the_command_lines():
    py = multigrain.analytic.dustywave(x=np.linspace(0, 1, 5), t=0.5, K=[1, 10], rhod=(0.5, 0.5))
    cli = cli_csv("dustywave", "--x", "0:1:5", "--t", "0.5", "--K", "1,10", "--rhod", "0.5,0.5")
    for name in cli:
        np.testing.assert_array_equal(py[name], cli[name], err_msg=name)


@pytest.mark.parametrize("call, named", [
    (lambda: multigrain.analytic.dustywave(K=-1), "K"),
    (lambda: multigrain.analytic.dustywave(Kx=1), "Kx"),
    (lambda: multigrain.analytic.dustywave(x=[[0, 1]]), "x"),
    (lambda: multigrain.analytic.dustywave(t="soon"), "t"),
    (lambda: multigrain.analytic.dustywave(t=-1), "--t"),
    (lambda: multigrain.analytic.dustywave(K=True), "K"),
    (lambda: multigrain.analytic.dustywave(K=object()), "K"),
    (lambda: multigrain.check("dustywave", DUMP, K=-5), "K"),
    (lambda: multigrain.check("dustywave", DUMP, nosuch=1), "nosuch"),
    (lambda: multigrain.check("nosuch", DUMP), "nosuch"),
    (lambda: multigrain.read_snapshot(DUMP, format="nosuch"), "nosuch"),
])
def test_a_wrong_argument_is_a_value_error_naming_it(call, named):
    with pytest.raises(ValueError, match=named):
        call()


def test_an_unreadable_file_is_an_error_not_a_crash(tmp_path):
    with pytest.raises((RuntimeError, ValueError)):
        multigrain.read_snapshot(tmp_path / "missing")
    bad = tmp_path / "bad"
    bad.write_bytes(b"\x00" * 100)
    with pytest.raises((RuntimeError, ValueError)):
        multigrain.read_snapshot(bad, format="phantom")


def test_the_reader_gives_the_fixtures_particles_alike_from_native_and_hdf5():
    native = multigrain.read_snapshot(DUMP)
    h5 = multigrain.read_snapshot(DUMP + ".h5")
    assert native["format"] == "phantom" and h5["format"] == "phantom-h5"
    assert native["dim"] == 3 and len(native["dust_phases"]) == 1
    assert native["m"].size == 24 * 12 * 12
    for key in ("x0", "x1", "x2", "v0", "m", "h", "rho"):
        np.testing.assert_array_equal(native[key], h5[key], err_msg=key)
    assert set(native["units"]) == {"udist", "umass", "utime"}


def test_check_is_the_same_dict_as_the_commands_json():
    py = multigrain.check("dustywave", DUMP, K=1000)
    out = subprocess.run([MG, "check", "dustywave", DUMP, "--K", "1000"], check=True,
                         capture_output=True, text=True).stdout
    assert py == json.loads(out)["snapshots"][0]
    assert py["errors"]["v_g"]["L1"] < 1e-5  # a tenth of the amplitude (Phantom: 6.7e-6)


def test_the_study_registry_matches_the_commands_list():
    names = {s["name"] for s in multigrain.studies()}
    listed = subprocess.run([MG, "list"], check=True, capture_output=True, text=True).stdout
    for s in multigrain.studies("quick"):
        assert s["name"] in listed
        assert all(c["reason"] for c in s["checks"]), s["name"]
    assert "settling-1d" in names


def test_a_long_call_releases_the_gil():
    done = threading.Event()
    ticks = []

    def long_call():
        multigrain.analytic.settling(x=[1], t=3, nz=400)
        done.set()

    worker = threading.Thread(target=long_call)
    start = time.perf_counter()
    worker.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    elapsed = time.perf_counter() - start
    assert elapsed > 0.05, "the call was too short to tell"
    # With the GIL held for the whole call the loop could not tick while it ran.
    assert len(ticks) > 10, (len(ticks), elapsed)


def test_the_worked_example_reads_checks_and_plots_a_phantom_dump(tmp_path):
    example = os.path.join(os.path.dirname(__file__), "..", "examples", "check_phantom_dump.py")
    out = subprocess.run(["/usr/bin/python3", example, DUMP], cwd=tmp_path, check=True,
                         capture_output=True, text=True, env=os.environ).stdout
    assert "L1(v_g)" in out
    assert (tmp_path / "dustywave.png").stat().st_size > 1000
