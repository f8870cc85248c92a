"""The paper's scenarios through fmpy as the scenario tests run them, shared by
the FMI 2.0 tests (test_scenarios.py, test_model_exchange.py) and their FMI
3.0 twins (test_fmi3.py), so that both versions are driven the same way."""

import sys

import numpy as np
from fmpy import simulate_fmu

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
from scenario import load  # noqa: E402,F401  (re-exported for the tests)

MOTORS = [f"motor_speed[{i}]" for i in range(1, 7)]
OUTPUTS = ["x", "y", "z", "roll", "pitch", "yaw", "vz", *MOTORS]

# Model Exchange against Co-Simulation: within 1e-4 m and 1e-4 rad over the
# whole run. The 4.1 run ends about 1.4 km from the start (no position loop),
# so CVode runs at 1e-12: its restarts at the 50 000 controller samples
# accumulate error otherwise.
ME_COMPARED = ["x", "y", "z", "roll", "pitch", "yaw"]
ME_TOLERANCE = 1e-4
ME_RELATIVE_TOLERANCE = 1e-12


def run(fmu_path, scenario, **changes):
    """The scenario in Co-Simulation: its parameters as start values, its set
    points as the input signal, recording OUTPUTS; `changes` overrides
    simulate_fmu's arguments (`start_values` are added to the scenario's)."""
    args = scenario.fmpy_arguments()
    args["start_values"].update(changes.pop("start_values", {}))
    args.update(changes)
    return simulate_fmu(fmu_path, output=OUTPUTS, **args)


def run_model_exchange(fmu_path, scenario):
    """The scenario in Model Exchange, integrated by fmpy's CVode."""
    return simulate_fmu(fmu_path, fmi_type="ModelExchange", relative_tolerance=ME_RELATIVE_TOLERANCE,
                        output=ME_COMPARED, **scenario.fmpy_arguments())


def at_cs_times(me, cs):
    """ME results are recorded at every event too; pick the last row at each CS time."""
    idx = np.searchsorted(me["time"], cs["time"], side="right") - 1
    assert np.max(np.abs(me["time"][idx] - cs["time"])) < 1e-12
    return {k: me[k][idx] for k in ME_COMPARED}


def assert_within(result, reference, names, tolerance):
    """Every variable of `names` of `result` within `tolerance` of `reference`'s, at every row."""
    for k in names:
        assert np.max(np.abs(result[k] - reference[k])) < tolerance, k
