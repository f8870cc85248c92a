//! Each FMU's `documentation/index.html` and the generated tables of its page
//! in `docs/` (`interface.md` for the hexacopter, `controller.md`, `wind.md`,
//! `estimator.md`, `battery.md`).
//! All are made by the same functions from the model description the binary
//! ships and from the capability list its flags are built from
//! (`FmuInfo::capabilities`), so none can say something the FMU does not
//! declare. The tests below fail when a page of `docs/` is behind the code.

use hexacopter_core::fmus::battery::BatteryPack;
use hexacopter_core::fmus::controller::Controller;
use hexacopter_core::fmus::estimator::Estimator;
use hexacopter_core::fmus::wind::WindField;
use hexacopter_core::simulator::Simulator;
use hexacopter_core::variables::model_description;
use hexacopter_core::variables::Interfaces;
use hexacopter_core::variables::{declared, Capability, FmuModel};
use model_description::{
    format_f64, Causality, FmiModelDescription, FmiVersion, ScalarVariable, Variability, VariableType,
};

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// One table cell; names are shown as code.
enum Cell {
    Code(String),
    /// Several names, each as code, separated by commas.
    Codes(Vec<String>),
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
                        Cell::Codes(names) => names
                            .iter()
                            .map(|n| format!("`{n}`"))
                            .collect::<Vec<_>>()
                            .join(", "),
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
                    Cell::Codes(names) => format!(
                        "<td>{}</td>",
                        names
                            .iter()
                            .map(|n| format!("<code>{}</code>", escape(n)))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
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

/// The capability table of `version`: one row per flag name, as that version
/// names it; a flag declared for both interfaces with different values would be
/// two entries of the capability list and shows both values.
fn capability_table(capabilities: &[Capability], version: FmiVersion) -> Table {
    let flags = declared(capabilities, version);
    let mut names: Vec<&str> = Vec::new();
    for f in &flags {
        if !names.contains(&f.name) {
            names.push(f.name);
        }
    }
    let value = |flag: &str, applies: fn(Interfaces) -> bool| {
        flags
            .iter()
            .find(|f| f.name == flag && applies(f.interfaces))
            .map_or(NOT_A_FLAG.to_string(), |f| f.value.to_string())
    };
    let rows = names
        .iter()
        .map(|&flag| {
            let meanings: Vec<&str> = flags
                .iter()
                .filter(|f| f.name == flag)
                .map(|f| f.meaning)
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
        id: capability_block(version),
        header: &["flag", "Model Exchange", "Co-Simulation", "what it means here"],
        rows,
    }
}

/// The HTML id and the `docs/` block name of `version`'s capability table.
fn capability_block(version: FmiVersion) -> &'static str {
    match version {
        FmiVersion::V2_0 => "capabilities",
        FmiVersion::V3_0 => "capabilities-fmi3",
    }
}

/// The FMI versions a capability list declares flags in: those the FMU is
/// offered as.
fn versions_of(capabilities: &[Capability]) -> Vec<FmiVersion> {
    FmiVersion::ALL
        .into_iter()
        .filter(|&v| !declared(capabilities, v).is_empty())
        .collect()
}

/// The archive of `version` beside `target/fmu/`, and its binaries' folder.
fn archive_of(version: FmiVersion, identifier: &str) -> String {
    match version {
        FmiVersion::V2_0 => format!("{identifier}.fmu (binaries/linux64)"),
        FmiVersion::V3_0 => format!("fmi3/{identifier}.fmu (binaries/x86_64-linux)"),
    }
}

/// The Capabilities section of an FMU's page: the versions it is offered as,
/// then each version's flags.
fn capabilities_html(capabilities: &[Capability], identifier: &str) -> String {
    let versions = versions_of(capabilities);
    let offered: Vec<String> = versions
        .iter()
        .map(|&v| format!("FMI {v} as <code>{}</code>", escape(&archive_of(v, identifier))))
        .collect();
    let mut out = format!(
        "<h2>Capabilities</h2>\n<p>Offered as {}: the same binary, variable table and GUID \
         (<code>instantiationToken</code> in FMI 3.0), every variable under the same name and with the same \
         value reference, except that FMI 3.0, whose value references are unique across types, adds 1000 to \
         those of the Integer (Int32) variables and 2000 to those of the Boolean ones.</p>\n",
        offered.join(" and ")
    );
    for v in versions {
        out += &format!("<h3>FMI {v}</h3>\n{}", capability_table(capabilities, v).html());
    }
    out
}

/// The continuous states in the order of the state vector (the order of
/// `ModelStructure/Derivatives`), each with its derivative and nominal value.
fn state_table<M: FmuModel>(md: &FmiModelDescription) -> Table {
    let variables = &md.model_variables.variables;
    let mut nominals = vec![0.0; M::STATE_COUNT];
    M::default().nominals(&mut nominals);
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

/// Names, as cells: each as code, or "none".
fn names_cell(names: Vec<String>) -> Cell {
    if names.is_empty() {
        Cell::Text("none".into())
    } else {
        Cell::Codes(names)
    }
}

/// `ModelStructure/Outputs`: which inputs and continuous states each output
/// depends on, the outputs with the same dependencies in one row, rows in
/// the order of their first output.
fn dependency_table(md: &FmiModelDescription) -> Table {
    let variables = &md.model_variables.variables;
    let name = |index: u32| variables[index as usize - 1].name.clone();
    let states: Vec<String> = md
        .model_structure
        .derivatives
        .iter()
        .map(|unknown| match &variables[unknown.index as usize - 1].kind {
            VariableType::Real(real) => name(real.derivative.expect("a derivative names its state")),
            _ => unreachable!("derivatives are Real"),
        })
        .collect();
    // (outputs, inputs, states) of each row.
    let mut groups: Vec<(Vec<String>, Vec<String>, Vec<String>)> = Vec::new();
    for unknown in &md.model_structure.outputs {
        let known: Vec<String> = unknown.dependencies.iter().flatten().map(|&i| name(i)).collect();
        let (on_states, on_inputs): (Vec<String>, Vec<String>) =
            known.into_iter().partition(|n| states.contains(n));
        match groups
            .iter_mut()
            .find(|(_, inputs, states)| *inputs == on_inputs && *states == on_states)
        {
            Some((outputs, _, _)) => outputs.push(name(unknown.index)),
            None => groups.push((vec![name(unknown.index)], on_inputs, on_states)),
        }
    }
    let rows = groups
        .into_iter()
        .map(|(outputs, inputs, on_states)| {
            let states_cell = if !on_states.is_empty() && on_states == states {
                Cell::Text(format!("all {}", states.len()))
            } else {
                names_cell(on_states)
            };
            vec![Cell::Codes(outputs), names_cell(inputs), states_cell]
        })
        .collect();
    Table {
        id: "dependencies",
        header: &["outputs", "inputs they depend on directly", "continuous states"],
        rows,
    }
}

/// The variables of `md` that the hexacopter FMU has too, by name: how each
/// is declared here and there. Not the independent variable, which every FMU
/// has (FMI 2.0 leaves it implicit).
fn shared_table(md: &FmiModelDescription) -> Table {
    let plant = model_description::<Simulator>();
    let rows = md
        .model_variables
        .variables
        .iter()
        .filter(|v| v.causality != Some(Causality::Independent))
        .filter_map(|v| {
            let there = plant
                .model_variables
                .variables
                .iter()
                .find(|p| p.name == v.name)?;
            Some(vec![
                Cell::Code(v.name.clone()),
                Cell::Text(attributes(v).0.into()),
                Cell::Text(causality_name(v.causality).into()),
                Cell::Text(v.value_reference.to_string()),
                Cell::Text(causality_name(there.causality).into()),
                Cell::Text(there.value_reference.to_string()),
            ])
        })
        .collect();
    Table {
        id: "shared",
        header: &[
            "name",
            "type",
            "causality",
            "VR",
            "causality in Hexacopter.fmu",
            "VR in Hexacopter.fmu",
        ],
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

/// The generated blocks of model `M`'s page of `docs/`, by the name in their
/// markers: its variables by causality, output dependencies, capability
/// flags and log categories; the continuous states if it has any; and,
/// beside the hexacopter, the variables it shares with the hexacopter.
#[cfg(test)]
pub fn markdown_blocks<M: FmuModel>() -> Vec<(&'static str, String)> {
    let md = model_description::<M>();
    let variables = |id, causality| variable_table(&md, id, Some(causality)).markdown();
    let mut blocks = vec![
        ("inputs", variables("inputs", Causality::Input)),
        ("outputs", variables("outputs", Causality::Output)),
        ("parameters", variables("parameters", Causality::Parameter)),
    ];
    if md
        .model_variables
        .variables
        .iter()
        .any(|v| v.causality == Some(Causality::Local))
    {
        blocks.push(("locals", variables("locals", Causality::Local)));
    }
    blocks.push(("dependencies", dependency_table(&md).markdown()));
    blocks.push(("independent", variables("independent", Causality::Independent)));
    for version in FmiVersion::ALL {
        let table = capability_table(M::INFO.capabilities, version);
        blocks.push((capability_block(version), table.markdown()));
    }
    if !md.model_structure.derivatives.is_empty() {
        blocks.push(("states", state_table::<M>(&md).markdown()));
    }
    blocks.push(("log-categories", log_category_table(&md).markdown()));
    if M::INFO.model_identifier != Simulator::INFO.model_identifier {
        blocks.push(("shared", shared_table(&md).markdown()));
    }
    blocks
}

/// A page of `docs/` and the generated blocks it holds.
#[cfg(test)]
pub struct Page {
    /// Relative to the workspace root.
    pub path: &'static str,
    pub blocks: fn() -> Vec<(&'static str, String)>,
}

/// Every page of `docs/` with generated tables: one per FMU.
#[cfg(test)]
pub const PAGES: [Page; 5] = [
    Page {
        path: "docs/interface.md",
        blocks: markdown_blocks::<Simulator>,
    },
    Page {
        path: "docs/controller.md",
        blocks: markdown_blocks::<Controller>,
    },
    Page {
        path: "docs/wind.md",
        blocks: markdown_blocks::<WindField>,
    },
    Page {
        path: "docs/estimator.md",
        blocks: markdown_blocks::<Estimator>,
    },
    Page {
        path: "docs/battery.md",
        blocks: markdown_blocks::<BatteryPack>,
    },
];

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
rotor drag in a wind input, external force and torque inputs, rotor health inputs (a lost rotor), and
sensors with seeded noise models: an IMU, a GPS, a barometer and a magnetometer. See <code>docs/conventions.md</code> for the equations.</p>

<h2>Interfaces</h2>
<p>One binary offers both interfaces, in FMI 2.0 and in FMI 3.0:</p>
<ul>
<li><b>Co-Simulation</b>: <code>fmi2DoStep</code> (<code>fmi3DoStep</code>) integrates with classical RK4 in sub-steps of at most
<code>integrator_max_step</code> (default 1 ms), the rotor speed commands held over each communication
step.</li>
<li><b>Model Exchange</b>: the importer's integrator owns the 19 continuous states (below: the rigid
body's 13 and the six rotor speeds, inert without motor lag); the controller's and the sensors' samples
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

const DEPENDENCIES: &str = r#"
<h2>Output dependencies</h2>
<p>From <code>ModelStructure/Outputs</code>: the inputs each output depends on directly, at the same
communication point, and the continuous states it depends on. An output that depends on no input can be
fed back into any input without making an algebraic loop.</p>
"#;

const ERRORS: &str = r#"
<p>Errors (unknown value references, non-finite values, writing outputs or fixed parameters after
initialization, calls in the wrong state, invalid parameters) return fmi2Error, change nothing, and are
logged naming the function, the variable and the reason. A caught panic is fmi2Fatal.</p>
"#;

/// The HTML page.
pub fn index_html() -> String {
    let md = model_description::<Simulator>();
    let states = state_table::<Simulator>(&md).html();
    let model_exchange = format!(
        "<h2>Model Exchange</h2>\n<p>{count} continuous states, in this order, with their derivatives and the \
         nominal values that <code>fmi2GetNominalsOfContinuousStates</code> returns:</p>\n{states}\
         <p>numberOfEventIndicators = {indicators}: the ground, also the variable \
         <code>ground_event_indicator</code> (which FMI 3.0's <code>ModelStructure</code> names). While flying \
         the indicator is z (a touchdown when it crosses zero downward); while resting it is the weight minus \
         the vertical thrust (a lift-off when it crosses zero); constant 1 without ground. In control modes 1 and 2 the controller's samples \
         are time events (<code>nextEventTime</code>); in mode 0 the rotor speeds follow the inputs directly. \
         Event iterations renormalize the quaternion.</p>\n",
        count = md.model_structure.derivatives.len(),
        indicators = md.number_of_event_indicators.unwrap_or(0),
    );
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\"><title>{name} FMU</title>\n\
         <style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}td,th{{padding:2px 8px;\
         border-bottom:1px solid #ddd;text-align:left}}pre{{background:#f6f6f6;padding:1em}}</style></head>\n\
         <body>\n<h1>{name} FMU {version}</h1>\n<p>{description}</p>\n{MODEL}\n\
         {capabilities}{ERRORS}\n{model_exchange}\n<h2>Log categories</h2>\n{categories}\n<h2>Variables</h2>\n\
         {variables}{DEPENDENCIES}{dependencies}<p>GUID {guid}</p>\n</body>\n</html>\n",
        name = escape(&md.model_name),
        version = escape(md.version.as_deref().unwrap_or("")),
        description = escape(md.description.as_deref().unwrap_or("")),
        capabilities = capabilities_html(Simulator::INFO.capabilities, Simulator::INFO.model_identifier),
        categories = log_category_table(&md).html(),
        variables = variable_table(&md, "variables", None).html(),
        dependencies = dependency_table(&md).html(),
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
         <body>\n<h1>{name} FMU {version}</h1>\n<p>{description}</p>\n{about}\n\
         {capabilities}{ERRORS}\n<h2>Log categories</h2>\n{categories}\n<h2>Variables</h2>\n\
         {variables}{DEPENDENCIES}{dependencies}<h2>Shared with the Hexacopter FMU</h2>\n<p>The variables \
         that the Hexacopter FMU has under the same name, with their causality and value reference there:</p>\n\
         {shared}<p>GUID {guid}</p>\n\
         </body>\n</html>\n",
        name = escape(&md.model_name),
        version = escape(md.version.as_deref().unwrap_or("")),
        description = escape(md.description.as_deref().unwrap_or("")),
        capabilities = capabilities_html(M::INFO.capabilities, M::INFO.model_identifier),
        categories = log_category_table(&md).html(),
        variables = variable_table(&md, "variables", None).html(),
        dependencies = dependency_table(&md).html(),
        shared = shared_table(&md).html(),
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
         the project's docs/controller.md.</p>",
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
         Seeded: the same seed gives the same wind, bit for bit, and the FMU state holds the generator. See \
         the project's docs/wind.md.</p>",
    )
}

/// The estimator FMU's page.
pub fn estimator_html() -> String {
    co_simulation_html::<Estimator>(
        "<p>An error-state extended Kalman filter for the Hexacopter FMU, as a Co-Simulation FMU of its own: \
         its inputs are the Hexacopter FMU's sensor outputs under their names (accel_x .. gyro_z, gps_x .. \
         gps_vz, baro_altitude, mag_x .. mag_z, and each sensor's sample time), its outputs the estimated \
         state under the names of the controller FMU's measured-state inputs (x, y, z, vx, vy, vz, q0 .. q3, \
         roll, pitch, yaw, p, q, r), with the estimated IMU and barometer biases and the standard deviations \
         of its errors. It predicts with the IMU every imu_period on its own clock, fuses each GPS, barometer \
         and magnetometer sample once, and at each communication point outputs its estimate carried on to \
         that time. Its noise model is a set of parameters; the project's systems match them to the plant's \
         sensors. See the project's docs/estimator.md.</p>",
    )
}

/// The battery FMU's page.
pub fn battery_html() -> String {
    co_simulation_html::<BatteryPack>(
        "<p>A battery pack as a Thevenin equivalent circuit, for the Hexacopter FMU's electrical bus: cells \
         in series, each an open-circuit voltage E(s) of the state of charge s (the table \
         open_circuit_voltage_cell[1..11] at s = 0, 0.1, ..., 1, linear between its points), behind the \
         pack's series resistance and one RC pair. Its input is the current drawn (A, positive discharging), \
         held over each step; its outputs the terminal voltage cells E(s) - current series_resistance - \
         rc_voltage (which depends directly on the current input), the state of charge (ds/dt = -current / \
         (3600 capacity)), the energy delivered (the integral of voltage times current), the open-circuit \
         voltage, the RC pair's voltage and the cut-off flag, which turns 1 once the terminal voltage per \
         cell falls below cutoff_voltage and stays 1. Each step is integrated exactly for its held current. \
         Temperature is left out. The preset is the Yuneec Typhoon H's 4S 5400 mAh LiPo with the cell curve \
         and resistances of Chen and Rincon-Mora (2006), scaled. See the project's docs/battery.md.</p>",
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexacopter_core::variables::{Access, FmuModel};
    use model_description::FlagValue;

    const UPDATE: &str = "HEXACOPTER_UPDATE_DOCS";

    fn read(page: &Page) -> String {
        let path = crate::root().join(page.path);
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    }

    /// The names in the `<!-- BEGIN GENERATED name -->` markers of `text`.
    fn marker_names(text: &str) -> Vec<&str> {
        text.lines()
            .filter_map(|line| line.strip_prefix("<!-- BEGIN GENERATED ")?.strip_suffix(" -->"))
            .collect()
    }

    /// Every page's generated blocks are what the code generates now, and it
    /// has no block the code no longer generates. With
    /// HEXACOPTER_UPDATE_DOCS=1 the pages are rewritten instead.
    #[test]
    fn generated_docs_are_up_to_date() {
        let mut behind = Vec::new();
        for page in &PAGES {
            let text = read(page);
            let blocks = (page.blocks)();
            for name in marker_names(&text) {
                assert!(
                    blocks.iter().any(|(generated, _)| *generated == name),
                    "{} has a block `{name}` that nothing generates",
                    page.path
                );
            }
            let current = regenerate(&text, &blocks).unwrap_or_else(|e| panic!("{}: {e}", page.path));
            if current == text {
                continue;
            }
            if std::env::var(UPDATE).as_deref() == Ok("1") {
                let path = crate::root().join(page.path);
                std::fs::write(&path, current).expect("the page is writable");
                eprintln!("rewrote {}", path.display());
            } else {
                behind.push(page.path);
            }
        }
        assert!(
            behind.is_empty(),
            "{} behind the variable tables or the capability lists: run \
             `{UPDATE}=1 cargo test -p xtask generated_docs` and commit the result",
            behind.join(", ")
        );
    }

    /// Checked from the variable table itself, not from the generator: every
    /// variable of `M` has one row in the variable tables of its page, with
    /// its causality, type, unit and display unit.
    fn page_lists_every_variable<M: FmuModel>(page: &Page) {
        let text = read(page);
        // Only the variable tables: prose and other tables may name a variable too.
        let mut in_table = false;
        let mut lines = Vec::new();
        for line in text.lines() {
            if let Some(name) = line.strip_prefix("<!-- BEGIN GENERATED ") {
                in_table = [
                    "inputs -->",
                    "outputs -->",
                    "parameters -->",
                    "locals -->",
                    "independent -->",
                ]
                .contains(&name);
            } else if line.starts_with("<!-- END GENERATED ") {
                in_table = false;
            } else if in_table {
                lines.push(line);
            }
        }
        for v in M::variables() {
            let prefix = format!("| `{}` |", v.name);
            let rows: Vec<_> = lines.iter().filter(|line| line.starts_with(&prefix)).collect();
            assert_eq!(rows.len(), 1, "{} lists {} once", page.path, v.name);
            let cells: Vec<&str> = rows[0].split(" | ").map(str::trim).collect();
            let causality = match v.independent {
                true => "independent".to_string(),
                false => format!("{:?}", v.causality).to_lowercase(),
            };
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

    #[test]
    fn every_page_lists_every_variable_with_causality_and_unit() {
        page_lists_every_variable::<Simulator>(&PAGES[0]);
        page_lists_every_variable::<Controller>(&PAGES[1]);
        page_lists_every_variable::<WindField>(&PAGES[2]);
        page_lists_every_variable::<Estimator>(&PAGES[3]);
        page_lists_every_variable::<BatteryPack>(&PAGES[4]);
    }

    /// What the pages say of the variables shared with the hexacopter: the
    /// same name has the same value reference, type and unit in both FMUs.
    #[test]
    fn shared_variables_are_declared_alike() {
        let plant = Simulator::variables();
        fn check<M: FmuModel>(plant: &[hexacopter_core::variables::Variable<Simulator>]) -> usize {
            let mut shared = 0;
            for v in M::variables() {
                let Some(p) = plant.iter().find(|p| p.name == v.name) else {
                    continue;
                };
                shared += 1;
                assert_eq!(
                    v.value_reference, p.value_reference,
                    "value reference of {}",
                    v.name
                );
                assert_eq!(v.base_type(), p.base_type(), "type of {}", v.name);
                assert_eq!(v.unit, p.unit, "unit of {}", v.name);
            }
            shared
        }
        // Every variable of the controller is the plant's; the wind's are time,
        // its outputs, inputs and seed.
        assert_eq!(check::<Controller>(&plant), Controller::variables().len());
        assert_eq!(check::<WindField>(&plant), 8);
        // The estimator's: time, the state it estimates, the sensors it
        // reads, and the IMU's, gravity's and the field's parameters.
        assert_eq!(check::<Estimator>(&plant), 1 + 16 + 19 + 11);
        // The battery's: time alone (its current is wired to the plant's
        // bus current, which has another name).
        assert_eq!(check::<BatteryPack>(&plant), 1);
    }

    /// The dependency table lists every output once.
    #[test]
    fn dependency_table_lists_every_output_once() {
        fn outputs<M: FmuModel>() -> (Vec<String>, Vec<String>) {
            let md = model_description::<M>();
            let mut listed: Vec<String> = dependency_table(&md)
                .rows
                .into_iter()
                .flat_map(|row| match row.into_iter().next() {
                    Some(Cell::Codes(names)) => names,
                    _ => panic!("the first cell names the outputs"),
                })
                .collect();
            let mut declared: Vec<String> = M::variables()
                .into_iter()
                .filter(|v| v.causality == hexacopter_core::variables::Causality::Output)
                .map(|v| v.name.to_string())
                .collect();
            listed.sort();
            declared.sort();
            (listed, declared)
        }
        for (listed, declared) in [
            outputs::<Simulator>(),
            outputs::<Controller>(),
            outputs::<WindField>(),
            outputs::<Estimator>(),
            outputs::<BatteryPack>(),
        ] {
            assert_eq!(listed, declared);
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

    /// The capability table of `version` shows every flag of that version's
    /// XML with its value, and nothing the XML does not declare.
    fn html_shows_every_capability_flag_of(version: FmiVersion, xml: &str) {
        let html = index_html();
        let rows = html_rows(&html, capability_block(version));
        for (element, column) in [("ModelExchange", 1), ("CoSimulation", 2)] {
            let flags = xml_attributes(xml, element);
            let flags: Vec<_> = flags
                .iter()
                .filter(|(name, _)| name != "modelIdentifier")
                .collect();
            assert!(!flags.is_empty(), "{element} declares flags");
            for (name, value) in flags {
                let row = rows.iter().find(|row| &row[0] == name).unwrap_or_else(|| {
                    panic!("documentation/index.html does not show FMI {version} {element} {name}")
                });
                assert_eq!(
                    &row[column], value,
                    "FMI {version} {element} {name} in documentation/index.html"
                );
            }
        }
        for row in &rows {
            for (element, column) in [("ModelExchange", 1), ("CoSimulation", 2)] {
                let declared = xml_attributes(xml, element)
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
    fn html_shows_every_capability_flag_of_the_xml_with_its_value() {
        use hexacopter_core::variables::{model_description_xml, model_description_xml_fmi3};
        html_shows_every_capability_flag_of(FmiVersion::V2_0, &model_description_xml::<Simulator>());
        html_shows_every_capability_flag_of(FmiVersion::V3_0, &model_description_xml_fmi3::<Simulator>());
        let html = index_html();
        assert!(
            html.contains("Offered as FMI 2.0 as <code>Hexacopter.fmu (binaries/linux64)</code> and FMI 3.0")
        );
        // The helper FMUs are offered in both versions too.
        assert!(controller_html().contains("<h3>FMI 3.0</h3>") && wind_html().contains("<h3>FMI 3.0</h3>"));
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
