//! `documentation/index.html` of the FMU, generated from the model description
//! so that the variable list is always the binary's.

use hexacopter::variables::model_description;
use model_description::{ScalarVariable, VariableType};

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn row(v: &ScalarVariable) -> String {
    let (kind, unit, display, start) = match &v.kind {
        VariableType::Real(r) => (
            "Real",
            r.unit.clone().unwrap_or_default(),
            r.display_unit.clone().unwrap_or_default(),
            r.start.map(|s| s.to_string()).unwrap_or_default(),
        ),
        VariableType::Integer(i) => (
            "Integer",
            String::new(),
            String::new(),
            i.start.map(|s| s.to_string()).unwrap_or_default(),
        ),
        VariableType::Boolean(b) => (
            "Boolean",
            String::new(),
            String::new(),
            b.start.map(|s| s.to_string()).unwrap_or_default(),
        ),
        _ => ("", String::new(), String::new(), String::new()),
    };
    let causality = v.causality.map(|c| format!("{c:?}")).unwrap_or_default();
    format!(
        "<tr><td><code>{}</code></td><td>{}</td><td>{kind}</td><td>{causality}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
        escape(&v.name),
        v.value_reference,
        escape(&unit),
        escape(&display),
        escape(&start),
        escape(v.description.as_deref().unwrap_or("")),
    )
}

const BODY: &str = r#"
<h2>What it models</h2>
<p>A hexacopter after Le &amp; Nam, <i>A study on the modeling of a hexacopter</i> (2015), with the
corrections of the project's <code>docs/conventions.md</code>: a 13-state quaternion Newton-Euler rigid
body, six fixed-pitch rotors with thrust <code>T_i = C_T w_i^2</code> and drag torque
<code>C_tau w_i^2</code>, the rotors' gyroscopic effect, and flat ground at z = 0. Rotor speeds are
held constant over a communication step and integrated with classical RK4 in sub-steps of at most
<code>integrator_max_step</code>.</p>

<h2>Frames and motor layout</h2>
<p>Earth frame: z up, gravity (0, 0, -g). Body frame FLU: x forward, y left, z up. Attitude: unit
quaternion (q0, q1, q2, q3), scalar first, body to earth. Euler angles are ZYX (yaw, pitch, roll) outputs only:
positive pitch accelerates toward +x, positive roll toward -y.</p>
<pre>
                 x (forward)
                 ^
         6 (CW)  |  1 (CCW)        motor i at azimuth a_i from +x toward +y:
            \    |    /            1: -30, 2: -90, 3: -150, 4: 150, 5: 90, 6: 30 deg
             \   |   /             spin seen from above:
   y &lt;-- 5 (CCW)--+--2 (CW)          CCW (s = +1): 1, 3, 5   CW (s = -1): 2, 4, 6
             /       \
            /         \
         4 (CW)     3 (CCW)        arm length l from the centre of gravity
</pre>

<h2>Equations</h2>
<pre>
T         = C_T sum w_i^2                                                  (17)
tau_roll  = l C_T (-w2^2 + w5^2 + (-w1^2 - w3^2 + w4^2 + w6^2)/2)          (18)
tau_pitch = l C_T (sqrt3/2)(-w1^2 + w3^2 + w4^2 - w6^2)                    (19)
tau_yaw   = C_tau (-w1^2 + w2^2 - w3^2 + w4^2 - w5^2 + w6^2)               (21)
d(xi)/dt  = v
m dv/dt   = (0, 0, -m g) + Q(q) (0, 0, T)                                  (24), (26)
dq/dt     = 1/2 q (x) (0, nu)                                              (12)-(14)
J dnu/dt  = tau - nu x (J nu) + J_r w_r (q, -p, 0),  w_r = -w1 + w2 - w3 + w4 - w5 + w6
</pre>
<p>The gyroscopic term has the sign that conserves angular momentum; the paper's eqs. (28)-(29) have the
opposite sign, which does not.</p>

<h2>Ground contact</h2>
<p>A rigid, perfectly inelastic ground at z = 0 (parameter <code>ground_contact</code>). It holds the vehicle
at rest while the vertical thrust does not exceed the weight; the vehicle lifts off as soon as it does. A
touchdown sets the velocity and body rates to zero.</p>

<h2>Capabilities</h2>
<p>Co-Simulation, any communication step size; no asynchronous steps; no FMU state; no directional
derivatives. Errors (unknown value references, non-finite inputs, writing outputs, calls in the wrong
state, invalid parameters) return fmi2Error, change nothing, and are logged naming the function, the
variable and the reason.</p>
"#;

/// The HTML page.
pub fn index_html() -> String {
    let md = model_description();
    let rows: String = md.model_variables.variables.iter().map(row).collect();
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{name} FMU</title>\n\
         <style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}td,th{{padding:2px 8px;\
         border-bottom:1px solid #ddd;text-align:left}}pre{{background:#f6f6f6;padding:1em}}</style></head>\n\
         <body>\n<h1>{name} FMU {version}</h1>\n<p>{description}</p>\n{BODY}\n<h2>Variables</h2>\n<table>\n\
         <tr><th>name</th><th>VR</th><th>type</th><th>causality</th><th>unit</th><th>display unit</th>\
         <th>start</th><th>description</th></tr>\n{rows}</table>\n<p>GUID {guid}</p>\n</body>\n</html>\n",
        name = escape(&md.model_name),
        version = escape(md.version.as_deref().unwrap_or("")),
        description = escape(md.description.as_deref().unwrap_or("")),
        guid = escape(&md.guid),
    )
}
