"""The paper's scenarios (scenarios/*.toml) as fmpy arguments.

    from scenario import load
    s = load("section_4_2")
    result = fmpy.simulate_fmu(fmu, **s.fmpy_arguments())
"""

import pathlib
import tomllib
from dataclasses import dataclass

import numpy as np

SCENARIOS = pathlib.Path(__file__).resolve().parents[1] / "scenarios"


@dataclass
class Scenario:
    name: str
    title: str
    stop_time: float
    output_interval: float
    parameters: dict
    set_points: list  # rows {"time": t, input: value, ...}, each holding from t on

    @property
    def inputs(self):
        """Names of the inputs the scenario drives."""
        names = []
        for row in self.set_points:
            names += [k for k in row if k != "time" and k not in names]
        return names

    def set_point_steps(self):
        """For each input, its piecewise-constant signal as [(t, value), ...]."""
        signals, current = {}, {}
        for row in sorted(self.set_points, key=lambda r: r["time"]):
            for name in self.inputs:
                if name in row:
                    current[name] = float(row[name])
                    signals.setdefault(name, []).append((float(row["time"]), current[name]))
        return signals

    def input_signal(self, constants=None):
        """The set points as fmpy's structured input array: steps are written as
        two rows at the same time, which fmpy treats as a discontinuity.
        `constants` ({input: value}) adds the inputs the scenario does not
        drive, held at those values, so that fmpy finds a signal for each."""
        constants = {n: v for n, v in (constants or {}).items() if n not in self.inputs}
        names = self.inputs + list(constants)
        times = sorted({float(r["time"]) for r in self.set_points} | {self.stop_time})
        value = {n: 0.0 for n in self.inputs} | constants
        rows = []
        for t in times:
            before = tuple(value.values())
            changes = [r for r in self.set_points if float(r["time"]) == t]
            for r in changes:
                value.update({k: float(v) for k, v in r.items() if k != "time"})
            if rows and changes:
                rows.append((t, *before))
            rows.append((t, *value.values()))
        return np.array(rows, dtype=[("time", np.float64)] + [(n, np.float64) for n in names])

    def fmpy_arguments(self, fmu=None):
        """Keyword arguments for fmpy.simulate_fmu. Given the FMU, the input
        signal also holds every input the scenario leaves alone, at its start
        value (fmpy warns about each input it has no signal for)."""
        constants = {}
        if fmu is not None:
            from fmpy import read_model_description
            constants = {v.name: float(v.start) for v in read_model_description(fmu).modelVariables
                         if v.causality == "input"}
        return dict(stop_time=self.stop_time, output_interval=self.output_interval,
                    start_values=dict(self.parameters), input=self.input_signal(constants))


def load(name_or_path):
    path = pathlib.Path(name_or_path)
    if not path.suffix:
        path = SCENARIOS / f"{name_or_path}.toml"
    data = tomllib.loads(path.read_text())
    return Scenario(name=data["name"], title=data["title"], stop_time=float(data["stop_time"]),
                    output_interval=float(data["output_interval"]), parameters=data["parameters"],
                    set_points=data["set_points"])
