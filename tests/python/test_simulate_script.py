"""The main job's script writes the CSV and the paper's figures."""

import csv
import subprocess
import sys

import pytest

from conftest import ROOT

FIGURES = {
    "section_4_1": ["fig05_altitude_attitude", "fig06_motor_speeds", "fig07_motors_roll_step",
                    "fig08_motors_pitch_step", "fig09_motors_yaw_step"],
    "section_4_2": ["fig11_trajectory_3d", "fig11_position", "fig12_tracking_error", "fig13_motor_speeds",
                    "fig14_motors_zoom"],
}


@pytest.mark.parametrize("scenario", sorted(FIGURES))
def test_simulate_writes_results_and_plots(fmu_path, tmp_path, scenario):
    subprocess.run([sys.executable, str(ROOT / "scripts/simulate.py"), scenario, "--fmu", fmu_path, "--out",
                    str(tmp_path)], check=True, capture_output=True)
    out = tmp_path / scenario
    for figure in FIGURES[scenario]:
        png = out / f"{figure}.png"
        assert png.stat().st_size > 10_000, figure
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with open(out / "trajectory.csv") as f:
        rows = list(csv.DictReader(f))
    assert {"time", "x", "y", "z", "roll", "motor_speed[1]"} <= set(rows[0])
    assert float(rows[-1]["time"]) == pytest.approx({"section_4_1": 50.0, "section_4_2": 30.0}[scenario])
