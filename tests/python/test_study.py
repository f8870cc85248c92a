"""Monte Carlo studies on Dask (scripts/study.py): the same table whatever
the number of workers, nothing lost when a worker dies, failed flights
recorded, an interrupted study resumed without redoing its runs."""

import math
import os
import re
import signal
import sys
import threading
import time

import numpy as np
import pyarrow.parquet as pq
import pytest
from dask.distributed import Client, LocalCluster

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import study as st  # noqa: E402

# The draws of the short studies: those of studies/rotor_loss_dispersion.toml
# with the loss between 10 and 12 s of a 16 s flight.
SAMPLES = """
[samples.mass_scale]
kind = "scale"
parameters = ["{mass}"]
distribution = "uniform"
low = {mass_low}
high = 1.1
[samples.wind_speed]
kind = "wind_speed"
distribution = "uniform"
low = 0.0
high = 8.0
[samples.wind_direction]
kind = "wind_direction"
distribution = "uniform"
low = 0.0
high = 6.283185307179586
[samples.lost_rotor]
kind = "lost_rotor"
distribution = "choice"
values = [1, 2, 3, 4, 5, 6]
[samples.loss_time]
kind = "loss_time"
distribution = "uniform"
low = 10.0
high = 12.0
"""

# A short version of studies/rotor_loss_dispersion.toml.
SHORT = """
name = "short"
title = "Short rotor-loss study"
scenario = "rotor_loss"
airframe = "typhoon_h480"
runs = {runs}
seed = 11
batch = {batch}
stop_time = 16.0
communication_step = 0.01
""" + SAMPLES

# The same draws for the coupled system in turbulence (its own 1 ms step),
# the plant's mass drawn, and the turbulence's seed.
SHORT_SYSTEM = """
name = "short_system"
title = "Short closed-loop rotor-loss study"
system = "closed_loop_windy"
runs = {runs}
seed = 11
batch = {batch}
stop_time = 16.0
[samples.turbulence_seed]
kind = "parameter"
parameter = "wind.seed"
distribution = "integer"
low = 0
high = 1000
""" + SAMPLES
STUDIES = [pytest.param(False, id="scenario"), pytest.param(True, id="system")]


def short_study(tmp_path, runs=12, batch=3, mass_low=0.9, system=False):
    """The short scenario study, or with `system` the short system study."""
    path = tmp_path / "short.toml"
    template, mass = (SHORT_SYSTEM, "plant.mass") if system else (SHORT, "mass")
    path.write_text(template.format(runs=runs, batch=batch, mass_low=mass_low, mass=mass))
    return path


def test_each_flight_draws_from_its_own_seed(tmp_path):
    study = st.load_study(short_study(tmp_path))
    assert st.draw(study, 5) == st.draw(study, 5)
    assert st.draw(study, 5) != st.draw(study, 6)


@pytest.mark.parametrize("system", STUDIES)
def test_the_table_does_not_depend_on_the_number_of_workers(tmp_path, fmu_path, system):
    path = short_study(tmp_path, system=system)
    one, _ = st.run_study(path, fmu_path, out=tmp_path / "one", workers=1)
    two, timing = st.run_study(path, fmu_path, out=tmp_path / "two", workers=2)
    assert timing["workers"] == 2
    assert one.equals(two)
    assert one.column("run").to_pylist() == list(range(12))
    assert set(one.column("status").to_pylist()) == {"ok"}
    for name in ["histograms.png", "metrics_vs_samples.png", "success_rate.png", "results.parquet"]:
        assert (tmp_path / "two" / name).stat().st_size > 1000, name


def test_a_worker_killed_mid_study_loses_no_run(tmp_path, fmu_path):
    """A process-based cluster of two workers; once the first batch is in,
    one worker's process is killed: Dask runs its batches elsewhere, and the
    table holds every run exactly once, the same as an undisturbed study."""
    path = short_study(tmp_path, runs=16, batch=2)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True) as cluster:
        with Client(cluster) as client:
            pids = list(client.run(os.getpid).values())
        parts = tmp_path / "killed" / "parts"

        def kill_after_first_batch():
            while not (parts.exists() and any(parts.glob("*.parquet"))):
                time.sleep(0.05)
            os.kill(pids[0], signal.SIGKILL)

        killer = threading.Thread(target=kill_after_first_batch)
        killer.start()
        table, _ = st.run_study(path, fmu_path, out=tmp_path / "killed", cluster=cluster)
        killer.join()
    runs = table.column("run").to_pylist()
    assert sorted(runs) == list(range(16)) and len(set(runs)) == 16
    calm, _ = st.run_study(path, fmu_path, out=tmp_path / "calm", workers=1)
    assert table.equals(calm)


@pytest.mark.parametrize("system", STUDIES)
def test_a_failing_flight_is_a_row_not_a_failed_study(tmp_path, fmu_path, system):
    """Masses drawn down to -0.5 of nominal: the FMU refuses a negative mass;
    those flights are recorded as failed with the FMU's reason (in a system,
    named with its component), and the flights after them on the same
    instances fly."""
    path = short_study(tmp_path, runs=8, batch=8, mass_low=-0.5, system=system)
    table, _ = st.run_study(path, fmu_path, out=tmp_path / "failing", workers=1)
    rows = table.to_pylist()
    assert len(rows) == 8
    failed = [r for r in rows if r["status"] == "failed"]
    assert failed and len(failed) < 8
    for r in failed:
        assert r["mass_scale"] <= 0.0
        assert "mass" in r["message"] and not r["success"]
        assert r["message"].startswith("plant: fmi2") == system, r["message"]
    assert all(r["mass_scale"] > 0.0 for r in rows if r["status"] == "ok")
    assert any(a["status"] == "failed" and b["status"] == "ok" for a, b in zip(rows, rows[1:]))


def test_an_interrupted_study_resumes_without_redoing_its_runs(tmp_path, fmu_path):
    path = short_study(tmp_path, runs=12, batch=3)
    out = tmp_path / "resumed"
    partial, first = st.run_study(path, fmu_path, out=out, workers=1, max_batches=2)
    assert partial is None and first["flights"] == 6
    written = {p.name: p.stat().st_mtime_ns for p in (out / "parts").glob("*.parquet")}
    table, second = st.run_study(path, fmu_path, out=out, workers=1)
    assert second["flights"] == 6, "only the batches not yet written run again"
    assert {p.name: p.stat().st_mtime_ns for p in (out / "parts").glob("*.parquet") if p.name in written} == written
    fresh, _ = st.run_study(path, fmu_path, out=tmp_path / "fresh", workers=1)
    assert table.equals(fresh)
    assert pq.read_table(out / "results.parquet").equals(table)


def test_the_shipped_study_loads_and_draws():
    study = st.load_study(ROOT / "studies" / "rotor_loss_dispersion.toml")
    values = [st.draw(study, i) for i in range(200)]
    assert study.airframe == "typhoon_h480" and study.runs >= 1000
    assert {v["lost_rotor"] for v in values} == {1, 2, 3, 4, 5, 6}
    assert all(10.0 <= v["loss_time"] <= 20.0 and 0.0 <= v["wind_speed"] <= 8.0 for v in values)
    assert 0.9 <= min(v["mass_scale"] for v in values) and max(v["mass_scale"] for v in values) <= 1.1
    assert np.isclose(np.mean([v["wind_speed"] for v in values]), 4.0, atol=0.6)


def test_the_shipped_system_study_draws_what_it_says(tmp_path):
    """studies/closed_loop_dispersion.toml: the plant's mass is scaled from
    the SSD's binding while the controller keeps the nominal one, the wind's
    mean, turbulence level and seed are set, and the plant and the controller
    lose the same rotor at the same time."""
    study = st.load_study(ROOT / "studies" / "closed_loop_dispersion.toml")
    system = st._system(study.system)
    nominal = {c: u.bindings for c, u in system.components.items()}
    assert study.step == 0.001 and study.stop_time == 30.0 and study.runs >= 1000
    for i in range(50):
        values = st.draw(study, i)
        parameters, events, event_time, target = st.system_plan(study, values, system)
        assert parameters["plant"]["mass"] == nominal["plant"]["mass"] * values["plant_mass_scale"]
        assert parameters["controller"]["mass"] == nominal["controller"]["mass"]
        assert parameters["controller"]["Kd_pitch"] == nominal["controller"]["Kd_pitch"] * values["attitude_gain_scale"]
        assert parameters["wind"]["mean_wind_speed"] == values["wind_speed"]
        assert parameters["wind"]["seed"] == values["turbulence_seed"]
        assert parameters["wind"]["turbulence_w20"] in (7.7, 15.4, 23.2)
        health = f"rotor_health[{values['lost_rotor']}]"
        assert sorted(events) == [(values["loss_time"], "controller", health, 0.0),
                                  (values["loss_time"], "plant", health, 0.0)]
        assert event_time == values["loss_time"] and target == (10.0, 5.0, 5.0)


def test_the_sensor_study_drops_the_gps_for_its_duration():
    """studies/sensors_outage.toml: the plant's gps_available drops to 0 at
    the drawn time and returns to 1 ten seconds later; the metrics count
    from the drop; the sensor seed and the wind are the drawn ones."""
    study = st.load_study(ROOT / "studies" / "sensors_outage.toml")
    system = st._system(study.system)
    assert set(system.components) == {"plant", "estimator", "controller", "wind"}
    for i in range(20):
        values = st.draw(study, i)
        parameters, events, event_time, target = st.system_plan(study, values, system)
        start = values["outage_time"]
        assert 10.0 <= start <= 18.0
        assert sorted(events) == [(start, "plant", "gps_available", 0.0),
                                  (start + 10.0, "plant", "gps_available", 1.0)]
        assert event_time == start and target == (10.0, 5.0, 5.0)
        assert parameters["plant"]["seed"] == values["sensor_seed"]
        assert parameters["wind"]["mean_wind_speed"] == values["wind_speed"]


def test_an_outage_in_a_scenario_study_is_refused(tmp_path):
    path = tmp_path / "outage.toml"
    path.write_text('name = "outage"\ntitle = "An outage"\nscenario = "section_4_2"\nruns = 1\nseed = 0\n'
                    'stop_time = 30.0\ncommunication_step = 0.01\n'
                    '[samples.outage_time]\nkind = "outage_time"\ndistribution = "uniform"\nlow = 10.0\nhigh = 11.0\n')
    study = st.load_study(path)
    with pytest.raises(ValueError, match="GPS outage needs a system study"):
        st.flight_plan(study, st.draw(study, 0), {})


@pytest.mark.parametrize("master", ["fmpy", "libcosim"])
def test_a_system_flight_with_nothing_drawn_is_the_masters_run(tmp_path, master):
    """closed_loop_windy.ssp (drag, a mean wind, turbulence), nothing drawn:
    the study's Jacobi loop gives the run of scripts/closed_loop.py's master,
    on the first flight of its instances and after a reset; the positions at
    20 s within 1e-12 m (measured: identical to the last bit, in every
    recorded output at every step)."""
    import closed_loop
    path = tmp_path / "nothing.toml"
    path.write_text('name = "nothing"\ntitle = "Nothing drawn"\nsystem = "closed_loop_windy"\nruns = 1\nseed = 0\n'
                    'stop_time = 20.0\n')
    study = st.load_study(path)
    flights = [st.simulate_system(study, {}) for _ in range(2)]
    reference = closed_loop.run(master, study.system)
    i = int(np.argmin(np.abs(reference["time"] - 20.0)))
    assert abs(reference["time"][i] - 20.0) < 1e-9
    for times, out, *_ in flights:
        assert times[-1] == 20.0
        for j, name in enumerate(["x", "y", "z"]):
            assert abs(out[-1, j] - reference[name][i]) <= 1e-12, name


def test_a_study_resumed_with_more_runs_flies_its_short_last_batch_again(tmp_path, fmu_path):
    """5 runs in batches of 3 end with a batch of two; the same study run
    again with 6 flies that batch again, whole, and keeps the first."""
    path = short_study(tmp_path, runs=12, batch=3)
    out = tmp_path / "grown"
    st.run_study(path, fmu_path, out=out, workers=1, runs=5)
    table, timing = st.run_study(path, fmu_path, out=out, workers=1, runs=6)
    assert table.column("run").to_pylist() == list(range(6))
    assert timing["flights"] == 3


# The section 4.2 task with nothing lost: the approach from the origin to
# (10, 5, 5) m, the paper's airframe, 10 s (measured: within 0.5 m from
# 6.2 s on, 0.095 m at 10 s, getting closer all the way).
APPROACH = """
name = "approach"
title = "Section 4.2 approach, no loss"
scenario = "section_4_2"
runs = 2
seed = 5
batch = 2
stop_time = 10.0
communication_step = 0.01
[samples.mass_scale]
kind = "scale"
parameters = ["mass"]
distribution = "uniform"
low = 0.99
high = 1.01
[metrics]
"""


def approach_study(tmp_path, metrics=""):
    path = tmp_path / "approach.toml"
    path.write_text(APPROACH + metrics)
    return path


@pytest.fixture(scope="module")
def approach_flight(tmp_path_factory, fmu_path):
    """One flight of the approach study, its recorded outputs as `metrics` takes them."""
    study = st.load_study(approach_study(tmp_path_factory.mktemp("approach")))
    times, out, event_time, target, _ = st.simulate_scenario(study, fmu_path, st.draw(study, 0))
    return times, {n: out[:, i] for i, n in enumerate(st.RECORDED)}, event_time, target


def approach_metrics(tmp_path, flight, metrics):
    return st.metrics(st.load_study(approach_study(tmp_path, metrics)), *flight)


def test_an_approach_without_an_event_succeeds_once_it_arrives_and_stays(tmp_path, fmu_path):
    """No event: by default the error counts from the first arrival within
    `radius` (0.5 m, reached at about 6.2 s), not from t = 0, where the
    set point is 11 m away; every flight is held. The error after the
    (absent) event still spans the whole flight, as before. The rows as a
    Dask task makes them (`fly`), without a cluster: the tests above run
    the same rows through Dask."""
    study = st.load_study(approach_study(tmp_path, "radius = 0.5\n"))
    rows = [st.fly(study, fmu_path, i)[0] for i in range(study.runs)]
    assert [r["status"] for r in rows] == ["ok", "ok"], rows
    for r in rows:
        assert r["success"], r
        assert 5.0 < r["error_counted_from"] < 8.0 and r["max_counted_error"] <= 0.5
        assert r["max_error_after_event"] > 10.0 and r["final_position_error"] < 0.2


def test_a_radius_below_the_achievable_error_fails_the_approach(tmp_path, approach_flight):
    """0.05 m: never reached within the 10 s (0.095 m at the end), so the
    flight never arrives and is not held."""
    m = approach_metrics(tmp_path, approach_flight, "radius = 0.05\n")
    assert m["error_counted_from"] == math.inf and m["max_counted_error"] == math.inf
    assert not m["success"] and not m["crashed"]


def test_the_error_may_count_from_a_time_or_from_the_event(tmp_path, approach_flight):
    """A time: from 8 s the flight stays within 0.5 m (0.23 m at 8 s), from
    2 s it is still metres away; "event" without an event is the whole
    flight, which no approach holds."""
    late = approach_metrics(tmp_path, approach_flight, "radius = 0.5\nerror_from = 8.0\n")
    assert late["success"] and late["error_counted_from"] == 8.0 and late["max_counted_error"] < 0.3
    early = approach_metrics(tmp_path, approach_flight, "radius = 0.5\nerror_from = 2\n")
    assert not early["success"] and early["max_counted_error"] > 5.0
    whole = approach_metrics(tmp_path, approach_flight, 'radius = 0.5\nerror_from = "event"\n')
    assert not whole["success"] and whole["error_counted_from"] == 0.0


def test_a_flight_with_an_event_counts_from_it_by_default():
    """A rotor-loss study keeps counting from the loss: a synthetic flight
    that arrives at 5 s, strays 2 m at 10 s and loses its rotor at 12 s is
    held within 1 m by default (and with "event"), not with "arrival"."""
    t = np.arange(1, 2001) * 0.01
    offset = np.where(t < 5.0, 10.0, 0.0) + np.where(np.abs(t - 10.0) < 0.1, 2.0, 0.0)
    r = {"x": 10.0 + offset, "y": np.full_like(t, 5.0), "z": np.full_like(t, 5.0),
         **{n: np.zeros_like(t) for n in ("roll", "pitch", "yaw")}}
    study = st.load_study(ROOT / "studies" / "rotor_loss_dispersion.toml")
    assert study.error_from is None
    for error_from, held in [(None, True), ("event", True), ("arrival", False)]:
        study.error_from = error_from
        m = st.metrics(study, t, r, 12.0, (10.0, 5.0, 5.0))
        assert m["success"] == held, error_from
        assert m["error_counted_from"] == (5.0 if error_from == "arrival" else 12.0)


@pytest.mark.parametrize("line, message", [
    ('error_from = "arrivel"', "error_from = 'arrivel'"),
    ("error_from = -1.0", "error_from = -1.0"),
    ("error_from = 10.0", "before stop_time (10 s)"),
    ("error_from = true", "error_from = True"),
    ("error_from = nan", "error_from = nan"),
    ("error_form = 8.0", "unknown key 'error_form'"),
    ("radius = 0.0", "radius = 0.0"),
])
def test_a_bad_metrics_key_is_refused_when_the_study_is_read(tmp_path, line, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        st.load_study(approach_study(tmp_path, line + "\n"))


# The scenario studies the two loops fly: the shipped one (a drawn loss between
# steps, a drawn wind), the scenario's own loss at 15 s (an event on a step),
# and the approach (no event after t = 0).
OWN_LOSS = """
name = "own_loss"
title = "The scenario's own rotor loss"
scenario = "rotor_loss"
airframe = "typhoon_h480"
runs = 3
seed = 3
stop_time = 20.0
communication_step = 0.01
[samples.mass_scale]
kind = "scale"
parameters = ["mass"]
distribution = "uniform"
low = 0.9
high = 1.1
"""


def loop_study(tmp_path, name):
    if name == "rotor_loss_dispersion":
        return ROOT / "studies" / "rotor_loss_dispersion.toml"
    if name == "approach":
        return approach_study(tmp_path)
    path = tmp_path / "own_loss.toml"
    path.write_text(OWN_LOSS)
    return path


def same_row(a, b):
    """Equal rows, a NaN equal to a NaN (the metrics of a failed flight)."""
    nan = {k for k, v in a.items() if isinstance(v, float) and math.isnan(v)}
    return a.keys() == b.keys() and nan == {k for k, v in b.items() if isinstance(v, float) and math.isnan(v)} \
        and all(a[k] == b[k] for k in a if k not in nan)


@pytest.mark.parametrize("name", ["rotor_loss_dispersion", "own_loss", "approach"])
def test_the_ctypes_loop_flies_the_fmpy_loops_flights_bit_for_bit(tmp_path, fmu_path, name):
    """Several flights of each study, flown by the fmpy loop and by the ctypes
    loop in turn on the same instance: the same times and outputs to the
    last bit, the same event time and set point, the same rows; an array the
    ctypes loop returned stays as it was when the next flight reuses its
    preallocated one."""
    study = st.load_study(loop_study(tmp_path, name))
    kept = []
    for i in range(min(study.runs, 4)):
        values = st.draw(study, i)
        reference = st.simulate_scenario(study, fmu_path, values, loop="fmpy")
        flown = st.simulate_scenario(study, fmu_path, values, loop="ctypes")
        for a, b in zip(reference[:2], flown[:2]):
            assert a.shape == b.shape and a.dtype == b.dtype == np.float64
            assert np.array_equal(a, b) and a.tobytes() == b.tobytes(), (name, i)
        assert reference[2:4] == flown[2:4]
        assert np.all(np.isfinite(flown[1])) and flown[0][-1] == study.stop_time
        kept.append((reference[1], flown[1]))
        row, _ = st.fly(study, fmu_path, i, loop="ctypes")
        assert row["status"] == "ok", row
        assert same_row(row, st.fly(study, fmu_path, i, loop="fmpy")[0])
    assert all(a.tobytes() == b.tobytes() for a, b in kept)


def test_the_ctypes_loop_sets_each_event_at_the_step_the_fmpy_loop_does():
    """`event_steps` against the fmpy loop's own test (an event is set at the
    first step t = k h with its time <= t + 1e-9): times on a step, a hair
    before and after one, between steps, at 0, after the last step."""
    steps, h = 4500, 0.01
    times = sorted([0.0, 0.0, 1e-10, 0.005, 10.0, 10.0 - 1e-10, 10.0 + 1e-10, 10.0 + 2e-9, 12.345678, 15.0, 15.0,
                    33.333333333, 44.99, 44.99 + 1e-8, 45.0, 50.0])
    events = [{"time": t, "rotor_health[1]": float(i)} for i, t in enumerate(times)]
    expected, pending = [], list(events)
    for k in range(steps):
        while pending and pending[0]["time"] <= k * h + 1e-9:
            expected.append((k, pending.pop(0)))
    assert st.event_steps(events, steps, h) == expected
    assert [k for k, _ in expected][:3] == [0, 0, 0] and len(expected) == len(times) - 3


def test_the_two_loops_write_the_same_table(tmp_path, fmu_path):
    """The short study through Dask with the fmpy loop and with the default
    (ctypes) loop: the same table."""
    path = short_study(tmp_path, runs=6, batch=3)
    reference, _ = st.run_study(path, fmu_path, out=tmp_path / "fmpy", workers=1, loop="fmpy")
    table, _ = st.run_study(path, fmu_path, out=tmp_path / "ctypes", workers=1)
    assert set(table.column("status").to_pylist()) == {"ok"}
    assert table.equals(reference)
    with pytest.raises(ValueError, match="loop 'numpy'"):
        st.run_study(path, fmu_path, out=tmp_path / "none", loop="numpy")


@pytest.mark.parametrize("loop", st.LOOPS)
def test_an_fmu_error_during_the_steps_is_a_failed_row_with_its_message(tmp_path, fmu_path, loop):
    """A flight of 16.006 s at 10 ms steps: its 1601st fmi2DoStep would pass
    the stop time, which the FMU refuses with an error. In either loop the
    flight is a failed row with the FMU's message and fmpy's exception, the
    same row; the next flight on the instance flies, as the fmpy loop flies it."""
    path = short_study(tmp_path, runs=2, batch=2)
    path.write_text(path.read_text().replace("stop_time = 16.0", "stop_time = 16.006"))
    study = st.load_study(path)
    row, _ = st.fly(study, fmu_path, 0, loop)
    assert row["status"] == "failed" and not row["success"] and math.isnan(row["final_position_error"])
    assert row["message"] == ("fmi2DoStep: step to 16.01 would pass stopTime = 16.006; "
                              "FMICallException: fmi2DoStep failed with status 3 (error)."), row["message"]
    assert same_row(row, st.fly(study, fmu_path, 0, "fmpy" if loop == "ctypes" else "ctypes")[0])
    good = st.load_study(short_study(tmp_path, runs=2, batch=2))
    after, _ = st.fly(good, fmu_path, 1, loop)
    assert after["status"] == "ok" and after == st.fly(good, fmu_path, 1, "fmpy")[0]


def test_the_throughput_bench_closes_its_clusters_quietly(fmu_path):
    """benches/study_throughput.py starts and closes two one-worker (the fmpy
    and the ctypes loop) and a two-worker LocalCluster: its output holds its
    figures, the two loops' tables equal, and nothing else,
    no Dask traceback (a CommClosedError was once printed at the close of the
    one-worker cluster: the client is closed before the cluster)."""
    import subprocess
    done = subprocess.run([sys.executable, str(ROOT / "benches" / "study_throughput.py"), str(fmu_path), "4"],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    noise = [line for line in (done.stdout + done.stderr).splitlines()
             if re.search(r"traceback|error|warning", line, re.I)]
    assert noise == []
    for loop, workers in [("fmpy", 1), ("ctypes", 1), ("ctypes", 2)]:
        assert re.search(rf"{loop} loop, {workers} worker\(s\): 4 flights in [0-9.]+ s", done.stdout), done.stdout
    assert "the two loops' tables are equal: True" in done.stdout
    assert "ctypes loop over fmpy loop, one worker" in done.stdout
    assert "speed-up of 2 workers over 1" in done.stdout
    assert len(re.findall(r"the FMU's own share of a flight, \w+ loop: [0-9.]+ ms", done.stdout)) == 2


def test_a_payload_flight_of_the_energy_study_is_the_systems_run():
    """studies/endurance_payload.toml with no payload flies systems/endurance.ssp
    as libcosim does: the same cut-off, to the step, and the energy metrics
    scripts/endurance.py takes from the master's run. A payload of 1 kg
    (the `offset` kind adds it to the plant's mass, the controller keeps the
    nominal one) draws more current and is cut off sooner."""
    import closed_loop
    import endurance
    study = st.load_study(ROOT / "studies" / "endurance_payload.toml")
    assert study.samples["payload"]["kind"] == "offset"
    rows = {}
    for payload in (0.0, 1.0):
        times, out, _, _, _ = st.simulate_system(study, {"payload": payload})
        rows[payload] = st.energy_metrics(study, {"payload": payload}, times, out)
    reference = closed_loop.run("libcosim", study.system)
    system = closed_loop.facts(study.system)
    summary = endurance.summary(reference, system["capacity"], system["weight"])
    assert rows[0.0]["endurance"] == summary["cut_off"]
    # The bus current and the available thrust follow the bus voltage at
    # once: the study reads them after a step's exchange, libcosim before,
    # within one step's change of them (2e-5 A of 18 A a step here).
    assert rows[0.0]["hover_current"] == pytest.approx(summary["hover_current"], rel=2e-6)
    assert rows[0.0]["margin_at_cut_off"] == pytest.approx(summary["margin_at_cut_off"], rel=2e-6)
    heavy, light = rows[1.0], rows[0.0]
    assert heavy["hover_current"] > light["hover_current"] and heavy["endurance"] < light["endurance"]
    # The margin at the cut-off is over the flight's own weight: 3.2 kg.
    assert heavy["margin_at_cut_off"] < light["margin_at_cut_off"]


def test_an_offset_adds_to_the_bound_value(tmp_path):
    path = tmp_path / "offset.toml"
    path.write_text('name = "offset"\ntitle = "Offset"\nsystem = "endurance"\nruns = 1\nseed = 0\n'
                    '[samples.payload]\nkind = "offset"\nparameters = ["plant.mass"]\ndistribution = "choice"\n'
                    'values = [0.5]\n')
    study = st.load_study(path)
    system = st._system(study.system)
    parameters = st.system_plan(study, {"payload": 0.5}, system)[0]
    assert parameters["plant"]["mass"] == 2.2 + 0.5
    assert parameters["controller"]["mass"] == 2.2
