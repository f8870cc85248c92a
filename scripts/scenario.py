"""The scenarios (scenarios/*.toml) and airframe presets (airframes/*.toml)
as fmpy arguments.

    from scenario import load, airframe
    s = load("section_4_2", airframe="typhoon_h480")
    result = fmpy.simulate_fmu(fmu, **s.fmpy_arguments(fmu))
    # or, an airframe alone, in one line:
    result = fmpy.simulate_fmu(fmu, start_values=airframe("typhoon_h480"))
"""

import pathlib
import tomllib
from dataclasses import dataclass

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"
AIRFRAMES = ROOT / "airframes"


def _toml(directory, name_or_path):
    path = pathlib.Path(name_or_path)
    if not path.suffix:
        path = directory / f"{name_or_path}.toml"
    return tomllib.loads(path.read_text())


def airframe(name_or_path):
    """The start values (FMU parameter names -> values) of an airframe preset."""
    return dict(_toml(AIRFRAMES, name_or_path)["parameters"])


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

    def input_signal(self, starts=None):
        """The set points as fmpy's structured input array: steps are written as
        two rows at the same time, which fmpy treats as a discontinuity.
        `starts` ({input: start value}) gives each input its value before the
        scenario's first row for it (0 otherwise), and adds the inputs the
        scenario does not drive, held at their start, so that fmpy finds a
        signal for each."""
        starts = starts or {}
        constants = {n: v for n, v in starts.items() if n not in self.inputs}
        names = self.inputs + list(constants)
        times = sorted({float(r["time"]) for r in self.set_points} | {self.stop_time})
        value = {n: starts.get(n, 0.0) for n in self.inputs} | constants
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
        starts = {}
        if fmu is not None:
            from fmpy import read_model_description
            starts = {v.name: float(v.start) for v in read_model_description(fmu).modelVariables
                      if v.causality == "input"}
        return dict(stop_time=self.stop_time, output_interval=self.output_interval,
                    start_values=dict(self.parameters), input=self.input_signal(starts))


def load(name_or_path, airframe=None):
    """A scenario; with an airframe preset, its parameters replace the
    scenario's (the preset's gains are tuned for it, its g is its own)."""
    data = _toml(SCENARIOS, name_or_path)
    parameters = dict(data["parameters"]) | (globals()["airframe"](airframe) if airframe else {})
    return Scenario(name=data["name"], title=data["title"], stop_time=float(data["stop_time"]),
                    output_interval=float(data["output_interval"]), parameters=parameters,
                    set_points=data["set_points"])
