//! Directional (fmi2/fmi3GetDirectionalDerivative) and adjoint
//! (fmi3GetAdjointDerivative) derivatives: exact, through the model's
//! linearization.

use super::instance::{error, CallResult, Instance};
use super::status::Status;
use crate::variables::{BaseType, FmuModel, Slot};

impl<M: FmuModel> Instance<M> {
    /// Seeds `dv_known` on the states and inputs `known`, and writes the
    /// tangents of the state derivatives and outputs `unknown` into `dv_unknown`.
    pub fn get_directional_derivative(
        &mut self,
        unknown: &[u32],
        known: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> CallResult {
        let mut d_states = vec![0.0; M::STATE_COUNT];
        let mut d_inputs = vec![0.0; M::LINEARIZED_INPUT_COUNT];
        for (&vr, &seed) in known.iter().zip(dv_known) {
            let v = self.find(BaseType::Real, vr)?;
            if !seed.is_finite() {
                return Err(error(format!("seed of {} = {seed} is not finite", v.name)));
            }
            match v.slot {
                Some(Slot::State(k)) => d_states[k] += seed,
                Some(Slot::Input(k)) => d_inputs[k] += seed,
                _ => {
                    return Err(error(format!(
                        "{} is not a continuous state or an input with a derivative",
                        v.name
                    )))
                }
            }
        }
        let mut slots = Vec::with_capacity(unknown.len());
        for &vr in unknown {
            let v = self.find(BaseType::Real, vr)?;
            match v.slot {
                Some(slot @ (Slot::State(_) | Slot::Derivative(_) | Slot::Output(_))) => slots.push(slot),
                _ => {
                    return Err(error(format!(
                        "no directional derivative of {} is provided",
                        v.name
                    )))
                }
            }
        }
        let mut d_derivatives = vec![0.0; M::STATE_COUNT];
        let mut d_outputs = vec![0.0; M::LINEARIZED_OUTPUT_COUNT];
        self.model
            .directional_derivative(&d_states, &d_inputs, &mut d_derivatives, &mut d_outputs);
        for (slot, out) in slots.into_iter().zip(dv_unknown.iter_mut()) {
            *out = match slot {
                Slot::State(k) => d_states[k],
                Slot::Derivative(k) => d_derivatives[k],
                Slot::Output(k) => d_outputs[k],
                Slot::Input(_) => unreachable!("refused above"),
            };
        }
        Ok(Status::OK)
    }
}

impl<M: FmuModel> Instance<M> {
    /// Adjoint derivatives (fmi3GetAdjointDerivative): with `seed` on the
    /// unknowns, writes into `sensitivity` the seed times the Jacobian of
    /// `unknown` with respect to `known`, one column of it (one exact
    /// directional derivative) per known.
    pub fn get_adjoint_derivative(
        &mut self,
        unknown: &[u32],
        known: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> CallResult {
        // Every unknown is checked, also when there is no known to seed.
        self.get_directional_derivative(unknown, &[], &[], &mut vec![0.0; unknown.len()])?;
        for (&vr, &s) in unknown.iter().zip(seed) {
            if !s.is_finite() {
                let v = self.find(BaseType::Real, vr)?;
                return Err(error(format!("seed of {} = {s} is not finite", v.name)));
            }
        }
        let mut column = vec![0.0; unknown.len()];
        for (&vr, out) in known.iter().zip(sensitivity.iter_mut()) {
            self.get_directional_derivative(unknown, &[vr], &[1.0], &mut column)?;
            *out = column.iter().zip(seed).map(|(d, s)| d * s).sum();
        }
        Ok(Status::OK)
    }
}
