"""What a run of systems/endurance.ssp says of the battery (the plant with its
motors' electrics, the controller holding a hover, the battery FMU on the
bus): how long it hovers until the cut-off against the estimate capacity /
hover current, and the thrust margin as the voltage falls. Used by
scripts/closed_loop.py for a system with a battery, and by the tests.

    python scripts/closed_loop.py --master libcosim --ssp systems/endurance.ssp
"""

import numpy as np

# Where a hover's current is taken: after the climb and the settling, before
# the voltage has fallen far.
HOVER_WINDOW = (30.0, 60.0)
SECONDS_PER_HOUR = 3600.0


def cut_off_time(result):
    """The time the battery's cut-off flag rose (s), or None."""
    flag = result["battery.cut_off"] > 0.5
    return float(result["time"][np.argmax(flag)]) if flag.any() else None


def flight_metrics(t, cut_off, state_of_charge, current, thrust_available, weight):
    """A study's energy metrics of one flight from its recorded arrays: the
    endurance (the cut-off's time, s; inf without one), the hover's bus
    current (A), the state of charge and the thrust available over the
    weight at the cut-off (at the end without one)."""
    hover = (t >= HOVER_WINDOW[0]) & (t <= HOVER_WINDOW[1])
    flag = cut_off > 0.5
    at = int(np.argmax(flag)) if flag.any() else len(t) - 1
    return {
        "endurance": float(t[at]) if flag.any() else float("inf"),
        "hover_current": float(np.mean(current[hover])) if hover.any() else float("nan"),
        "state_of_charge_at_cut_off": float(state_of_charge[at]),
        "margin_at_cut_off": float(thrust_available[at] / weight),
    }


def summary(result, capacity, weight):
    """The endurance figures of a run: `capacity` of the pack (Ah), `weight`
    of the vehicle (N). Times in s, currents in A, energies in Wh."""
    t = result["time"]
    hover = (t >= HOVER_WINDOW[0]) & (t <= HOVER_WINDOW[1])
    current = float(np.mean(result["bus_current"][hover]))
    cut = cut_off_time(result)
    at_cut = int(np.argmax(t >= cut)) if cut is not None else len(t) - 1
    margin = result["thrust_available"] / weight
    flying = t >= 20.0
    return {
        "hover_current": current,
        "hover_power": float(np.mean(result["electrical_power"][hover])),
        "estimate": capacity / current * SECONDS_PER_HOUR,
        "cut_off": cut,
        "state_of_charge_at_cut_off": float(result["battery.state_of_charge"][at_cut]),
        "energy_at_cut_off": float(result["battery.energy_used"][at_cut]) / SECONDS_PER_HOUR,
        "current_at_cut_off": float(result["bus_current"][at_cut]),
        "mean_current_to_cut_off": float(np.mean(result["bus_current"][:at_cut + 1])),
        "margin_start": float(margin[hover][0]),
        "margin_at_cut_off": float(margin[at_cut]),
        "margin_end": float(margin[-1]),
        "altitude_error": float(np.max(np.abs(result["z"][flying] - 5.0))),
        "limited_in_hover": float(np.mean(result["motor_voltage_limited"][flying] > 0.5)),
    }


def report(s):
    """The summary as lines of text."""
    cut = "no cut-off" if s["cut_off"] is None else f"cut-off at {s['cut_off']:.1f} s"
    return [
        f"hover: {s['hover_current']:.2f} A from the bus, {s['hover_power']:.1f} W; estimate capacity / current "
        f"{s['estimate']:.0f} s; {cut} (state of charge {s['state_of_charge_at_cut_off']:.3f}, "
        f"{s['energy_at_cut_off']:.1f} Wh drawn, {s['current_at_cut_off']:.2f} A then)",
        f"thrust available over weight: {s['margin_start']:.2f} in hover at the start, "
        f"{s['margin_at_cut_off']:.2f} at the cut-off, {s['margin_end']:.2f} at the end; "
        f"altitude within {s['altitude_error']:.4f} m of 5 m from 20 s on",
    ]


def plot(result, path, title, weight):
    """Voltage, current, state of charge, altitude and thrust margin against time."""
    import matplotlib.pyplot as plt
    t = result["time"]
    cut = cut_off_time(result)
    fig, axes = plt.subplots(5, 1, figsize=(9, 12), sharex=True)
    axes[0].plot(t, result["battery.voltage"], label="terminal")
    axes[0].plot(t, result["battery.open_circuit_voltage"], "--", label="open circuit")
    axes[0].set_ylabel("voltage (V)")
    axes[1].plot(t, result["bus_current"])
    axes[1].set_ylabel("bus current (A)")
    axes[2].plot(t, result["battery.state_of_charge"])
    axes[2].set_ylabel("state of charge")
    axes[3].plot(t, result["z"])
    axes[3].set_ylabel("altitude (m)")
    axes[4].plot(t, result["thrust_available"] / weight)
    axes[4].set_ylabel("thrust available / weight")
    axes[4].set_xlabel("time (s)")
    for ax in axes:
        if cut is not None:
            ax.axvline(cut, color="red", linewidth=0.8, label="cut-off")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[1].set_ylim(0.0, 2.0 * np.percentile(result["bus_current"], 99))
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
