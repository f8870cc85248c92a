"""The paper's design of each attitude loop, and how far the rigid body may be
from it: the derivation of tests/control_common/design.rs, on the outputs of
the FMU run through fmpy with the communication step equal to the control
period (one controller sample at the start of every step).

The design of one axis: `J dnu/dt = tau`, `d(angle)/dt = nu`, under its PID
(derivative on the measured rate) sampled every dt and held:
`I_k = I_(k-1) + Ki e_k dt`, `tau_k = Kp e_k + I_k - Kd nu_k`. The rigid body
obeys the same equations plus what the design leaves out: the kinematic
coupling w (Euler rate minus body rate), the torque coupling d (this axis'
part of `-nu x (J nu) - nu x h`), the D term acting on the Euler rate (`-Kd
w_k`) and the difference a_k between the torque the rotors deliver and the one
asked for. The loop is linear, so the difference between the body's angle and
the design's at sample n is exactly the sum of the design's responses to these,
and its magnitude is at most the sum of their magnitudes (the bound below).
"""

import numpy as np

# Round-off of the angles themselves (rad): Euler extraction and quaternion
# renormalization are a few ulp of angles below pi (~1e-15 rad); 1e-12 keeps a
# 1000x margin and is below the smallest physical coupling of the paper's runs
# (~2e-11 rad, into pitch during the roll step of 4.1).
ANGLE_ROUND_OFF = 1e-12
# Rotor spins s_i of conventions.md: h = J_r sum_i s_i w_i along body z.
SPINS = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0])
AXES = ("roll", "pitch", "yaw")


def design_run(j, gains, dt, reference, angle0=0.0, rate0=0.0):
    """The design's angle at each sample (before that sample's command)."""
    kp, ki, kd = gains
    out = np.empty(len(reference))
    angle, rate, integral = angle0, rate0, 0.0
    for k, r in enumerate(reference):
        out[k] = angle
        e = r - angle
        integral += ki * e * dt
        tau = kp * e + integral - kd * rate
        angle += rate * dt + tau * dt * dt / (2.0 * j)
        rate += tau * dt / j
    return out


def couplings(axis, res, inertia, rotor_inertia):
    """Per sample k: (w_k, d_k, a_k) of `axis` from the fmpy result `res`,
    whose row k is the state at sample k and row k + 1 what that sample
    decided (the set points after the tilt limit, the rotor speeds held until
    the next sample, the torque asked and delivered)."""
    roll, pitch = res["roll"][:-1], res["pitch"][:-1]
    p, q, r = res["p"][:-1], res["q"][:-1], res["r"][:-1]
    speeds = np.stack([res[f"motor_speed[{i}]"][1:] for i in range(1, 7)], axis=1)
    h = rotor_inertia * speeds @ SPINS
    jxx, jyy, jzz = inertia
    sr, cr, sp, cp = np.sin(roll), np.cos(roll), np.sin(pitch), np.cos(pitch)
    if axis == "roll":
        w, d = (q * sr + r * cr) * sp / cp, q * r * (jyy - jzz) - q * h
    elif axis == "pitch":
        w, d = q * (cr - 1.0) - r * sr, p * r * (jzz - jxx) + p * h
    else:
        w, d = (q * sr + r * cr) / cp - r, p * q * (jxx - jyy)
    a = res[f"torque_{axis}"][1:] - res[f"torque_{axis}_cmd"][1:]
    return w, d, a


def coupling_bound(j, gains, dt, w, d, a):
    """Bound at every sample n >= 1 on |body angle - design angle| (index n - 1
    of the result; see the module doc and control_common/design.rs for the four
    terms). The sums over k < n are convolutions, done by FFT: their rounding
    (~1e-16 of the largest sum) is far inside ANGLE_ROUND_OFF."""
    kd = gains[2]
    n = len(w)
    g_a = design_run(j, gains, dt, np.zeros(n), angle0=1.0)
    g_r = design_run(j, gains, dt, np.zeros(n), rate0=1.0)
    kernels = [np.abs(dt * g_a - kd * dt / j * (g_r + 0.5 * dt * g_a)),
               np.abs(dt / j * (g_r + 0.5 * dt * g_a)),
               dt * np.abs(g_a),
               dt / j * (np.abs(g_r) + 0.5 * dt * np.abs(g_a))]
    inputs = [np.abs(w[:-1]), np.abs(a[:-1] + d[:-1]), np.abs(np.diff(w)), np.abs(np.diff(d))]
    size = 2 * n
    total = np.zeros(n - 1)
    for kernel, u in zip(kernels, inputs):
        conv = np.fft.irfft(np.fft.rfft(kernel[:n - 1], size) * np.fft.rfft(u, size), size)[:n - 1]
        total += np.maximum(conv, 0.0)
    return total


def check_against_design(axis, res, params, dt):
    """Asserts |angle - design| <= bound + round-off at every sample of `res`
    (an fmpy result at output interval dt) and returns (design, bound) at the
    samples 1 .. N - 1, with the samples' times."""
    inertia = (params["Jxx"], params["Jyy"], params["Jzz"])
    j = inertia[AXES.index(axis)]
    gains = tuple(params[f"K{x}_{axis}"] for x in ("p", "i", "d"))
    reference = res[f"{axis}_cmd"][1:]
    design = design_run(j, gains, dt, reference)
    w, d, a = couplings(axis, res, inertia, params["J_r"])
    bound = coupling_bound(j, gains, dt, w, d, a)
    angle = res[axis][1:-1]
    deviation = np.abs(angle - design[1:])
    worst = int(np.argmax(deviation - bound))
    assert np.all(deviation <= bound + ANGLE_ROUND_OFF), (
        f"{axis} at t = {res['time'][1 + worst]}: {deviation[worst]:e} rad from its design, bound {bound[worst]:e}")
    return res["time"][1:-1], design[1:], bound
