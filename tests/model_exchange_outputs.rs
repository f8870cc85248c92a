//! Model Exchange outputs that follow inputs algebraically (the applied
//! rotor speeds, the wrench) are consistent with the inputs as soon as they
//! are set: FMI 2.0 (section 3.2.1) and FMI 3.0 let an importer call
//! fmi2GetReal / fmi3GetFloat64 right after fmi2SetReal / fmi3SetFloat64,
//! with no fmi2GetDerivatives between, in Event Mode and in Continuous-Time
//! Mode. Checked through the exported functions' shared instance in both
//! versions, against the paper's eq. (17) and (20) computed here.

use std::ptr::null_mut;

use hexacopter::fmi2::instance::Instance;
use hexacopter::fmi2::logger::Logger;
use hexacopter::fmi2::states::{Interface, State};
use hexacopter::model::Airframe;
use hexacopter::simulator::Simulator;
use hexacopter::variables::{Access, BaseType, FmuModel};

/// An initialized Model Exchange instance (mode 0, flying: no ground) of
/// the version of `logger`, in Event Mode or, with `continuous`, in
/// Continuous-Time Mode.
fn instance(logger: Logger, continuous: bool) -> Instance<Simulator> {
    let mut inst = Instance::<Simulator>::new(Interface::ModelExchange, logger);
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.model.params.position0[2] = 10.0;
    inst.model.params.ground_contact = false;
    inst.exit_initialization_mode().unwrap();
    inst.update_discrete_states().unwrap();
    if continuous {
        inst.enter_continuous_time_mode().unwrap();
        assert_eq!(inst.state, State::ContinuousTimeMode);
    } else {
        assert_eq!(inst.state, State::EventMode);
    }
    inst
}

/// The value reference (this version's) and accessors of a variable by name.
fn variable(fmi3: bool, name: &str) -> (u32, Access<Simulator>) {
    let v = Simulator::variables()
        .into_iter()
        .find(|v| v.name == name)
        .unwrap();
    let vr = if fmi3 {
        v.fmi3_value_reference()
    } else {
        v.value_reference
    };
    (vr, v.access)
}

fn set(inst: &mut Instance<Simulator>, fmi3: bool, name: &str, value: f64) {
    let (vr, _) = variable(fmi3, name);
    inst.set(
        BaseType::Real,
        &[vr],
        &[value],
        |x: f64| x,
        |access, m, x| {
            if let Access::Real { set: Some(set), .. } = access {
                set(m, x);
            }
        },
    )
    .unwrap();
}

fn get(inst: &mut Instance<Simulator>, fmi3: bool, name: &str) -> f64 {
    let (vr, _) = variable(fmi3, name);
    let mut value = [f64::NAN];
    inst.get(BaseType::Real, &[vr], &mut value, |access, m| match access {
        Access::Real { get, .. } => Some(get(m)),
        _ => None,
    })
    .unwrap();
    value[0]
}

#[test]
fn outputs_follow_a_new_command_with_no_call_between() {
    let airframe = Airframe::default();
    // Below motor_speed_max, so not clamped.
    let commands = [300.0, 310.0, 320.0, 330.0, 340.0, 350.0];
    assert!(commands.iter().all(|&w| w < airframe.motor_speed_max));
    for fmi3 in [false, true] {
        let version = if fmi3 { "FMI 3.0" } else { "FMI 2.0" };
        for continuous in [false, true] {
            let logger = if fmi3 {
                Logger::fmi3(None, null_mut(), false)
            } else {
                Logger::new(None, null_mut(), "me", false)
            };
            let mut inst = instance(logger, continuous);
            let before = get(&mut inst, fmi3, "thrust");
            for (k, w) in commands.iter().enumerate() {
                set(&mut inst, fmi3, &format!("motor_speed_cmd[{}]", k + 1), *w);
            }
            let case = format!("{version}, continuous-time mode {continuous}");
            // Without motor lag each rotor runs at its command at once.
            for (k, w) in commands.iter().enumerate() {
                assert_eq!(
                    get(&mut inst, fmi3, &format!("motor_speed[{}]", k + 1)),
                    *w,
                    "{case}, rotor {}",
                    k + 1
                );
            }
            // Eq. (17): T = c_t sum w_i^2; eq. (20): the yaw torque c_tau sum s_i w_i^2
            // with the paper's alternating spin directions (rotor 1 counter-clockwise).
            let squares: Vec<f64> = commands.iter().map(|w| w * w).collect();
            let thrust = airframe.c_t * squares.iter().sum::<f64>();
            let rounding = 8.0 * f64::EPSILON * thrust;
            let got = get(&mut inst, fmi3, "thrust");
            assert!(
                (got - thrust).abs() <= rounding,
                "{case}: thrust {got} N, eq. (17) gives {thrust} N"
            );
            assert_ne!(got, before, "{case}: the thrust did not change");
            let spin_sum: f64 = squares
                .iter()
                .enumerate()
                .map(|(i, s)| if i % 2 == 0 { -s } else { *s })
                .sum();
            let yaw = airframe.c_tau * spin_sum;
            let got = get(&mut inst, fmi3, "torque_yaw");
            assert!(
                (got.abs() - yaw.abs()).abs()
                    <= 8.0 * f64::EPSILON * airframe.c_tau * squares.iter().sum::<f64>(),
                "{case}: yaw torque {got} N.m, eq. (20) gives +-{yaw} N.m"
            );
        }
    }
}
