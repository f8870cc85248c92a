"""An animated GIF of a flight, drawn from a trajectory CSV alone: the
hexacopter's six arms and rotor discs, turned by the attitude quaternion
(q0..q3) at the position (x, y, z), the path flown so far, the position set
point and a clock.

    python scripts/animate.py results/rotor_loss/trajectory.csv --arm-length 0.3 --still frame.png

It reads only the CSV's columns, so it works on any trajectory.csv written by
scripts/simulate.py (or any CSV with a header row holding time, x, y, z and
q0..q3). Optional columns: x_ref, y_ref, z_ref (the set point), roll, pitch,
yaw (shown as text), rotor_health[1..6] (a rotor of health 0 is drawn grey
and crossed, one of partial health dashed and paler; a missing column counts
as a healthy rotor) and motor_speed[1..6] (a stopped rotor is dotted).

The motor layout is the FMU's (docs/conventions.md, "Motor layout"): motor i
at azimuth a_i from body +x toward +y, counter-clockwise rotors 1, 3, 5 and
clockwise 2, 4, 6. The airframe is drawn enlarged (the factor is in the
title), so that its attitude shows against a path of several metres; a path
too long for that (more than FOLLOW_BEYOND on x or y) is shown in a view
that follows the vehicle.
"""

import argparse
import pathlib
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from PIL import Image  # noqa: E402

AZIMUTHS = np.radians([-30.0, -90.0, -150.0, 150.0, 90.0, 30.0])
SPINS = np.array([1, -1, 1, -1, 1, -1])  # +1: counter-clockwise seen from above
CCW_COLOUR, CW_COLOUR, LOST_COLOUR = "tab:blue", "tab:orange", "0.6"
DISC_RADIUS = 0.4  # of the arm length
NOSE_LENGTH = 1.4  # of the arm length
HEALTH = [f"rotor_health[{i}]" for i in range(1, 7)]
MOTORS = [f"motor_speed[{i}]" for i in range(1, 7)]
STOPPED = 1.0  # rad/s: a rotor slower than this is drawn as stopped
REQUIRED = ["time", "x", "y", "z", "q0", "q1", "q2", "q3"]


def rotation(quaternion):
    """The matrix Q(q) of docs/conventions.md that maps body vectors to the
    earth frame; q = (q0, q1, q2, q3), scalar first, normalized here."""
    q0, q1, q2, q3 = np.asarray(quaternion, dtype=float) / np.linalg.norm(quaternion)
    return np.array([
        [q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q0 * q3), 2 * (q0 * q2 + q1 * q3)],
        [2 * (q1 * q2 + q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3, 2 * (q2 * q3 - q0 * q1)],
        [2 * (q1 * q3 - q0 * q2), 2 * (q0 * q1 + q2 * q3), q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3],
    ])


def hub_offsets(arm_length):
    """The six hubs in the body frame, l (cos a_i, sin a_i, 0), one row each."""
    return arm_length * np.column_stack([np.cos(AZIMUTHS), np.sin(AZIMUTHS), np.zeros(6)])


def hub_positions(position, quaternion, arm_length, scale=1.0):
    """The six rotor hubs in the earth frame (6 x 3, motor 1 first) of a
    vehicle at `position` with attitude `quaternion`, its arms drawn `scale`
    times their length."""
    return np.asarray(position, dtype=float) + scale * hub_offsets(arm_length) @ rotation(quaternion).T


def body_points(position, quaternion, points):
    """Body-frame points (n x 3) placed in the earth frame."""
    return np.asarray(position, dtype=float) + np.asarray(points) @ rotation(quaternion).T


def read_trajectory(path):
    """The CSV's columns by name, as float arrays."""
    path = pathlib.Path(path)
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    columns = {name: data[:, i] for i, name in enumerate(names)}
    missing = [n for n in REQUIRED if n not in columns]
    if missing:
        raise ValueError(f"{path} has no column {', '.join(missing)}")
    return columns


def healths(columns):
    """rows x 6: each rotor's health, 1 where the CSV has no column for it."""
    n = len(columns["time"])
    return np.column_stack([columns.get(h, np.ones(n)) for h in HEALTH])


FOLLOW_BEYOND = 40.0  # m: a path longer than this on x or y is followed by a moving view
FOLLOW_WINDOW = 11.0  # m, the moving view's width


def follows(columns):
    """Whether the view follows the vehicle (a path too long to show whole
    with the airframe still visible, such as section 4.1's, which flies off
    for over a kilometre) instead of showing the whole path."""
    return max(np.ptp(_with_set_points(columns, a)) for a in "xy") > FOLLOW_BEYOND


def default_scale(columns, arm_length):
    """A whole enlargement that makes the drawn arm about 1/7 of the
    largest extent of the view (at least 1, at most 20)."""
    if follows(columns):
        extent = max(FOLLOW_WINDOW, np.ptp(_with_set_points(columns, "z")))
    else:
        extent = max(np.ptp(_with_set_points(columns, a)) for a in "xyz")
    return int(np.clip(round(extent / 7 / arm_length), 1, 20))


def _with_set_points(columns, axis):
    values = columns[axis]
    ref = columns.get(f"{axis}_ref")
    return values if ref is None else np.concatenate([values, ref])


def frame_indices(times, max_frames):
    """Rows drawn: at most max_frames, evenly spaced in time, first and last
    included."""
    n = len(times)
    if n <= max_frames:
        return np.arange(n)
    wanted = np.linspace(times[0], times[-1], max_frames)
    return np.unique(np.clip(np.searchsorted(times, wanted), 0, n - 1))


def geometry(columns, row, arm_length, scale):
    """What one frame draws for the CSV row `row`: the centre, the hubs
    (6 x 3), the rotor discs (6 x k x 3, circles in the body x-y plane at the
    hubs), the nose (the end of a line from the centre along body +x) and
    which rotors are lost (health 0) and which are stopped (motor_speed
    below STOPPED; a CSV without the column has them all turning)."""
    centre = np.array([columns[a][row] for a in "xyz"])
    q = np.array([columns[f"q{i}"][row] for i in range(4)])
    drawn = scale * arm_length
    hubs = hub_positions(centre, q, arm_length, scale)
    angle = np.linspace(0, 2 * np.pi, 25)
    circle = DISC_RADIUS * drawn * np.column_stack([np.cos(angle), np.sin(angle), np.zeros_like(angle)])
    offsets = hub_offsets(drawn)
    discs = np.array([body_points(centre, q, offsets[i] + circle) for i in range(6)])
    nose = body_points(centre, q, [[NOSE_LENGTH * drawn, 0, 0]])[0]
    health = healths(columns)[row]
    speeds = np.array([columns.get(m, np.full(len(columns["time"]), np.inf))[row] for m in MOTORS])
    return dict(time=columns["time"][row], centre=centre, hubs=hubs, discs=discs, nose=nose,
                health=health, lost=health <= 0.0, stopped=speeds < STOPPED)


def _limits(columns, margin, follow):
    """Axis limits (equal scale on the three axes) holding the path, the set
    points, the ground and the drawn airframe; when the view follows the
    vehicle, x and y span FOLLOW_WINDOW around the start."""
    lows, highs = [], []
    for a in "xyz":
        values = _with_set_points(columns, a)
        if follow and a != "z":
            values = np.array([columns[a][0] - FOLLOW_WINDOW / 2 + margin, columns[a][0] + FOLLOW_WINDOW / 2 - margin])
        lows.append(min(values.min(), 0.0) - margin / 4 if a == "z" else values.min() - margin)
        highs.append(values.max() + margin)
    lows, highs = np.array(lows), np.array(highs)
    spans = highs - lows
    # Keep every axis at least a third of the largest, so a flat path still
    # gets a readable box; spans grow symmetrically (z only upward).
    grow = np.maximum(spans, spans.max() / 3) - spans
    lows[:2] -= grow[:2] / 2
    highs[:2] += grow[:2] / 2
    highs[2] += grow[2]
    return lows, highs


class _Drawing:
    """The figure and its artists; `draw(row)` moves them to one CSV row."""

    def __init__(self, columns, arm_length, scale, title, figsize):
        self.columns, self.arm_length, self.scale = columns, arm_length, scale
        self.fig = plt.figure(figsize=figsize)
        ax = self.ax = self.fig.add_subplot(projection="3d")
        self.follow = follows(columns)
        lows, highs = _limits(columns, 1.6 * scale * arm_length, self.follow)
        self.lows, self.highs = lows, highs
        self.ground = 0.0 if lows[2] <= 0.0 else lows[2]
        ax.set(xlim=(lows[0], highs[0]), ylim=(lows[1], highs[1]), zlim=(lows[2], highs[2]))
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_label_text(f"{axis.axis_name} (m)", fontsize=8)
            axis.labelpad = -4
        ax.set_box_aspect(highs - lows, zoom=1.15)
        ax.view_init(elev=22, azim=-60)
        ax.tick_params(labelsize=7, pad=0)
        view = ", view follows the vehicle" if self.follow else ""
        self.fig.suptitle(f"{title}\nairframe drawn x{scale:g}{view}", fontsize=9, y=0.99)
        self.trail, = ax.plot([], [], [], color="tab:purple", lw=1.0)
        self.shadow, = ax.plot([], [], [], color="0.75", lw=1.5)
        self.drop, = ax.plot([], [], [], color="0.8", lw=0.6, ls=":")
        self.target, = ax.plot([], [], [], "r+", ms=9, mew=1.5)
        self.arms = [ax.plot([], [], [], color="k", lw=1.6)[0] for _ in range(6)]
        self.nose, = ax.plot([], [], [], color="red", lw=2.0)
        self.discs = [ax.plot([], [], [], lw=1.4)[0] for _ in range(6)]
        self.crosses = [ax.plot([], [], [], "x", color="k", ms=7, mew=1.8)[0] for _ in range(6)]
        self.clock = self.fig.text(0.02, 0.895, "", fontsize=7.5, family="monospace", va="top")
        self.fig.legend(handles=[
            Line2D([], [], color=CCW_COLOUR, label="rotor, CCW (1, 3, 5)"),
            Line2D([], [], color=CW_COLOUR, label="rotor, CW (2, 4, 6)"),
            Line2D([], [], color=LOST_COLOUR, marker="x", mec="k", ls="--", label="rotor lost (health 0)"),
            Line2D([], [], color="k", ls=":", label="rotor stopped"),
            Line2D([], [], color="red", lw=2, label="nose (body +x)"),
            Line2D([], [], color="tab:purple", label="path so far"),
            Line2D([], [], color="r", marker="+", ls="", label="position set point"),
        ], loc="lower center", ncol=3, fontsize=6, columnspacing=1.2, handlelength=2.0, frameon=False)
        self.fig.subplots_adjust(left=0.0, right=0.9, bottom=0.18, top=0.88)
        self.refs = [columns.get(f"{a}_ref") for a in "xyz"]
        self.moving = [self.trail, self.shadow, self.drop, self.target, *self.arms, self.nose, *self.discs,
                       *self.crosses, self.clock]

    def draw(self, row):
        c, g = self.columns, geometry(self.columns, row, self.arm_length, self.scale)
        centre, hubs = g["centre"], g["hubs"]
        trail = [c[a][:row + 1] for a in "xyz"]
        if self.follow:
            # Matplotlib 3.9 does not clip 3D lines at the axes: the view is
            # moved, and the trail outside it is cut away here.
            half = (self.highs - self.lows)[:2] / 2
            for i in range(2):
                self.lows[i], self.highs[i] = centre[i] - half[i], centre[i] + half[i]
            self.ax.set(xlim=(self.lows[0], self.highs[0]), ylim=(self.lows[1], self.highs[1]))
            outside = np.any([(trail[i] < self.lows[i]) | (trail[i] > self.highs[i]) for i in range(2)], axis=0)
            trail = [np.where(outside, np.nan, v) for v in trail]
        self.trail.set_data_3d(*trail)
        segments = np.full((6 * 3, 3), np.nan)
        segments[0::3], segments[1::3] = centre, hubs
        self.shadow.set_data_3d(segments[:, 0], segments[:, 1], np.where(np.isnan(segments[:, 2]), np.nan, self.ground))
        self.drop.set_data_3d([centre[0]] * 2, [centre[1]] * 2, [self.ground, centre[2]])
        target = [centre[i] if ref is None else ref[row] for i, ref in enumerate(self.refs)]
        inside = all(self.lows[i] <= target[i] <= self.highs[i] for i in range(3))
        if all(ref is None for ref in self.refs) or not inside:
            self.target.set_data_3d([], [], [])
        else:
            self.target.set_data_3d([target[0]], [target[1]], [target[2]])
        for i in range(6):
            self.arms[i].set_data_3d(*np.transpose([centre, hubs[i]]))
            disc, health = self.discs[i], g["health"][i]
            disc.set_data_3d(*g["discs"][i].T)
            if g["lost"][i]:
                disc.set(color=LOST_COLOUR, ls="--", alpha=1.0)
                self.crosses[i].set_data_3d([hubs[i][0]], [hubs[i][1]], [hubs[i][2]])
            else:
                disc.set(color=CCW_COLOUR if SPINS[i] > 0 else CW_COLOUR,
                         ls=":" if g["stopped"][i] else "-" if health >= 1 else "--",
                         alpha=1.0 if health >= 1 else 0.4 + 0.6 * health)
                self.crosses[i].set_data_3d([], [], [])
        self.nose.set_data_3d(*np.transpose([centre, g["nose"]]))
        text = f"t = {g['time']:5.1f} s"
        if all(a in c for a in ("roll", "pitch", "yaw")):
            text += "  roll {:+5.1f}  pitch {:+5.1f}  yaw {:+6.1f} deg".format(
                *(np.degrees(c[a][row]) for a in ("roll", "pitch", "yaw")))
        for what, which in (("lost", g["lost"]), ("stopped", g["stopped"] & ~g["lost"])):
            if which.any():
                text += f"\nrotor {', '.join(str(i + 1) for i in np.flatnonzero(which))} {what}"
        self.clock.set_text(text)


def animate(columns, path, arm_length=0.3, scale=None, title="", fps=12.5, max_frames=300, figsize=(5, 5),
            dpi=80):
    """Writes the animated GIF of the flight in `columns` (read_trajectory)
    to `path`: at most max_frames frames evenly spaced in flight time, played
    at fps (a GIF counts in hundredths of a second: 1/fps is rounded to
    them). Returns (frames, how many times faster than the flight it plays,
    scale).

    What does not move (axes, panes, ticks, legend, title: two thirds of the
    drawing time) is drawn once and each frame draws only the vehicle, its
    trail, the set point and the clock over it; a view that follows the
    vehicle redraws everything. Pillow writes the GIF, as matplotlib's
    PillowWriter would, without PillowWriter's redraw of the whole figure
    for every frame."""
    scale = default_scale(columns, arm_length) if scale is None else scale
    rows = frame_indices(columns["time"], max_frames)
    frame_ms = 10 * max(1, round(100 / fps))
    duration = columns["time"][-1] - columns["time"][0]
    speed = duration / (len(rows) * frame_ms / 1000) if duration > 0 else 1.0
    drawing = _Drawing(columns, arm_length, scale, f"{title} (played x{speed:.2g})".strip(), figsize)
    fig, canvas = drawing.fig, drawing.fig.canvas
    fig.set_dpi(dpi)
    canvas.draw()
    background = None if drawing.follow else canvas.copy_from_bbox(fig.bbox)
    frames = []
    for row in rows:
        drawing.draw(row)
        if background is None:
            canvas.draw()
        else:
            canvas.restore_region(background)
            for artist in drawing.moving:
                fig.draw_artist(artist)
        frames.append(Image.frombuffer("RGBA", canvas.get_width_height(), canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
                      .copy())
    plt.close(fig)
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=frame_ms, loop=0)
    return len(rows), speed, scale


def still(columns, path, at_time, arm_length=0.3, scale=None, title="", figsize=(5, 5), dpi=100):
    """Saves one frame, the row nearest at_time, as PNG."""
    scale = default_scale(columns, arm_length) if scale is None else scale
    row = int(np.argmin(np.abs(columns["time"] - at_time)))
    drawing = _Drawing(columns, arm_length, scale, title, figsize)
    drawing.draw(row)
    drawing.fig.savefig(path, dpi=dpi)
    plt.close(drawing.fig)
    return row


def default_still_time(columns):
    """The moment the still shows: one second after the last change of a
    rotor's health if there is one, else the moment of the largest tilt."""
    h = healths(columns)
    changes = np.nonzero(np.any(np.diff(h, axis=0) != 0, axis=1))[0]
    t = columns["time"]
    if len(changes):
        return min(t[changes[-1]] + 1.0, t[-1])
    q = np.column_stack([columns[f"q{i}"] for i in range(4)])
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    tilt_cosine = q[:, 0] ** 2 - q[:, 1] ** 2 - q[:, 2] ** 2 + q[:, 3] ** 2  # Q(q)[2][2]: body z . earth z
    return t[int(np.argmin(tilt_cosine))]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", help="a trajectory.csv")
    parser.add_argument("--out", help="the GIF (default: flight.gif next to the CSV)")
    parser.add_argument("--arm-length", type=float, default=0.3, help="m, the FMU's arm_length (default 0.3)")
    parser.add_argument("--scale", type=float, help="enlargement of the drawn airframe (default: from the path)")
    parser.add_argument("--title", default="")
    parser.add_argument("--still", help="also save one frame as this PNG")
    parser.add_argument("--still-time", type=float, help="s, the still's time (default: after a rotor loss, "
                        "else at the largest tilt)")
    args = parser.parse_args()
    columns = read_trajectory(args.csv)
    out = pathlib.Path(args.out) if args.out else pathlib.Path(args.csv).with_name("flight.gif")
    started = time.perf_counter()
    frames, speed, scale = animate(columns, out, args.arm_length, args.scale, args.title)
    print(f"wrote {out}: {frames} frames, played x{speed:.2g}, airframe x{scale:g}, "
          f"{out.stat().st_size / 1e6:.2f} MB in {time.perf_counter() - started:.1f} s")
    if args.still:
        at = default_still_time(columns) if args.still_time is None else args.still_time
        still(columns, args.still, at, args.arm_length, args.scale, args.title)
        print(f"wrote {args.still} (t = {at:g} s)")


if __name__ == "__main__":
    main()
