"""Running the FMU through libcosimpy (the Open Simulation Platform's libcosim)."""

import numpy as np
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

NANOSECONDS = 1_000_000_000


def simulate_cosim(fmu_path, model_description, start_values, outputs, stop_time, step_size,
                   set_points=None):
    """Simulates with fixed communication steps; returns a dict of arrays
    ('time' and each output), sampled after every step. `set_points` maps
    input names to lists of (time, value), applied at those times."""
    log_output_level(CosimLogLevel.ERROR)
    variables = {v.name: v for v in model_description.modelVariables}
    execution = CosimExecution.from_step_size(step_size=round(step_size * NANOSECONDS))
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=fmu_path, instance_name="hexacopter"))
    for name, value in start_values.items():
        v = variables[name]
        if v.type == "Real":
            execution.real_initial_value(index, v.valueReference, float(value))
        elif v.type == "Integer":
            execution.integer_initial_value(index, v.valueReference, int(value))
        else:
            execution.boolean_initial_value(index, v.valueReference, bool(value))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator)
    refs = [variables[n].valueReference for n in outputs]
    steps = round(stop_time / step_size)
    changes = sorted((t, n, x) for n, pts in (set_points or {}).items() for t, x in pts)
    while changes and changes[0][0] <= 0.0:
        _, name, value = changes.pop(0)
        execution.real_initial_value(index, variables[name].valueReference, float(value))
    rows, times = [], []
    for k in range(steps):
        t = k * step_size
        # A change due at t is applied before the step that starts at t, as fmpy does.
        while changes and changes[0][0] <= t + 1e-12:
            _, name, value = changes.pop(0)
            manipulator.slave_real_values(index, [variables[name].valueReference], [float(value)])
        assert execution.step(1)
        rows.append(observer.last_real_values(index, refs))
        times.append((k + 1) * step_size)
    result = {"time": np.array(times)}
    for i, name in enumerate(outputs):
        result[name] = np.array([r[i] for r in rows])
    return result
