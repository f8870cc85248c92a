//! The coupled systems as SSP 1.0 files (`SystemStructure.ssd` plus
//! `resources/*.fmu`), generated from the FMUs' variable tables, never
//! written by hand: `systems/closed_loop.ssp` (the paper's section 4.2 task,
//! no wind), `systems/closed_loop_windy.ssp` (the Typhoon-like preset in
//! a 5 m/s wind with moderate turbulence), and `systems/closed_loop_fmi3.ssp`
//! (the first with the FMI 3.0 archives: the same names, so the same file
//! otherwise), and `systems/closed_loop_sensors.ssp` (the Typhoon-like preset
//! with every sensor on, the controller flying on the estimator's estimate).
//!
//! Each system holds the plant (the hexacopter in control mode 0), the
//! controller and the wind field, the sensor system the estimator too. The
//! plant's state feeds the controller (in the sensor system: the plant's
//! sensors feed the estimator, whose estimate feeds the controller; the
//! estimator's noise model matched to the plant's sensors), the
//! controller's rotor commands the plant, the wind the plant's wind inputs,
//! and the plant's position the wind's. The file keeps to what fmpy,
//! libcosim, ecos and fmu-manipulation-toolbox all read: one flat system,
//! connections between components only, every component with its source and
//! typed connectors (only the connected ones: fmpy sets every declared input
//! at every step), one named parameter set inline in each component's own
//! ParameterBindings (libcosim ignores one at system level), no linear
//! transformations, and a fixed step of 1 ms in the Open Simulation
//! Platform's `FixedStepAlgorithm` annotation.

use std::io::Write;
use std::path::{Path, PathBuf};

use hexacopter_core::fmus::battery::BatteryPack;
use hexacopter_core::fmus::controller::Controller;
use hexacopter_core::fmus::estimator::{Estimator, EstimatorParams, SENSOR_INPUTS as SENSORS};
use hexacopter_core::fmus::hexacopter::ROTOR_COMMANDS;
use hexacopter_core::fmus::wind::WindField;
use hexacopter_core::simulator::Simulator;
use hexacopter_core::variables::{Access, FmuModel};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::root;

/// The communication step of the flight systems (s).
pub const STEP: f64 = 1e-3;

/// A system's fixed communication step and stop time (s).
#[derive(Debug, Clone, Copy)]
struct Timing {
    step: f64,
    stop: f64,
}

/// The flight systems': the section 4.2 task, 30 s in steps of 1 ms.
const FLIGHT: Timing = Timing {
    step: STEP,
    stop: 30.0,
};

/// The endurance system's: a hover of 1000 s, past the battery's cut-off, in
/// steps of 5 ms, at each of which the controller samples. A fifth of the
/// flight systems' steps per simulated second keeps a run through fmpy's
/// Python master to a minute or so; at 10 ms the yaw loop, whose torque
/// needs 3.7 times the speed differences with this drag torque, breaks into
/// a limit cycle against the ESCs' current limit and the vehicle falls.
const ENDURANCE: Timing = Timing {
    step: 0.005,
    stop: 1000.0,
};

/// One component of a system: its name, FMU and parameter values.
struct Component {
    name: &'static str,
    identifier: &'static str,
    /// (variable, value) with the variable's FMI type.
    parameters: Vec<(String, Value)>,
    inputs: Vec<&'static str>,
    outputs: Vec<&'static str>,
}

#[derive(Debug, Clone, Copy)]
enum Value {
    Real(f64),
    Integer(i64),
    Boolean(bool),
}

/// The plant state the controller reads.
const STATE: [&str; 12] = [
    "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "p", "q", "r",
];
const WIND: [&str; 3] = ["wind_x", "wind_y", "wind_z"];
const POSITION: [&str; 3] = ["x", "y", "z"];

/// The value of `name` in model `M`'s table, typed as its variable is, or
/// None if `M` has no such variable.
fn typed<M: FmuModel>(name: &str, value: &toml::Value) -> Option<Value> {
    let v = M::variables().into_iter().find(|v| v.name == name)?;
    Some(match v.access {
        Access::Real { .. } => Value::Real(value.as_float().or(value.as_integer().map(|i| i as f64))?),
        Access::Integer { .. } => Value::Integer(value.as_integer()?),
        Access::Boolean { .. } => Value::Boolean(value.as_bool()?),
    })
}

/// The parameters of `values` that model `M` has, typed.
fn parameters_of<M: FmuModel>(values: &[(&str, toml::Value)]) -> Vec<(String, Value)> {
    values
        .iter()
        .filter_map(|(name, value)| typed::<M>(name, value).map(|t| (name.to_string(), t)))
        .collect()
}

/// The `[parameters]` of the airframe preset `name`.
fn airframe(name: &str) -> Result<Vec<(String, toml::Value)>, String> {
    preset_table(name, "parameters")
}

/// The table `[table]` of the airframe preset `name`: FMU parameters by name.
fn preset_table(name: &str, table: &str) -> Result<Vec<(String, toml::Value)>, String> {
    let path = root().join("airframes").join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let preset: toml::Table = text.parse().map_err(|e| format!("{}: {e}", path.display()))?;
    let values = preset
        .get(table)
        .and_then(toml::Value::as_table)
        .ok_or_else(|| format!("{}: no [{table}]", path.display()))?;
    Ok(values.iter().map(|(k, v)| (k.clone(), v.clone())).collect())
}

/// The (name, value) pairs with the names borrowed.
fn borrowed(values: &[(String, toml::Value)]) -> Vec<(&str, toml::Value)> {
    values.iter().map(|(k, v)| (k.as_str(), v.clone())).collect()
}

/// `first`, then `values`: the component's own settings ahead of the preset's.
fn bound_before<'a>(
    first: &[(&'a str, toml::Value)],
    values: &[(&'a str, toml::Value)],
) -> Vec<(&'a str, toml::Value)> {
    first.iter().chain(values).cloned().collect()
}

/// `base` with each value of `overrides` in place of the one of its name,
/// and those `base` does not name after it.
fn overridden(
    base: &[(String, toml::Value)],
    overrides: &[(String, toml::Value)],
) -> Vec<(String, toml::Value)> {
    let mut values = base.to_vec();
    for (name, value) in overrides {
        match values.iter_mut().find(|(n, _)| n == name) {
            Some(slot) => slot.1 = value.clone(),
            None => values.push((name.clone(), value.clone())),
        }
    }
    values
}

/// How the controller knows the state.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Feedback {
    /// It reads the plant's true state.
    TrueState,
    /// It reads the estimator's, fused from the plant's sensors.
    Estimate,
}

/// The plant's parameters with `values` bound by name, as its component's are.
fn plant_parameters(
    values: &[(&str, toml::Value)],
) -> Result<hexacopter_core::simulator::Parameters, String> {
    let mut plant = Simulator::default();
    for variable in Simulator::variables() {
        let Some((_, value)) = values.iter().find(|(n, _)| *n == variable.name) else {
            continue;
        };
        let bad = || format!("{}: {value:?} is not of its type", variable.name);
        match variable.access {
            Access::Real { set: Some(set), .. } => set(
                &mut plant,
                value
                    .as_float()
                    .or(value.as_integer().map(|i| i as f64))
                    .ok_or_else(bad)?,
            ),
            Access::Integer { set: Some(set), .. } => {
                set(&mut plant, value.as_integer().ok_or_else(bad)? as i32)
            }
            Access::Boolean { set: Some(set), .. } => set(&mut plant, value.as_bool().ok_or_else(bad)?),
            _ => {}
        }
    }
    Ok(plant.params)
}

/// The estimator's parameter values for a plant's: [`EstimatorParams::matched`].
fn estimator_parameters(plant: &hexacopter_core::simulator::Parameters) -> Vec<(String, Value)> {
    let mut estimator = Estimator::default();
    estimator.params = EstimatorParams::matched(plant, STEP);
    Estimator::variables()
        .into_iter()
        .filter(|v| v.causality == hexacopter_core::variables::Causality::Parameter)
        .filter_map(|v| match v.access {
            Access::Real { get, .. } => Some((v.name.to_string(), Value::Real(get(&estimator)))),
            _ => None,
        })
        .collect()
}

/// The components for an airframe preset and a wind: the plant, the
/// controller and the wind field, and with [`Feedback::Estimate`] the
/// estimator.
fn components(
    preset: &str,
    wind: &[(&str, toml::Value)],
    feedback: Feedback,
) -> Result<Vec<Component>, String> {
    let preset = airframe(preset)?;
    let preset = borrowed(&preset);
    let plant_values = bound_before(&[("control_mode", toml::Value::Integer(0))], &preset);
    // The paper's section 4.2 set points, bound as the controller's inputs' start values.
    let controller_values = bound_before(
        &[
            ("control_mode", toml::Value::Integer(2)),
            ("x_ref", toml::Value::Float(10.0)),
            ("y_ref", toml::Value::Float(5.0)),
            ("z_ref", toml::Value::Float(5.0)),
            ("yaw_ref", toml::Value::Float(0.0)),
        ],
        &preset,
    );
    let plant_outputs: Vec<&str> = match feedback {
        Feedback::TrueState => STATE.to_vec(),
        // The true state stays a connector (unconnected but the wind's
        // position), so that every master records it beside the estimate.
        Feedback::Estimate => SENSORS.iter().chain(&STATE).copied().collect(),
    };
    let mut components = vec![
        Component {
            name: "plant",
            identifier: Simulator::INFO.model_identifier,
            parameters: parameters_of::<Simulator>(&plant_values),
            inputs: ROTOR_COMMANDS.iter().chain(&WIND).copied().collect(),
            outputs: plant_outputs,
        },
        Component {
            name: "controller",
            identifier: Controller::INFO.model_identifier,
            parameters: parameters_of::<Controller>(&controller_values),
            inputs: STATE.to_vec(),
            outputs: ROTOR_COMMANDS.to_vec(),
        },
        Component {
            name: "wind",
            identifier: WindField::INFO.model_identifier,
            parameters: parameters_of::<WindField>(wind),
            inputs: POSITION.to_vec(),
            outputs: WIND.to_vec(),
        },
    ];
    if feedback == Feedback::Estimate {
        components.push(Component {
            name: "estimator",
            identifier: Estimator::INFO.model_identifier,
            parameters: estimator_parameters(&plant_parameters(&plant_values)?),
            inputs: SENSORS.to_vec(),
            outputs: STATE.to_vec(),
        });
    }
    Ok(components)
}

/// (start element, start connector, end element, end connector): the
/// controller reads the plant's state (or, with an estimator, the
/// estimator's estimate of it from the plant's sensors), the plant its
/// commands; a wind field blows on the plant where it is; a battery feeds
/// the plant's bus and carries its current.
fn connections(components: &[Component]) -> Vec<(&'static str, &'static str, &'static str, &'static str)> {
    let has = |name: &str| components.iter().any(|c| c.name == name);
    let mut c: Vec<_> = if has("estimator") {
        let mut c: Vec<_> = SENSORS.iter().map(|&s| ("plant", s, "estimator", s)).collect();
        c.extend(STATE.iter().map(|&s| ("estimator", s, "controller", s)));
        c
    } else {
        STATE.iter().map(|&s| ("plant", s, "controller", s)).collect()
    };
    c.extend(ROTOR_COMMANDS.iter().map(|&m| ("controller", m, "plant", m)));
    if has("wind") {
        c.extend(WIND.iter().map(|&w| ("wind", w, "plant", w)));
        c.extend(POSITION.iter().map(|&p| ("plant", p, "wind", p)));
    }
    if has("battery") {
        c.push(("battery", "voltage", "plant", "bus_voltage"));
        c.push(("plant", "bus_current", "battery", "current"));
    }
    c
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `SystemStructure.ssd` of the system `name` with `components`.
fn ssd(
    name: &str,
    description: &str,
    parameter_set: &str,
    components: &[Component],
    timing: Timing,
) -> String {
    let Timing { step, stop } = timing;
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(&format!(
        "<ssd:SystemStructureDescription version=\"1.0\" name=\"{name}\" \
         generationTool=\"hexacopter xtask {}\"\n    \
         xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\"\n    \
         xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\"\n    \
         xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\"\n    \
         xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\">\n",
        env!("CARGO_PKG_VERSION")
    ));
    x.push_str(&format!(
        "  <ssd:System name=\"{name}\" description=\"{}\">\n    <ssd:Elements>\n",
        escape(description)
    ));
    for c in components {
        x.push_str(&format!(
            "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}.fmu\">\n        <ssd:Connectors>\n",
            c.name, c.identifier
        ));
        for (kind, names) in [("input", &c.inputs), ("output", &c.outputs)] {
            for n in names.iter() {
                x.push_str(&format!(
                    "          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:Real/></ssd:Connector>\n",
                    escape(n)
                ));
            }
        }
        x.push_str("        </ssd:Connectors>\n        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
        x.push_str(&format!(
            "              <ssv:ParameterSet version=\"1.0\" name=\"{parameter_set}\">\n                <ssv:Parameters>\n"
        ));
        for (n, v) in &c.parameters {
            let value = match v {
                Value::Real(r) => format!("<ssv:Real value=\"{r:?}\"/>"),
                Value::Integer(i) => format!("<ssv:Integer value=\"{i}\"/>"),
                Value::Boolean(b) => format!("<ssv:Boolean value=\"{b}\"/>"),
            };
            x.push_str(&format!(
                "                  <ssv:Parameter name=\"{}\">{value}</ssv:Parameter>\n",
                escape(n)
            ));
        }
        x.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n      </ssd:Component>\n");
    }
    x.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for (se, sc, ee, ec) in connections(components) {
        x.push_str(&format!(
            "      <ssd:Connection startElement=\"{se}\" startConnector=\"{}\" endElement=\"{ee}\" endConnector=\"{}\"/>\n",
            escape(sc),
            escape(ec)
        ));
    }
    x.push_str("    </ssd:Connections>\n  </ssd:System>\n");
    x.push_str(&format!(
        "  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"{stop:?}\">\n    <ssd:Annotations>\n      \
         <ssc:Annotation type=\"com.opensimulationplatform\">\n        <osp:Algorithm>\n          \
         <osp:FixedStepAlgorithm baseStepSize=\"{step:?}\"/>\n        </osp:Algorithm>\n      </ssc:Annotation>\n    \
         </ssd:Annotations>\n  </ssd:DefaultExperiment>\n"
    ));
    x.push_str("</ssd:SystemStructureDescription>\n");
    x
}

/// Writes `<dir>/<name>.ssp` with the FMUs of `fmu_dir` and returns its path.
fn write_ssp(
    name: &str,
    ssd_text: &str,
    fmu_dir: &Path,
    dir: &Path,
    components: &[Component],
) -> Result<PathBuf, String> {
    std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    let path = dir.join(format!("{name}.ssp"));
    crate::replace_file(&path, |file| {
        let mut zip = ZipWriter::new(file);
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(0o644);
        zip.start_file("SystemStructure.ssd", options)
            .map_err(|e| e.to_string())?;
        zip.write_all(ssd_text.as_bytes()).map_err(|e| e.to_string())?;
        // One resource per FMU (each appears once in these systems).
        for c in components {
            let fmu = fmu_dir.join(format!("{}.fmu", c.identifier));
            let bytes = std::fs::read(&fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
            zip.start_file(format!("resources/{}.fmu", c.identifier), options)
                .map_err(|e| e.to_string())?;
            zip.write_all(&bytes).map_err(|e| e.to_string())?;
        }
        zip.finish().map_err(|e| e.to_string())?;
        Ok(())
    })?;
    Ok(path)
}

/// The plant's outputs of the motors' electrics that the endurance system records.
const ELECTRICS: [&str; 4] = [
    "bus_current",
    "electrical_power",
    "motor_voltage_limited",
    "thrust_available",
];
/// The battery's outputs that it records (`voltage` feeds the plant's bus).
const BATTERY: [&str; 5] = [
    "voltage",
    "state_of_charge",
    "energy_used",
    "open_circuit_voltage",
    "cut_off",
];

/// The endurance system's components: the `typhoon_h480` plant with the
/// motors, ESCs and drag torque of the preset's `[endurance]` table, its
/// controller holding a hover at 5 m above the start, and the battery FMU
/// with its defaults (the Typhoon H's pack), no wind.
fn endurance_components() -> Result<Vec<Component>, String> {
    let values = overridden(
        &airframe("typhoon_h480")?,
        &preset_table("typhoon_h480", "endurance")?,
    );
    let values = borrowed(&values);
    let plant_values = bound_before(&[("control_mode", toml::Value::Integer(0))], &values);
    let controller_values = bound_before(
        &[
            ("control_mode", toml::Value::Integer(2)),
            ("z_ref", toml::Value::Float(5.0)),
            ("control_period", toml::Value::Float(ENDURANCE.step)),
        ],
        &values,
    );
    Ok(vec![
        Component {
            name: "plant",
            identifier: Simulator::INFO.model_identifier,
            parameters: parameters_of::<Simulator>(&plant_values),
            inputs: ROTOR_COMMANDS.iter().copied().chain(["bus_voltage"]).collect(),
            outputs: STATE.iter().chain(&ELECTRICS).copied().collect(),
        },
        Component {
            name: "controller",
            identifier: Controller::INFO.model_identifier,
            parameters: parameters_of::<Controller>(&controller_values),
            inputs: STATE.to_vec(),
            outputs: ROTOR_COMMANDS.to_vec(),
        },
        Component {
            name: "battery",
            identifier: BatteryPack::INFO.model_identifier,
            parameters: parameters_of::<BatteryPack>(&values),
            inputs: vec!["current"],
            outputs: BATTERY.to_vec(),
        },
    ])
}

/// What the calm system is.
const CALM: &str =
    "The hexacopter (control mode 0), its controller FMU and a calm wind: the paper's section 4.2 task";

/// Generates the systems into `dir` from the FMI 2.0 FMUs in `fmu_dir` and
/// the FMI 3.0 ones in `fmi3_dir`; returns their paths.
pub fn generate(fmu_dir: &Path, fmi3_dir: &Path, dir: &Path) -> Result<Vec<PathBuf>, String> {
    let calm = components(
        "paper",
        &[("mean_wind_speed", toml::Value::Float(0.0))],
        Feedback::TrueState,
    )?;
    let sensors = components(
        "typhoon_h480",
        &[("mean_wind_speed", toml::Value::Float(0.0))],
        Feedback::Estimate,
    )?;
    let windy = components(
        "typhoon_h480",
        &[
            ("mean_wind_speed", toml::Value::Float(5.0)),
            ("mean_wind_direction", toml::Value::Float(2.0)),
            // MIL-F-8785C's moderate turbulence: 30 knots at 20 ft.
            ("turbulence_w20", toml::Value::Float(15.4)),
            ("seed", toml::Value::Integer(7)),
        ],
        Feedback::TrueState,
    )?;
    let endurance = endurance_components()?;
    Ok(vec![
        write_ssp(
            "endurance",
            &ssd(
                "endurance",
                "The Typhoon-like hexacopter with its motors' electrics, its controller FMU holding a hover at 5 m, \
                 and the battery FMU feeding the bus (the Typhoon H's 4S 5400 mAh pack): a hover past the cut-off",
                "endurance",
                &endurance,
                ENDURANCE,
            ),
            fmu_dir,
            dir,
            &endurance,
        )?,
        write_ssp(
            "closed_loop",
            &ssd("closed_loop", CALM, "section_4_2", &calm, FLIGHT),
            fmu_dir,
            dir,
            &calm,
        )?,
        write_ssp(
            "closed_loop_windy",
            &ssd(
                "closed_loop_windy",
                "The Typhoon-like hexacopter, its controller FMU and a 5 m/s wind with moderate Dryden turbulence: \
                 the section 4.2 task",
                "section_4_2_windy",
                &windy,
                FLIGHT,
            ),
            fmu_dir,
            dir,
            &windy,
        )?,
        write_ssp(
            "closed_loop_sensors",
            &ssd(
                "closed_loop_sensors",
                "The Typhoon-like hexacopter with every sensor on, the estimator fusing them, its controller FMU \
                 flying on the estimate, and a calm wind: the section 4.2 task",
                "section_4_2_sensors",
                &sensors,
                FLIGHT,
            ),
            fmu_dir,
            dir,
            &sensors,
        )?,
        write_ssp(
            "closed_loop_fmi3",
            &ssd(
                "closed_loop_fmi3",
                &format!("{CALM}, as FMI 3.0 FMUs"),
                "section_4_2",
                &calm,
                FLIGHT,
            ),
            fmi3_dir,
            dir,
            &calm,
        )?,
    ])
}
