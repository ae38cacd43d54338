//! The floor model: three inputs with RegenBlend's names and value references, and
//! [`OUTPUTS`] Real outputs, output `k` a copy of input `k mod 3`. Nothing else, so what a
//! host loop costs on it is the FMI layer's own cost.

use crate::model::FmuModel;
use model_description::{Causality, Initial, Range, Type, Value, Variability, Variable};
use std::path::Path;

/// As many Real outputs as RegenBlend has (a test checks), so fmi2GetReal of every output
/// moves the same number of values.
pub const OUTPUTS: usize = 26;

/// Value reference of output 0; output `k` has `FIRST_OUTPUT_VR + k`.
pub const FIRST_OUTPUT_VR: u32 = 100;

/// The inputs (speed, brake demand, drive demand), the time, and the outputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Echo {
    inputs: [f64; 3],
    outputs: [f64; OUTPUTS],
    time_s: f64,
}

impl Echo {
    fn new() -> Self {
        Self {
            inputs: [0.0; 3],
            outputs: [0.0; OUTPUTS],
            time_s: 0.0,
        }
    }
}

const STATE_MAGIC: &[u8; 4] = b"ECHO";

macro_rules! input {
    ($vr:expr, $name:expr, $unit:expr, $k:expr) => {
        Variable {
            name: $name,
            vr: $vr,
            causality: Causality::Input,
            variability: Variability::Continuous,
            initial: None,
            ty: Type::Real {
                unit: $unit,
                range: Range::NonNegative,
                nominal: None,
            },
            description: "input, echoed by the outputs",
            param_path: None,
            depends_on: &[],
            initial_depends_on: None,
            get: |m: &Echo| Value::Real(m.inputs[$k]),
            set: Some(|m: &mut Echo, v: Value| {
                m.inputs[$k] = v.as_real()?;
                Ok(())
            }),
        }
    };
}

/// The whole table: time, the 3 inputs, then output `k` for each listed `k`.
macro_rules! table {
    ($($k:literal)*) => {
        [
            Variable {
                name: "time",
                vr: 0,
                causality: Causality::Independent,
                variability: Variability::Continuous,
                initial: None,
                ty: Type::Real {
                    unit: "s",
                    range: Range::Finite,
                    nominal: None,
                },
                description: "Simulation time",
                param_path: None,
                depends_on: &[],
                initial_depends_on: None,
                get: |m: &Echo| Value::Real(m.time_s),
                set: None,
            },
            input!(1, "speed", "m/s", 0),
            input!(2, "brake_demand", "N", 1),
            input!(3, "drive_demand", "N", 2),
            $(Variable {
                name: concat!("echo_", stringify!($k)),
                vr: FIRST_OUTPUT_VR + $k,
                causality: Causality::Output,
                variability: Variability::Continuous,
                initial: Some(Initial::Calculated),
                ty: Type::Real {
                    unit: "1",
                    range: Range::Finite,
                    nominal: None,
                },
                description: "input k mod 3",
                param_path: None,
                depends_on: INPUTS[$k % 3],
                initial_depends_on: None,
                get: |m: &Echo| Value::Real(m.outputs[$k]),
                set: None,
            },)*
        ]
    };
}

/// Names of the inputs, by index (the outputs' dependencies).
const INPUTS: [&[&str]; 3] = [&["speed"], &["brake_demand"], &["drive_demand"]];

/// The interface: time, the 3 inputs (RegenBlend's value references 1-3), the outputs.
pub static VARIABLES: [Variable<Echo>; 4 + OUTPUTS] =
    table!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25);

/// RegenBlend's log categories (the layer enables the `logStatus*` ones by default).
pub static LOG_CATEGORIES: [(&str, &str); 5] = model_description::LOG_CATEGORIES;

impl FmuModel for Echo {
    fn variables() -> &'static [Variable<Self>] {
        &VARIABLES
    }

    fn log_categories() -> &'static [(&'static str, &'static str)] {
        &LOG_CATEGORIES
    }

    fn guid() -> String {
        crate::model_description_xml::guid()
    }

    fn instantiate(_resource_dir: Option<&Path>) -> Result<Self, String> {
        Ok(Self::new())
    }

    fn check_parameters(&self) -> Result<(), String> {
        Ok(())
    }

    fn prepare(&mut self) -> Result<(), String> {
        self.evaluate();
        Ok(())
    }

    fn reset_time(&mut self, start_time: f64) {
        self.time_s = start_time;
    }

    fn evaluate(&mut self) {
        for (k, out) in self.outputs.iter_mut().enumerate() {
            *out = self.inputs[k % 3];
        }
    }

    fn step(&mut self, h: f64) -> Result<(), String> {
        self.time_s += h;
        Ok(())
    }

    fn time(&self) -> f64 {
        self.time_s
    }

    /// `ECHO`, then the time and the 3 inputs as f64 LE.
    fn save_state(&self) -> Vec<u8> {
        let mut out = STATE_MAGIC.to_vec();
        for x in [self.time_s, self.inputs[0], self.inputs[1], self.inputs[2]] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out
    }

    fn restore_state(&mut self, bytes: &[u8], _prepared: bool) -> Result<(), String> {
        if bytes.len() != 4 + 4 * 8 || &bytes[..4] != STATE_MAGIC {
            return Err(format!("not a floor FMU state ({} bytes)", bytes.len()));
        }
        let mut x = [0.0; 4];
        for (k, chunk) in bytes[4..].chunks_exact(8).enumerate() {
            x[k] = f64::from_le_bytes(chunk.try_into().expect("8 bytes"));
        }
        self.time_s = x[0];
        self.inputs = [x[1], x[2], x[3]];
        self.evaluate();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn as_many_real_outputs_as_regenblend_and_the_same_input_references() {
        let regenblend = model_description::VARIABLES;
        let real_outputs = regenblend
            .iter()
            .filter(|v| v.causality == Causality::Output && matches!(v.ty, Type::Real { .. }))
            .count();
        assert_eq!(OUTPUTS, real_outputs);
        for v in &VARIABLES[1..4] {
            let r = model_description::variable_by_name(v.name).unwrap();
            assert_eq!((r.vr, r.causality), (v.vr, v.causality), "{}", v.name);
        }
    }

    #[test]
    fn outputs_echo_the_inputs_and_states_round_trip() {
        let mut m = Echo::new();
        for (k, x) in [3.0, 5.0, 7.0].into_iter().enumerate() {
            VARIABLES[1 + k].set(&mut m, Value::Real(x)).unwrap();
        }
        m.evaluate();
        for (k, v) in VARIABLES[4..].iter().enumerate() {
            assert_eq!(
                (v.get)(&m),
                Value::Real([3.0, 5.0, 7.0][k % 3]),
                "{}",
                v.name
            );
        }
        m.step(0.5).unwrap();
        let mut back = Echo::new();
        back.restore_state(&m.save_state(), true).unwrap();
        assert_eq!(back, m);
        assert!(back.restore_state(b"ECHO", true).is_err());
    }
}
