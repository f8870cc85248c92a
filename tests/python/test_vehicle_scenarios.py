"""The vehicle beyond the paper, flown through fmpy: a lost rotor in position
hold (scenarios/rotor_loss.toml, each of the six rotors in turn), and the
Typhoon-like airframe preset (airframes/typhoon_h480.toml) on the paper's
section 4.2 task, with and without a steady wind."""

import sys

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
from scenario import airframe, load  # noqa: E402

TARGET = np.array([10.0, 5.0, 5.0])
OUTPUTS = ["x", "y", "z", "yaw", "r"]
LOSS_TIME = 15.0


def fly(fmu_path, scenario, extra_parameters=None):
    args = scenario.fmpy_arguments(fmu_path)
    args["start_values"] |= extra_parameters or {}
    return simulate_fmu(fmu_path, output=OUTPUTS, **args)


def rotor_loss(lost, preset=None):
    """scenarios/rotor_loss.toml with rotor `lost` (1-6) losing its propeller."""
    s = load("rotor_loss", airframe=preset)
    s.set_points = [r for r in s.set_points if "rotor_health[1]" not in r]
    s.set_points.append({"time": LOSS_TIME, f"rotor_health[{lost}]": 0.0})
    return s


def distance(r):
    return np.sqrt((r["x"] - TARGET[0]) ** 2 + (r["y"] - TARGET[1]) ** 2 + (r["z"] - TARGET[2]) ** 2)


@pytest.mark.parametrize("preset", [None, "typhoon_h480"])
@pytest.mark.parametrize("lost", range(1, 7))
def test_a_lost_rotor_is_flown_around(fmu_path, lost, preset):
    """After the loss: within 0.3 m of the set point and 0.2 m of its
    altitude, never below 1 m, no NaN. The heading may turn: reported. On
    the paper's airframe (no motor lag) the allocation switches at once; the
    Typhoon-like preset's motors need tens of milliseconds, and the heading
    turns while the yaw is given up."""
    r = fly(fmu_path, rotor_loss(lost, preset))
    after = r["time"] >= LOSS_TIME
    assert all(np.isfinite(r[n]).all() for n in OUTPUTS)
    d, dz = distance(r)[after], np.abs(r["z"][after] - TARGET[2])
    drift = np.degrees(np.max(np.abs(np.unwrap(r["yaw"][after]) - r["yaw"][after][0])))
    print(f"{preset or 'paper'}, rotor {lost} lost: max distance {d.max():.4f} m, max |z - 5| {dz.max():.4f} m, "
          f"min z {r['z'][after].min():.3f} m, heading drift {drift:.3f} deg")
    assert d.max() <= 0.3
    assert dz.max() <= 0.2
    assert r["z"][after].min() >= 1.0


def test_a_controller_that_ignores_the_health_loses_the_vehicle(fmu_path):
    """The same loss with fault_detection off: the allocation still counts
    on rotor 1, the yaw spins up and the position is lost."""
    r = fly(fmu_path, rotor_loss(1), {"fault_detection": False})
    after = r["time"] >= LOSS_TIME
    print(f"rotor 1 lost, health ignored: max distance {distance(r)[after].max():.1f} m, "
          f"final yaw rate {r['r'][-1]:.2f} rad/s")
    assert distance(r)[after].max() > 10.0
    assert abs(r["r"][-1]) > 1.0


def typhoon(wind=None):
    s = load("section_4_2", airframe="typhoon_h480")
    if wind is not None:
        s.set_points.append({"time": 0.0, "wind_x": wind[0], "wind_y": wind[1]})
    return s


def test_the_typhoon_preset_meets_the_section_4_2_bands(fmu_path):
    """The paper's bands for its own airframe: within 0.25 m at 10 s and
    0.02 m from 20 s on, with the preset's motor lag and drag."""
    r = fly(fmu_path, typhoon())
    d = distance(r)
    at10 = d[np.argmin(np.abs(r["time"] - 10.0))]
    print(f"typhoon, no wind: {at10:.4f} m at 10 s, max {d[r['time'] >= 20].max():.4f} m from 20 s")
    assert at10 <= 0.25
    assert d[r["time"] >= 20].max() <= 0.02


@pytest.mark.parametrize("direction", [0.0, 127.0, 250.0])
def test_the_typhoon_preset_holds_in_a_steady_wind(fmu_path, direction):
    """5 m/s of steady wind from three directions: within 0.1 m from 20 s on."""
    a = np.radians(direction)
    r = fly(fmu_path, typhoon((5.0 * np.cos(a), 5.0 * np.sin(a))))
    d = distance(r)
    print(f"typhoon, 5 m/s wind toward {direction} deg: max {d[r['time'] >= 20].max():.4f} m from 20 s")
    assert d[r["time"] >= 20].max() <= 0.1


def test_a_rollback_through_the_fmu_state_replays_the_imu_noise(fmu_path):
    """The Typhoon-like preset (IMU noise on, 250 Hz): fmi2GetFMUstate at
    1 s, 1 s more, fmi2SetFMUstate, the same second again: the noisy IMU
    readings repeat bit for bit (the generator's state is in the FMU state)."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    import tempfile
    md = read_model_description(fmu_path)
    directory = tempfile.mkdtemp()
    extract(fmu_path, directory)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=directory, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="rollback")
    vr = {v.name: v for v in md.modelVariables}
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in (airframe("typhoon_h480") | {"control_mode": 2, "z0": 0.0}).items():
        v = vr[name]
        (fmu.setInteger if v.type == "Integer" else fmu.setReal)([v.valueReference], [value])
    fmu.setReal([vr["z_ref"].valueReference], [3.0])
    fmu.exitInitializationMode()
    imu = [vr[n].valueReference for n in ["accel_x", "accel_y", "accel_z", "gyro_x", "gyro_y", "gyro_z"]]
    t = 0.0
    for _ in range(100):
        fmu.doStep(t, 0.01)
        t += 0.01
    saved = fmu.getFMUstate()

    def second(t):
        readings = []
        for k in range(100):
            fmu.doStep(t + k * 0.01, 0.01)
            readings.append(fmu.getReal(imu))
        return np.array(readings)

    first = second(t)
    fmu.setFMUstate(saved)
    again = second(t)
    np.testing.assert_array_equal(first, again)
    assert np.std(first[:, 2]) > 0.01, "the noise is on"
    fmu.freeFMUstate(saved)
    fmu.terminate()
    fmu.freeInstance()
