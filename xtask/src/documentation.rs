//! The FMU's `documentation/index.html` and the generated parts of
//! `docs/interface.md`. Both are made from the model description the binary
//! ships and from [`CAPABILITIES`], the list the model description's
//! capability flags are built from, so neither can say something the FMU
//! does not declare. The tests below fail when `docs/interface.md` is behind
//! the code.

use hexacopter_core::fmus::controller::Controller;
use hexacopter_core::fmus::hexacopter::CAPABILITIES;
use hexacopter_core::fmus::wind::WindField;
use hexacopter_core::simulator::Simulator;
use hexacopter_core::variables::model_description;
use hexacopter_core::variables::Interfaces;
use hexacopter_core::variables::{Capability, FmuModel};
use model_description::{
    format_f64, Causality, FmiModelDescription, ScalarVariable, Variability, VariableType,
};

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// One table cell; names are shown as code.
enum Cell {
    Code(String),
    Text(String),
}

/// A table rendered to Markdown for `docs/` and to HTML for the FMU, so the
/// two show the same rows.
struct Table {
    /// The HTML `id`, by which tests find the table.
    id: &'static str,
    header: &'static [&'static str],
    rows: Vec<Vec<Cell>>,
}

impl Table {
    // The Markdown side runs only in the tests, which check docs/interface.md
    // and, with HEXACOPTER_UPDATE_DOCS=1, rewrite it.
    #[cfg(test)]
    fn markdown(&self) -> String {
        let line = |cells: Vec<String>| format!("| {} |\n", cells.join(" | "));
        let mut out = line(self.header.iter().map(|h| h.to_string()).collect());
        out += &line(self.header.iter().map(|_| "---".to_string()).collect());
        for row in &self.rows {
            out += &line(
                row.iter()
                    .map(|cell| match cell {
                        Cell::Code(text) if text.is_empty() => String::new(),
                        Cell::Code(text) => format!("`{text}`"),
                        Cell::Text(text) => text.replace('|', "\\|"),
                    })
                    .collect(),
            );
        }
        out
    }

    fn html(&self) -> String {
        let mut out = format!("<table id=\"{}\">\n<tr>", self.id);
        for h in self.header {
            out += &format!("<th>{}</th>", escape(h));
        }
        out += "</tr>\n";
        for row in &self.rows {
            out += "<tr>";
            for cell in row {
                out += &match cell {
                    Cell::Code(text) if text.is_empty() => "<td></td>".to_string(),
                    Cell::Code(text) => format!("<td><code>{}</code></td>", escape(text)),
                    Cell::Text(text) => format!("<td>{}</td>", escape(text)),
                };
            }
            out += "</tr>\n";
        }
        out + "</table>\n"
    }
}

/// Shown for a flag that one of the two elements does not have.
const NOT_A_FLAG: &str = "n/a";

/// One row per flag name; a flag declared for both interfaces with different
/// values would be two entries of [`CAPABILITIES`] and shows both values.
fn capability_table(capabilities: &[Capability]) -> Table {
    let mut names: Vec<&str> = Vec::new();
    for c in capabilities {
        if !names.contains(&c.flag) {
            names.push(c.flag);
        }
    }
    let value = |flag: &str, applies: fn(Interfaces) -> bool| {
        capabilities
            .iter()
            .find(|c| c.flag == flag && applies(c.interfaces))
            .map_or(NOT_A_FLAG.to_string(), |c| c.value.to_string())
    };
    let rows = names
        .iter()
        .map(|&flag| {
            let meanings: Vec<&str> = capabilities
                .iter()
                .filter(|c| c.flag == flag)
                .map(|c| c.meaning)
                .collect();
            vec![
                Cell::Code(flag.to_string()),
                Cell::Text(value(flag, Interfaces::model_exchange)),
                Cell::Text(value(flag, Interfaces::co_simulation)),
                Cell::Text(meanings.join(" ")),
            ]
        })
        .collect();
    Table {
        id: "capabilities",
        header: &["flag", "Model Exchange", "Co-Simulation", "what it means here"],
        rows,
    }
}

/// The continuous states in the order of the state vector (the order of
/// `ModelStructure/Derivatives`), each with its derivative and nominal value.
fn state_table(md: &FmiModelDescription) -> Table {
    let variables = &md.model_variables.variables;
    let nominals = Simulator::default().nominals_of_continuous_states();
    let rows = md
        .model_structure
        .derivatives
        .iter()
        .enumerate()
        .map(|(k, unknown)| {
            let derivative = &variables[unknown.index as usize - 1];
            let VariableType::Real(real) = &derivative.kind else {
                unreachable!("derivatives are Real")
            };
            let state = &variables[real.derivative.expect("a derivative names its state") as usize - 1];
            vec![
                Cell::Text(k.to_string()),
                Cell::Code(state.name.clone()),
                Cell::Code(derivative.name.clone()),
                Cell::Text(unit_of(state)),
                Cell::Text(nominals.get(k).map(|n| format_f64(*n)).unwrap_or_default()),
            ]
        })
        .collect();
    Table {
        id: "states",
        header: &["k", "state", "derivative", "unit", "nominal"],
        rows,
    }
}

fn log_category_table(md: &FmiModelDescription) -> Table {
    let categories = md.log_categories.as_ref().map_or(&[][..], |c| &c.categories);
    Table {
        id: "log-categories",
        header: &["category", "what it holds"],
        rows: categories
            .iter()
            .map(|c| {
                vec![
                    Cell::Code(c.name.clone()),
                    Cell::Text(c.description.clone().unwrap_or_default()),
                ]
            })
            .collect(),
    }
}

/// The causality as the XML writes it.
fn causality_name(c: Option<Causality>) -> &'static str {
    match c {
        Some(Causality::Parameter) => "parameter",
        Some(Causality::CalculatedParameter) => "calculatedParameter",
        Some(Causality::Input) => "input",
        Some(Causality::Output) => "output",
        Some(Causality::Local) | None => "local",
        Some(Causality::Independent) => "independent",
    }
}

/// The variability as the XML writes it.
fn variability_name(v: Option<Variability>) -> &'static str {
    match v {
        Some(Variability::Constant) => "constant",
        Some(Variability::Fixed) => "fixed",
        Some(Variability::Tunable) => "tunable",
        Some(Variability::Discrete) => "discrete",
        Some(Variability::Continuous) | None => "continuous",
    }
}

fn unit_of(v: &ScalarVariable) -> String {
    match &v.kind {
        VariableType::Real(r) => r.unit.clone().unwrap_or_default(),
        _ => String::new(),
    }
}

/// Type, display unit, start and admissible range, as the XML has them.
fn attributes(v: &ScalarVariable) -> (&'static str, String, String, String) {
    let range = |min: Option<String>, max: Option<String>| match (min, max) {
        (Some(min), Some(max)) => format!("[{min}, {max}]"),
        (Some(min), None) => format!(">= {min}"),
        (None, Some(max)) => format!("<= {max}"),
        (None, None) => String::new(),
    };
    match &v.kind {
        VariableType::Real(r) => (
            "Real",
            r.display_unit.clone().unwrap_or_default(),
            r.start.map(format_f64).unwrap_or_default(),
            range(r.min.map(format_f64), r.max.map(format_f64)),
        ),
        VariableType::Integer(i) => (
            "Integer",
            String::new(),
            i.start.map(|s| s.to_string()).unwrap_or_default(),
            range(i.min.map(|m| m.to_string()), i.max.map(|m| m.to_string())),
        ),
        VariableType::Boolean(b) => (
            "Boolean",
            String::new(),
            b.start.map(|s| s.to_string()).unwrap_or_default(),
            String::new(),
        ),
        VariableType::String(_) => ("String", String::new(), String::new(), String::new()),
        VariableType::Enumeration(_) => ("Enumeration", String::new(), String::new(), String::new()),
    }
}

/// The variables of one causality (all of them for `None`), in model-description order.
fn variable_table(md: &FmiModelDescription, id: &'static str, causality: Option<Causality>) -> Table {
    let rows = md
        .model_variables
        .variables
        .iter()
        .filter(|v| causality.is_none() || v.causality == causality)
        .map(|v| {
            let (kind, display, start, range) = attributes(v);
            vec![
                Cell::Code(v.name.clone()),
                Cell::Text(causality_name(v.causality).into()),
                Cell::Text(variability_name(v.variability).into()),
                Cell::Text(kind.into()),
                Cell::Text(v.value_reference.to_string()),
                Cell::Text(unit_of(v)),
                Cell::Text(display),
                Cell::Text(start),
                Cell::Text(range),
                Cell::Text(v.description.clone().unwrap_or_default()),
            ]
        })
        .collect();
    Table {
        id,
        header: &[
            "name",
            "causality",
            "variability",
            "type",
            "VR",
            "unit",
            "display unit",
            "start",
            "range",
            "description",
        ],
        rows,
    }
}

/// The generated blocks of `docs/interface.md`, by the name in their markers.
#[cfg(test)]
pub fn interface_md_blocks() -> Vec<(&'static str, String)> {
    let md = model_description::<Simulator>();
    vec![
        (
            "inputs",
            variable_table(&md, "inputs", Some(Causality::Input)).markdown(),
        ),
        (
            "outputs",
            variable_table(&md, "outputs", Some(Causality::Output)).markdown(),
        ),
        (
            "parameters",
            variable_table(&md, "parameters", Some(Causality::Parameter)).markdown(),
        ),
        (
            "state-derivatives",
            variable_table(&md, "locals", Some(Causality::Local)).markdown(),
        ),
        ("capabilities", capability_table(CAPABILITIES).markdown()),
        ("states", state_table(&md).markdown()),
        ("log-categories", log_category_table(&md).markdown()),
    ]
}

#[cfg(test)]
fn begin_marker(name: &str) -> String {
    format!("<!-- BEGIN GENERATED {name} -->")
}

#[cfg(test)]
fn end_marker(name: &str) -> String {
    format!("<!-- END GENERATED {name} -->")
}

/// `text` with the content between each block's markers replaced by the
/// block; an error names a block whose markers are missing.
#[cfg(test)]
pub fn regenerate(text: &str, blocks: &[(&str, String)]) -> Result<String, String> {
    let mut out = text.to_string();
    for (name, content) in blocks {
        let (begin, end) = (begin_marker(name), end_marker(name));
        let start = out.find(&begin).ok_or_else(|| format!("no `{begin}` marker"))? + begin.len();
        let stop = start
            + out[start..]
                .find(&end)
                .ok_or_else(|| format!("no `{end}` marker after `{begin}`"))?;
        out.replace_range(start..stop, &format!("\n{content}"));
    }
    Ok(out)
}

const MODEL: &str = r#"
<h2>What it models</h2>
<p>A hexacopter after Le &amp; Nam, <i>A study on the modeling of a hexacopter</i> (2015), with the
corrections listed in the project's <code>docs/departures-from-the-paper.md</code>: a quaternion
Newton-Euler rigid body, six fixed-pitch rotors with thrust <code>T_i = C_T w_i^2</code> and drag torque
<code>C_tau w_i^2</code>, the rotors' gyroscopic effect, rotor speeds clamped to
<code>[0, motor_speed_max]</code>, and flat ground at z = 0. An optional cascaded PID controller (paper
section 4) flies it from attitude or position set points. Beyond the paper, each off by default so that
the defaults are the paper's model: motor lag (the rotor speeds become states), quadratic body drag and
rotor drag in a wind input, external force and torque inputs, rotor health inputs (a lost rotor), and an
IMU with a seeded noise model. See <code>docs/conventions.md</code> for the equations.</p>

<h2>Interfaces</h2>
<p>One binary offers both FMI 2.0 interfaces:</p>
<ul>
<li><b>Co-Simulation</b>: <code>fmi2DoStep</code> integrates with classical RK4 in sub-steps of at most
<code>integrator_max_step</code> (default 1 ms), the rotor speed commands held over each communication
step.</li>
<li><b>Model Exchange</b>: the importer's integrator owns the 19 continuous states (below: the rigid
body's 13 and the six rotor speeds, inert without motor lag); the controller's and the IMU's samples
are time events and the ground contact is a state event.</li>
</ul>
<p>Both can save, restore and serialize the FMU state and give exact directional derivatives; the
capability flags below are generated from the same list as the model description's.</p>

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

<h2>Control modes</h2>
<table id="control-modes">
<tr><th><code>control_mode</code></th><th>inputs used</th><th>what runs</th></tr>
<tr><td>0 (default)</td><td><code>motor_speed_cmd[1..6]</code></td><td>nothing: the speeds are clamped and applied</td></tr>
<tr><td>1</td><td><code>roll_ref</code>, <code>pitch_ref</code>, <code>yaw_ref</code>, <code>z_ref</code></td><td>attitude PIDs and the altitude cascade (paper 4.1)</td></tr>
<tr><td>2</td><td><code>x_ref</code>, <code>y_ref</code>, <code>z_ref</code>, <code>yaw_ref</code></td><td>position, velocity and attitude cascade (paper 4.2)</td></tr>
</table>
<p>The controller samples every <code>control_period</code> (default 1 ms) on its own clock, whatever the
communication step.</p>
"#;

const ERRORS: &str = r#"
<p>Errors (unknown value references, non-finite values, writing outputs or fixed parameters after
initialization, calls in the wrong state, invalid parameters) return fmi2Error, change nothing, and are
logged naming the function, the variable and the reason. A caught panic is fmi2Fatal.</p>
"#;

/// The HTML page.
pub fn index_html() -> String {
    let md = model_description::<Simulator>();
    let states = state_table(&md).html();
    let model_exchange = format!(
        "<h2>Model Exchange</h2>\n<p>{count} continuous states, in this order, with their derivatives and the \
         nominal values that <code>fmi2GetNominalsOfContinuousStates</code> returns:</p>\n{states}\
         <p>numberOfEventIndicators = {indicators}: the ground. While flying the indicator is z (a touchdown \
         when it crosses zero downward); while resting it is the weight minus the vertical thrust (a lift-off \
         when it crosses zero); constant 1 without ground. In control modes 1 and 2 the controller's samples \
         are time events (<code>nextEventTime</code>); in mode 0 the rotor speeds follow the inputs directly. \
         Event iterations renormalize the quaternion.</p>\n",
        count = md.model_structure.derivatives.len(),
        indicators = md.number_of_event_indicators.unwrap_or(0),
    );
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{name} FMU</title>\n\
         <style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}td,th{{padding:2px 8px;\
         border-bottom:1px solid #ddd;text-align:left}}pre{{background:#f6f6f6;padding:1em}}</style></head>\n\
         <body>\n<h1>{name} FMU {version}</h1>\n<p>{description}</p>\n{MODEL}\n<h2>Capabilities</h2>\n\
         {capabilities}{ERRORS}\n{model_exchange}\n<h2>Log categories</h2>\n{categories}\n<h2>Variables</h2>\n\
         {variables}<p>GUID {guid}</p>\n</body>\n</html>\n",
        name = escape(&md.model_name),
        version = escape(md.version.as_deref().unwrap_or("")),
        description = escape(md.description.as_deref().unwrap_or("")),
        capabilities = capability_table(CAPABILITIES).html(),
        categories = log_category_table(&md).html(),
        variables = variable_table(&md, "variables", None).html(),
        guid = escape(&md.guid),
    )
}

/// The page of a Co-Simulation FMU beside the hexacopter: what it is, its
/// capabilities, log categories and variables, from its model description.
fn co_simulation_html<M: FmuModel>(about: &str) -> String {
    let md = model_description::<M>();
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{name} FMU</title>\n\
         <style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}td,th{{padding:2px 8px;\
         border-bottom:1px solid #ddd;text-align:left}}</style></head>\n\
         <body>\n<h1>{name} FMU {version}</h1>\n<p>{description}</p>\n{about}\n<h2>Capabilities</h2>\n\
         {capabilities}{ERRORS}\n<h2>Log categories</h2>\n{categories}\n<h2>Variables</h2>\n\
         {variables}<p>GUID {guid}</p>\n</body>\n</html>\n",
        name = escape(&md.model_name),
        version = escape(md.version.as_deref().unwrap_or("")),
        description = escape(md.description.as_deref().unwrap_or("")),
        capabilities = capability_table(M::INFO.capabilities).html(),
        categories = log_category_table(&md).html(),
        variables = variable_table(&md, "variables", None).html(),
        guid = escape(&md.guid),
    )
}

/// The controller FMU's page.
pub fn controller_html() -> String {
    co_simulation_html::<Controller>(
        "<p>The cascaded PID of the Hexacopter FMU's control modes 1 and 2 (the same code), as a Co-Simulation \
         FMU of its own: its inputs are the vehicle's measured state, named as the Hexacopter FMU's outputs \
         (x, y, z, vx, vy, vz, roll, pitch, yaw, p, q, r), the set points and the rotor health; its outputs \
         the rotor speed commands motor_speed_cmd[1..6], named as the Hexacopter FMU's inputs. It samples \
         every control_period on its own clock, whatever the communication step, and holds its commands in \
         between. Its parameters are the Hexacopter FMU's, under the same names: the gains and limits, and \
         the airframe values its allocation needs (mass, g, arm_length, C_T, C_tau, motor_speed_max). See \
         the project's docs/interface.md and docs/conventions.md.</p>",
    )
}

/// The wind FMU's page.
pub fn wind_html() -> String {
    co_simulation_html::<WindField>(
        "<p>A wind field for the Hexacopter FMU's wind_x, wind_y, wind_z inputs (earth frame, z up, m/s): a \
         mean wind from mean_wind_direction (an angle from earth +x toward +y), an optional (1 - cos) gust, \
         and Dryden turbulence after MIL-F-8785C at low altitude, whose intensities follow turbulence_w20 \
         (the wind at 6 m: light 7.7, moderate 15.4, severe 23.2 m/s) and whose length scales follow the \
         vehicle's altitude, the input z. The filters take the mean wind speed (at least \
         turbulence_airspeed_min) as the speed at which the frozen turbulence passes a hovering vehicle. \
         Seeded: the same seed gives the same wind, bit for bit, and the FMU state holds the generator.</p>",
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexacopter_core::variables::{Access, FmuModel};
    use model_description::FlagValue;

    const UPDATE: &str = "HEXACOPTER_UPDATE_DOCS";

    fn interface_md_path() -> std::path::PathBuf {
        crate::root().join("docs/interface.md")
    }

    /// `docs/interface.md`'s generated blocks are what the code generates now.
    /// With HEXACOPTER_UPDATE_DOCS=1 the file is rewritten instead.
    #[test]
    fn interface_md_is_up_to_date() {
        let path = interface_md_path();
        let text = std::fs::read_to_string(&path).expect("docs/interface.md exists");
        let current = regenerate(&text, &interface_md_blocks()).expect("every block has its markers");
        if current == text {
            return;
        }
        if std::env::var(UPDATE).as_deref() == Ok("1") {
            std::fs::write(&path, current).expect("docs/interface.md is writable");
            eprintln!("rewrote {}", path.display());
            return;
        }
        panic!(
            "docs/interface.md is behind the variable table or the capability list: run \
             `{UPDATE}=1 cargo test -p xtask interface_md` and commit the result"
        );
    }

    /// Checked from the variable table itself, not from the generator: every
    /// variable has a row with its causality, type and unit.
    #[test]
    fn interface_md_lists_every_variable_with_causality_and_unit() {
        let text = std::fs::read_to_string(interface_md_path()).expect("docs/interface.md exists");
        // Only the variable tables: prose and other tables may name a variable too.
        let mut in_table = false;
        let mut lines = Vec::new();
        for line in text.lines() {
            if let Some(name) = line.strip_prefix("<!-- BEGIN GENERATED ") {
                in_table = [
                    "inputs -->",
                    "outputs -->",
                    "parameters -->",
                    "state-derivatives -->",
                ]
                .contains(&name);
            } else if line.starts_with("<!-- END GENERATED ") {
                in_table = false;
            } else if in_table {
                lines.push(line);
            }
        }
        for v in Simulator::variables() {
            let prefix = format!("| `{}` |", v.name);
            let rows: Vec<_> = lines.iter().filter(|line| line.starts_with(&prefix)).collect();
            assert_eq!(rows.len(), 1, "docs/interface.md lists {} once", v.name);
            let row = rows[0];
            let cells: Vec<&str> = row.split(" | ").map(str::trim).collect();
            let causality = format!("{:?}", v.causality).to_lowercase();
            let (kind, unit) = match v.access {
                Access::Real { .. } => ("Real", v.unit),
                Access::Integer { .. } => ("Integer", ""),
                Access::Boolean { .. } => ("Boolean", ""),
            };
            assert_eq!(cells[1], causality, "causality of {}", v.name);
            assert_eq!(cells[3], kind, "type of {}", v.name);
            assert_eq!(cells[5], unit, "unit of {}", v.name);
            assert_eq!(
                cells[6],
                v.display_unit.unwrap_or(""),
                "display unit of {}",
                v.name
            );
        }
    }

    /// `name="value"` attributes of the first `<element .../>` in `xml`.
    fn xml_attributes(xml: &str, element: &str) -> Vec<(String, String)> {
        let start = xml.find(&format!("<{element} ")).expect("element present") + element.len() + 2;
        let end = start + xml[start..].find("/>").expect("an empty element");
        let mut rest = &xml[start..end];
        let mut pairs = Vec::new();
        while let Some(eq) = rest.find("=\"") {
            let close = eq + 2 + rest[eq + 2..].find('"').expect("closing quote");
            pairs.push((rest[..eq].trim().to_string(), rest[eq + 2..close].to_string()));
            rest = &rest[close + 1..];
        }
        pairs
    }

    /// The cells of the rows of the HTML table with `id`, tags stripped.
    fn html_rows(html: &str, id: &str) -> Vec<Vec<String>> {
        let start = html.find(&format!("<table id=\"{id}\">")).expect("table present");
        let end = start + html[start..].find("</table>").expect("table closed");
        html[start..end]
            .split("<tr>")
            .skip(2)
            .map(|row| {
                row.split("<td>")
                    .skip(1)
                    .map(|cell| {
                        let cell = cell.split("</td>").next().unwrap_or_default();
                        cell.replace("<code>", "").replace("</code>", "")
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn html_shows_every_capability_flag_of_the_xml_with_its_value() {
        let xml = hexacopter_core::variables::model_description_xml::<Simulator>();
        let html = index_html();
        let rows = html_rows(&html, "capabilities");
        for (element, column) in [("ModelExchange", 1), ("CoSimulation", 2)] {
            let flags = xml_attributes(&xml, element);
            let flags: Vec<_> = flags
                .iter()
                .filter(|(name, _)| name != "modelIdentifier")
                .collect();
            assert!(!flags.is_empty(), "{element} declares flags");
            for (name, value) in flags {
                let row = rows
                    .iter()
                    .find(|row| &row[0] == name)
                    .unwrap_or_else(|| panic!("documentation/index.html does not show {element} {name}"));
                assert_eq!(
                    &row[column], value,
                    "{element} {name} in documentation/index.html"
                );
            }
        }
        // And nothing the XML does not declare.
        for row in &rows {
            for (element, column) in [("ModelExchange", 1), ("CoSimulation", 2)] {
                let declared = xml_attributes(&xml, element)
                    .into_iter()
                    .find(|(n, _)| *n == row[0]);
                match declared {
                    Some((_, value)) => assert_eq!(row[column], value),
                    None => assert_eq!(row[column], NOT_A_FLAG, "{} for {element}", row[0]),
                }
            }
        }
    }

    #[test]
    fn html_describes_both_interfaces_and_the_model_exchange_states() {
        let html = index_html();
        assert!(html.contains("<b>Co-Simulation</b>"));
        assert!(html.contains("<b>Model Exchange</b>"));
        assert!(html.contains("<h2>Model Exchange</h2>"));
        assert!(!html.contains("no FMU state"));
        assert!(!html.contains("no directional derivatives"));
        let states: Vec<String> = html_rows(&html, "states")
            .into_iter()
            .map(|row| row[1].clone())
            .collect();
        let rotors = (1..=6).map(|i| format!("motor_state[{i}]"));
        let expected: Vec<String> = [
            "x", "y", "z", "vx", "vy", "vz", "q0", "q1", "q2", "q3", "p", "q", "r",
        ]
        .into_iter()
        .map(String::from)
        .chain(rotors)
        .collect();
        assert_eq!(states, expected);
        let md = model_description::<Simulator>();
        let indicators = md.number_of_event_indicators.expect("declared");
        assert!(html.contains(&format!("numberOfEventIndicators = {indicators}")));
    }

    #[test]
    fn flag_values_print_as_the_xml_writes_them() {
        assert_eq!(FlagValue::Bool(true).to_string(), "true");
        assert_eq!(FlagValue::Count(1).to_string(), "1");
    }

    #[test]
    fn regenerate_replaces_only_between_markers_and_names_a_missing_one() {
        let text = "a\n<!-- BEGIN GENERATED t -->\nold\n<!-- END GENERATED t -->\nb\n";
        let out = regenerate(text, &[("t", "new\n".to_string())]).unwrap();
        assert_eq!(
            out,
            "a\n<!-- BEGIN GENERATED t -->\nnew\n<!-- END GENERATED t -->\nb\n"
        );
        assert_eq!(regenerate(&out, &[("t", "new\n".to_string())]).unwrap(), out);
        let missing = regenerate(text, &[("u", String::new())]).unwrap_err();
        assert!(missing.contains("BEGIN GENERATED u"), "{missing}");
    }
}
