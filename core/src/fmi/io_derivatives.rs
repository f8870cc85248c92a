//! Input and output derivatives of Co-Simulation (`canInterpolateInputs`,
//! `maxOutputDerivativeOrder="1"`).

use super::instance::{error, CallResult, Failure, Instance};
use super::status::Status;
use crate::variables::{Access, BaseType, Causality, FmuModel};

fn check_order(name: &str, order: i32) -> Result<(), Failure> {
    if order == 1 {
        Ok(())
    } else {
        Err(error(format!(
            "derivative order {order} of {name}: only order 1 is provided"
        )))
    }
}

impl<M: FmuModel> Instance<M> {
    /// fmi2SetRealInputDerivatives: first-order ramps of Real inputs over the
    /// next step. All are checked before any is stored.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> CallResult {
        let mut slopes = Vec::with_capacity(vrs.len());
        for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
            let v = self.find(BaseType::Real, vr)?;
            let set_slope = match (v.causality, v.set_slope) {
                (Causality::Input, Some(set_slope)) => set_slope,
                _ => return Err(error(format!("{} is not an input with a derivative", v.name))),
            };
            check_order(&v.name, order)?;
            if !value.is_finite() {
                return Err(error(format!("derivative of {} = {value} is not finite", v.name)));
            }
            slopes.push((set_slope, value));
        }
        for (set_slope, value) in slopes {
            set_slope(&mut self.model, value);
        }
        Ok(Status::OK)
    }

    /// fmi2GetRealOutputDerivatives: the first derivative of each output that
    /// is a continuous state (position, velocity, quaternion, body rates) is
    /// the variable declared as its derivative.
    pub fn get_output_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &mut [f64]) -> CallResult {
        for ((&vr, &order), value) in vrs.iter().zip(orders).zip(values.iter_mut()) {
            let v = self.find(BaseType::Real, vr)?;
            check_order(&v.name, order)?;
            let derivative = self
                .table
                .variables
                .iter()
                .find(|d| d.derivative_of == Some(v.name.as_ref()))
                .ok_or_else(|| error(format!("the derivative of {} is not known to the model", v.name)))?;
            let Access::Real { get, .. } = derivative.access else {
                unreachable!("derivatives are Real")
            };
            *value = get(&self.model);
        }
        Ok(Status::OK)
    }
}
