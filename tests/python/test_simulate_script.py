"""The main job's script writes the CSV, the paper's figures, the plots of
what the scenario contains and the animation of the flight
(scripts/simulate.py, scripts/animate.py)."""

import csv
import subprocess
import sys
import tomllib

import numpy as np
import pytest
from PIL import Image

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import animate  # noqa: E402

PNG = b"\x89PNG\r\n\x1a\n"
DEG = np.pi / 180
FIGURES = {
    "section_4_1": ["fig05_altitude_attitude", "fig06_motor_speeds", "fig07_motors_roll_step",
                    "fig08_motors_pitch_step", "fig09_motors_yaw_step", "position", "trajectory_3d", "flight_still"],
    "section_4_2": ["fig11_trajectory_3d", "fig11_position", "fig12_tracking_error", "fig13_motor_speeds",
                    "fig14_motors_zoom", "attitude", "flight_still"],
}
ROTOR_LOSS_FIGURES = ["position", "attitude", "motor_speeds", "rotor_health", "trajectory_3d", "flight_still"]
FEW_FRAMES = 20  # the runs that do not look at the animation keep it short


def simulate(fmu_path, out, scenario, *options):
    """Runs the script; returns its standard output."""
    return subprocess.run([sys.executable, str(ROOT / "scripts/simulate.py"), str(scenario), "--fmu", fmu_path,
                           "--out", str(out), *options], check=True, capture_output=True, text=True).stdout


def assert_pngs(directory, names):
    for name in names:
        png = directory / f"{name}.png"
        assert png.stat().st_size > 10_000, name
        assert png.read_bytes()[:8] == PNG, name


def gif_frames(path):
    """Every frame of the GIF as an RGB array."""
    with Image.open(path) as gif:
        assert gif.format == "GIF"
        frames = []
        for k in range(gif.n_frames):
            gif.seek(k)
            frames.append(np.asarray(gif.convert("RGB"), dtype=np.int16))
        return frames


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("scenario", sorted(FIGURES))
def test_simulate_writes_results_and_plots(fmu_path, tmp_path, scenario):
    """The paper's figures, the general plots they leave out, and no rotor
    health plot (no health is driven); the animation has the frames asked for."""
    simulate(fmu_path, tmp_path, scenario, "--max-frames", str(FEW_FRAMES))
    out = tmp_path / scenario
    assert_pngs(out, FIGURES[scenario])
    assert not (out / "rotor_health.png").exists()
    with Image.open(out / "flight.gif") as gif:
        assert gif.n_frames == FEW_FRAMES
    table = rows(out / "trajectory.csv")
    assert {"time", "x", "y", "z", "roll", "motor_speed[1]", "q0", "rotor_health[6]"} <= set(table[0])
    assert float(table[-1]["time"]) == pytest.approx({"section_4_1": 50.0, "section_4_2": 30.0}[scenario])


@pytest.fixture(scope="module")
def rotor_loss(fmu_path, tmp_path_factory):
    """scenarios/rotor_loss.toml through the script with its defaults."""
    out = tmp_path_factory.mktemp("results")
    stdout = simulate(fmu_path, out, "rotor_loss")
    return out / "rotor_loss", stdout


def test_rotor_loss_writes_its_plots(rotor_loss):
    """Position, attitude, motor speeds, rotor health; not the paper's
    figures, which are for the paper's scenarios only."""
    out, stdout = rotor_loss
    assert_pngs(out, ROTOR_LOSS_FIGURES)
    assert not list(out.glob("fig*.png"))
    table = rows(out / "trajectory.csv")
    health = {float(r["time"]): float(r["rotor_health[1]"]) for r in table}
    assert health[14.0] == 1.0 and health[16.0] == 0.0
    assert all(float(r[f"rotor_health[{i}]"]) == 1.0 for r in table for i in range(2, 7))
    assert "flight.gif: 300 frames" in stdout, stdout


def test_rotor_loss_animation_has_many_frames_that_move(rotor_loss):
    """300 frames (45 s of flight, 4501 rows) of 400 x 400 pixels, 80 ms
    each, a few MB at most; the vehicle moves: the frames of the climb differ from one another
    and from those of the hold."""
    out, _ = rotor_loss
    gif = out / "flight.gif"
    assert 200_000 < gif.stat().st_size < 5_000_000
    with Image.open(gif) as opened:
        assert opened.info["duration"] == 80 and opened.info["loop"] == 0
    frames = gif_frames(gif)
    assert len(frames) == 300
    assert frames[0].shape == (400, 400, 3)
    first, climbing, holding, last = frames[0], frames[10], frames[150], frames[-1]

    def changed(a, b):
        return np.mean(np.any(a != b, axis=2))

    assert changed(first, climbing) > 0.002
    assert changed(climbing, holding) > 0.002
    assert changed(holding, last) > 0.0  # the clock at least
    distinct = {frame.tobytes() for frame in frames}
    assert len(distinct) == len(frames)


def test_the_still_is_after_the_loss(rotor_loss):
    out, stdout = rotor_loss
    assert "flight_still.png at t = 16 s" in stdout, stdout
    with Image.open(out / "flight_still.png") as still:
        assert still.size == (500, 500)


def rotation_from_euler(roll, pitch, yaw):
    """Rz(yaw) Ry(pitch) Rx(roll), docs/conventions.md: written out here apart
    from animate.rotation, which works from the quaternion."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return rz @ ry @ rx


def test_hub_positions_follow_the_layout_and_the_quaternion():
    l, centre = 0.3, np.array([1.0, 2.0, 3.0])
    a = np.radians([-30, -90, -150, 150, 90, 30])
    level = animate.hub_positions(centre, [1, 0, 0, 0], l)
    np.testing.assert_allclose(level[0] - centre, [l * np.cos(-30 * DEG), l * np.sin(-30 * DEG), 0], atol=1e-15)
    np.testing.assert_allclose(level - centre, l * np.column_stack([np.cos(a), np.sin(a), np.zeros(6)]), atol=1e-15)
    # Yaw +90 deg turns the nose from +x to +y: hub 1 goes from -30 to 60 deg.
    yawed = animate.hub_positions(centre, [np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)], l)
    np.testing.assert_allclose(yawed[0] - centre, [l * np.cos(60 * DEG), l * np.sin(60 * DEG), 0], atol=1e-15)
    np.testing.assert_allclose(yawed[1] - centre, [l, 0, 0], atol=1e-15)  # hub 2, right, now in front
    # Roll +10 deg lowers the right side (-y, hub 2) and raises the left (hub 5).
    roll = 10 * DEG
    rolled = animate.hub_positions(centre, [np.cos(roll / 2), np.sin(roll / 2), 0, 0], l) - centre
    assert rolled[1][2] == pytest.approx(-l * np.sin(roll))
    assert rolled[4][2] == pytest.approx(l * np.sin(roll))
    np.testing.assert_allclose(rolled[:, 2], l * np.sin(a) * np.sin(roll), atol=1e-15)  # z = y sin(roll)
    # Pitch +10 deg puts the nose down: the front hubs 1 and 6 below the rear 3 and 4.
    pitched = animate.hub_positions(centre, [np.cos(roll / 2), 0, np.sin(roll / 2), 0], l) - centre
    assert pitched[0][2] < 0 and pitched[5][2] < 0 and pitched[2][2] > 0 and pitched[3][2] > 0
    # The drawn scale enlarges the arms about the centre.
    np.testing.assert_allclose(animate.hub_positions(centre, [1, 0, 0, 0], l, scale=4) - centre, 4 * (level - centre))


def test_a_frame_of_the_climb_shows_the_attitude_of_its_row(rotor_loss):
    """At t = 0.6 s the vehicle leans toward the set point (10, 5, 5): the
    frame drawn for that row has the hubs where the CSV's Euler angles put
    them, at different heights, its nose below the centre, and it
    accelerates toward +x; after the loss the frame marks rotor 1 as lost."""
    out, _ = rotor_loss
    columns = animate.read_trajectory(out / "trajectory.csv")
    drawn = animate.frame_indices(columns["time"], 300)
    row = drawn[np.argmin(np.abs(columns["time"][drawn] - 0.6))]
    l, scale = 0.3, 5
    g = animate.geometry(columns, row, l, scale)
    roll, pitch, yaw = (columns[a][row] for a in ("roll", "pitch", "yaw"))
    assert pitch > 5 * DEG and roll < -2 * DEG
    expected = g["centre"] + scale * animate.hub_offsets(l) @ rotation_from_euler(roll, pitch, yaw).T
    np.testing.assert_allclose(g["hubs"], expected, atol=1e-6)
    assert np.ptp(g["hubs"][:, 2]) > scale * l * np.sin(5 * DEG)
    assert g["nose"][2] < g["centre"][2]
    assert g["hubs"][1][2] > g["hubs"][4][2]  # negative roll: the right hub 2 above the left hub 5
    assert columns["vx"][row + 10] > columns["vx"][row] > 0
    assert not g["lost"].any()
    after = animate.geometry(columns, int(np.argmin(np.abs(columns["time"] - 20.0))), l, scale)
    assert after["lost"].tolist() == [True, False, False, False, False, False]


def test_the_animation_needs_only_position_and_quaternion(tmp_path):
    """A CSV with time, x, y, z and q0..q3 alone (a vehicle turning on the
    spot while it climbs) animates; missing healths count as intact rotors."""
    t = np.linspace(0, 2, 201)
    yaw = np.pi * t
    data = np.column_stack([t, 0 * t, 0 * t, t, np.cos(yaw / 2), 0 * t, 0 * t, np.sin(yaw / 2)])
    path = tmp_path / "trajectory.csv"
    np.savetxt(path, data, delimiter=",", header="time,x,y,z,q0,q1,q2,q3", comments="")
    columns = animate.read_trajectory(path)
    frames, speed, scale = animate.animate(columns, tmp_path / "flight.gif", arm_length=0.25, max_frames=12)
    assert frames == 12
    assert not animate.geometry(columns, 0, 0.25, scale)["lost"].any()
    assert len({f.tobytes() for f in gif_frames(tmp_path / "flight.gif")}) == 12


def test_a_users_scenario_with_a_rotor_fault_gets_the_rotor_plots(fmu_path, tmp_path):
    """The plots follow what a scenario drives, not its name: an attitude
    hold of my own in which rotor 3 loses half its thrust gets the rotor
    health plot and the general plots, and not the paper's figures."""
    scenario = tmp_path / "half_rotor.toml"
    scenario.write_text('name = "half_rotor"\ntitle = "Rotor 3 at half health"\nstop_time = 6.0\n'
                        'output_interval = 0.01\n[parameters]\ncontrol_mode = 1\n'
                        '[[set_points]]\ntime = 0.0\nz_ref = 3.0\n'
                        '[[set_points]]\ntime = 4.0\n"rotor_health[3]" = 0.5\n')
    tomllib.loads(scenario.read_text())
    simulate(fmu_path, tmp_path, scenario, "--max-frames", "10")
    out = tmp_path / "half_rotor"
    assert_pngs(out, ["position", "attitude", "motor_speeds", "rotor_health", "trajectory_3d", "flight_still"])
    assert not list(out.glob("fig*.png"))


def test_the_airframe_option_writes_its_own_results(fmu_path, tmp_path):
    """`simulate.py section_4_2 --airframe typhoon_h480` writes to
    section_4_2_typhoon_h480/, and flies the preset: its rotors hover at the
    speed that carries the preset's weight, not the paper's."""
    simulate(fmu_path, tmp_path, "section_4_2", "--airframe", "typhoon_h480", "--max-frames", str(FEW_FRAMES))
    out = tmp_path / "section_4_2_typhoon_h480"
    assert not (tmp_path / "section_4_2").exists()
    assert_pngs(out, FIGURES["section_4_2"])
    with Image.open(out / "flight.gif") as gif:
        assert gif.n_frames == FEW_FRAMES
    preset = tomllib.loads((ROOT / "airframes/typhoon_h480.toml").read_text())["parameters"]
    hover = np.sqrt(preset["mass"] * preset["g"] / (6 * preset["C_T"]))
    last = rows(out / "trajectory.csv")[-1]
    speeds = [float(last[f"motor_speed[{i}]"]) for i in range(1, 7)]
    assert np.mean(speeds) == pytest.approx(hover, rel=0.01)
