//! Co-Simulation's step (fmi2DoStep, fmi3DoStep): the host's time checked against the
//! instance's within [`time_tolerance`], then the step, refused with `Discard` when a
//! state's derivative is not finite or the model refuses ([`StepRefused`]): the model and
//! its time as before the call, the state as the standard says
//! ([`Standard::after_discarded_step`]).

use super::Instance;
use crate::fmi2::Status;
use crate::model::FmuModel;
use crate::standard::Standard;
use std::fmt;

/// How many units in the last place `currentCommunicationPoint` may differ from the
/// instance time (see [`time_tolerance`]).
pub const TIME_ULPS: f64 = 8.0;

/// The spacing of f64 values at `x` (one unit in the last place; 0 for non-finite `x`).
fn ulp(x: f64) -> f64 {
    let x = x.abs();
    if !x.is_finite() {
        return 0.0;
    }
    f64::from_bits(x.to_bits() + 1) - x
}

/// The largest difference fmi2DoStep accepts between `currentCommunicationPoint = t` and
/// the instance time `now` for a step of `h`: [`TIME_ULPS`] units in the last place of the
/// larger of the two — the rounding of a host that computes its time another way (t0 + k·h
/// where the instance adds h) — but never half a step or more. It follows the floating-point
/// spacing of t, not its magnitude: at t = 1.7e9 s it is 1.9e-6 s, so a host one step of
/// 1 s ahead is refused. The instance then takes the host's t as its time, so rounding
/// never accumulates.
pub fn time_tolerance(now: f64, t: f64, h: f64) -> f64 {
    (TIME_ULPS * ulp(now.abs().max(t.abs()))).min(0.5 * h)
}

/// Why a step was refused (`Discard`).
#[derive(Debug)]
enum StepRefused<E> {
    /// The derivative of a state is not finite: there is nothing to integrate.
    NonFiniteDerivative {
        state: &'static str,
        value: f64,
        /// The inputs with units, as [`Instance::inputs_text`] writes them.
        inputs: String,
    },
    /// The model refused the step.
    Model(E),
}

impl<E: fmt::Display> fmt::Display for StepRefused<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepRefused::NonFiniteDerivative {
                state,
                value,
                inputs,
            } => write!(
                f,
                "der({state}) = {value} at {inputs}: the step cannot be integrated"
            ),
            StepRefused::Model(e) => write!(f, "{e}"),
        }
    }
}

impl<M: FmuModel, S: Standard> Instance<M, S> {
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        let call = S::DO_STEP;
        enter!(self, call);
        if !(h.is_finite() && h > 0.0) {
            return self.reject(
                call,
                &format!("communicationStepSize = {h}: must be finite and > 0"),
            );
        }
        let now = self.model.time();
        // The host's time is mostly the instance's to the bit: the tolerance only otherwise.
        if t != now {
            let tolerance = time_tolerance(now, t, h);
            if !t.is_finite() || (t - now).abs() > tolerance {
                return self.reject(
                    call,
                    &format!(
                        "currentCommunicationPoint = {t} does not match the instance time \
                         {now} (tolerance {tolerance} s for a step of {h} s)"
                    ),
                );
            }
        }
        if t + h == t {
            return self.reject(
                call,
                &format!(
                    "communicationStepSize = {h} s is below the time resolution at t = {t} s \
                     ({} s): the time would not advance",
                    ulp(t)
                ),
            );
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop + time_tolerance(now, t, h) {
                return self.reject(
                    call,
                    &format!("a step to {} goes past stopTime = {stop}", t + h),
                );
            }
        }
        if let Err(e) = self.refresh() {
            self.state = S::after_failure(self.state);
            return self.reject(call, &e.to_string());
        }
        // The host's time is the time (within the tolerance): rounding does not accumulate.
        self.model.set_time(t);
        // The outputs stay valid: they depend on the inputs and parameters only (FmuModel).
        let checked = if M::STEP_REFUSES_NON_FINITE_DERIVATIVES {
            match self.model.step(h) {
                Ok(()) => Ok(()),
                Err(e) => Err(self
                    .non_finite_derivative()
                    .unwrap_or(StepRefused::Model(e))),
            }
        } else {
            match self.non_finite_derivative() {
                Some(e) => Err(e),
                None => self.model.step(h).map_err(StepRefused::Model),
            }
        };
        match checked {
            Ok(()) => self.warnings(call),
            Err(e) => {
                // Refused: the instance is as before the call, its own time included (FMI 3.0
                // §2.2.3: Discard leaves "the same state as before the call").
                self.model.set_time(now);
                self.state = S::after_discarded_step(self.state);
                // The evaluation at the step's inputs still said where they leave the range:
                // said by this call, which returns the worse status, not left for a later one.
                self.warnings(call);
                self.log(Status::Discard, &format!("{}: {e}", S::name(call)));
                Status::Discard
            }
        }
    }

    /// Why the step cannot be integrated, if the derivative of a state (what a step
    /// integrates) is not finite (NaN or infinite).
    fn non_finite_derivative(&self) -> Option<StepRefused<M::Error>> {
        let (state, value) = self.states.iter().find_map(|s| {
            let x = (s.derivative)(&self.model).real();
            (!x.is_finite()).then_some((s.name, x))
        })?;
        Some(StepRefused::NonFiniteDerivative {
            state,
            value,
            inputs: self.inputs_text(),
        })
    }
}

#[cfg(test)]
mod time_tests {
    use super::*;

    #[test]
    fn the_time_tolerance_follows_the_spacing_of_t_and_the_step() {
        // At 1.7e9 s a host one 1 s step ahead is refused (the old 1e-9 relative
        // tolerance was 1.7 s); rounding of a few ulps passes.
        let t = 1.7e9;
        assert_eq!(ulp(t), 2f64.powi(-22), "1.7e9 lies in [2^30, 2^31)");
        assert_eq!(time_tolerance(t, t, 1.0), 8.0 * ulp(t));
        assert_eq!(time_tolerance(t, t + 1.0, 1.0), 8.0 * ulp(t + 1.0));
        assert!(
            (time_tolerance(t, t, 1.0) - 1.9e-6).abs() < 0.01e-6,
            "docs/fmi.md's 1.9e-6 s"
        );
        // Never half a step: tiny steps are checked to their own scale.
        assert_eq!(time_tolerance(1.0, 1.0, 1e-15), 0.5e-15);
        assert!(time_tolerance(0.0, 0.0, 0.1) < 1e-300, "exact at zero");
        assert_eq!(ulp(1.0), f64::EPSILON);
        assert_eq!(ulp(f64::NAN), 0.0);
    }
}
