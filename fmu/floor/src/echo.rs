//! The floor model: three inputs with RegenBlend's names and value references, and
//! [`OUTPUTS`] Real outputs, output `k` a copy of input `k mod 3`. Nothing else, so what a
//! host loop costs on it is the FMI layer's own cost.
//!
//! The benchmark host reads as many of these outputs per step as RegenBlend has Real
//! outputs (it checks there are enough), so adding an output to RegenBlend needs no change
//! here.

use fmi_layer::{
    Causality, DefaultExperiment, FmuModel, Initial, ModelInfo, Range, Role, Type, Unit, Value,
    Variability, Variable,
};
use std::path::Path;
use std::sync::OnceLock;

/// How many echo outputs the floor has: at least as many Real outputs as RegenBlend's.
pub const OUTPUTS: usize = 64;

/// Value reference of output 0; output `k` has `FIRST_OUTPUT_VR + k`.
pub const FIRST_OUTPUT_VR: u32 = 100;

/// The model identifier: the library is `binaries/linux64/Floor.so`.
pub const MODEL_IDENTIFIER: &str = "Floor";

/// The inputs (speed, brake demand, drive demand), the time, and the three distinct
/// output values (output `k` is `outputs[k % 3]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Echo {
    inputs: [f64; 3],
    outputs: [f64; 3],
    time_s: f64,
}

impl Echo {
    fn new() -> Self {
        Self {
            inputs: [0.0; 3],
            outputs: [0.0; 3],
            time_s: 0.0,
        }
    }
}

const STATE_MAGIC: &[u8; 4] = b"ECHO";

const fn real(unit: &'static str, range: Range) -> Type {
    Type::Real {
        unit,
        range,
        nominal: None,
    }
}

/// An input of the table (value reference `k + 1`).
fn input(k: usize, name: &'static str, unit: &'static str) -> Variable<Echo> {
    const GET: [fn(&Echo) -> Value; 3] = [
        |m| Value::Real(m.inputs[0]),
        |m| Value::Real(m.inputs[1]),
        |m| Value::Real(m.inputs[2]),
    ];
    const SET: [fn(&mut Echo, Value); 3] = [
        |m, v| m.inputs[0] = v.real(),
        |m, v| m.inputs[1] = v.real(),
        |m, v| m.inputs[2] = v.real(),
    ];
    Variable {
        name,
        vr: k as u32 + 1,
        causality: Causality::Input,
        variability: Variability::Continuous,
        initial: None,
        ty: real(unit, Range::NonNegative),
        description: "input, echoed by the outputs",
        param_path: None,
        depends_on: &[],
        initial_depends_on: None,
        role: Role::Plain,
        get: GET[k],
        set: Some(SET[k]),
    }
}

/// Output `k`: a copy of input `k mod 3`, read where the evaluation put it (as a real
/// model's outputs are read from its evaluated state, not recomputed per read).
fn output(k: usize) -> Variable<Echo> {
    const GET: [fn(&Echo) -> Value; 3] = [
        |m| Value::Real(m.outputs[0]),
        |m| Value::Real(m.outputs[1]),
        |m| Value::Real(m.outputs[2]),
    ];
    const DEPENDS: [&[&str]; 3] = [&["speed"], &["brake_demand"], &["drive_demand"]];
    Variable {
        name: Box::leak(format!("echo_{k}").into_boxed_str()),
        vr: FIRST_OUTPUT_VR + k as u32,
        causality: Causality::Output,
        variability: Variability::Continuous,
        initial: Some(Initial::Calculated),
        ty: real("1", Range::Finite),
        description: "input k mod 3",
        param_path: None,
        depends_on: DEPENDS[k % 3],
        initial_depends_on: None,
        role: Role::Plain,
        get: GET[k % 3],
        set: None,
    }
}

static UNITS: [Unit; 4] = [
    Unit::new("1", 0, 0, 0, 0, 0),
    Unit::new("N", 1, 1, -2, 0, 0),
    Unit::new("m/s", 0, 1, -1, 0, 0),
    Unit::new("s", 0, 0, 1, 0, 0),
];

/// The floor's description, built once per process (the output names are made at run
/// time; immutable afterwards).
pub fn info() -> &'static ModelInfo<Echo> {
    static INFO: OnceLock<ModelInfo<Echo>> = OnceLock::new();
    INFO.get_or_init(|| {
        let mut variables = vec![Variable {
            name: "time",
            vr: 0,
            causality: Causality::Independent,
            variability: Variability::Continuous,
            initial: None,
            ty: real("s", Range::Finite),
            description: "Simulation time",
            param_path: None,
            depends_on: &[],
            initial_depends_on: None,
            role: Role::Plain,
            get: |m: &Echo| Value::Real(m.time_s),
            set: None,
        }];
        variables.push(input(0, "speed", "m/s"));
        variables.push(input(1, "brake_demand", "N"));
        variables.push(input(2, "drive_demand", "N"));
        variables.extend((0..OUTPUTS).map(output));
        ModelInfo {
            model_name: MODEL_IDENTIFIER,
            description: "Benchmark floor: outputs are copies of the inputs",
            generation_tool: "regenblend-fmu-floor",
            variables: Vec::leak(variables),
            types: &[],
            units: &UNITS,
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 1.0,
                step_size: 1.0,
            },
            model_exchange: false,
        }
    })
}

/// The complete modelDescription.xml.
pub fn model_description_xml() -> String {
    fmi_layer::xml::document(info(), &Echo::new(), Echo::guid())
}

/// The one thing the floor FMU refuses: FMU-state bytes that are not its own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NotAFloorState {
    /// The length of the bytes handed over.
    pub bytes: usize,
}

impl std::fmt::Display for NotAFloorState {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "not a floor FMU state ({} bytes)", self.bytes)
    }
}

impl std::error::Error for NotAFloorState {}

impl FmuModel for Echo {
    type Error = NotAFloorState;
    type Warning = std::convert::Infallible;

    fn info() -> &'static ModelInfo<Self> {
        info()
    }

    fn guid() -> &'static str {
        static GUID: OnceLock<fmi_layer::xml::Guid> = OnceLock::new();
        GUID.get_or_init(|| fmi_layer::xml::guid(info(), &Echo::new()))
            .as_str()
    }

    fn instantiate(_resource_dir: Option<&Path>) -> Result<Self, NotAFloorState> {
        Ok(Self::new())
    }

    fn check_parameters(&self) -> Result<(), NotAFloorState> {
        Ok(())
    }

    fn prepare(&mut self) -> Result<(), NotAFloorState> {
        self.evaluate();
        Ok(())
    }

    fn reset_time(&mut self, start_time: f64) {
        self.time_s = start_time;
    }

    fn evaluate(&mut self) {
        self.outputs = self.inputs;
    }

    fn step(&mut self, h: f64) -> Result<(), NotAFloorState> {
        self.time_s += h;
        Ok(())
    }

    fn take_warning(&mut self) -> Option<std::convert::Infallible> {
        None
    }

    fn time(&self) -> f64 {
        self.time_s
    }

    fn set_time(&mut self, time: f64) {
        self.time_s = time;
    }

    /// `ECHO`, then the time and the 3 inputs as f64 LE.
    fn save_state(&self) -> Vec<u8> {
        let mut out = STATE_MAGIC.to_vec();
        for x in [self.time_s, self.inputs[0], self.inputs[1], self.inputs[2]] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out
    }

    fn restore_state(&mut self, bytes: &[u8], _prepared: bool) -> Result<(), NotAFloorState> {
        Self::check_state(bytes)?;
        let mut x = [0.0; 4];
        for (k, chunk) in bytes[4..].chunks_exact(8).enumerate() {
            x[k] = f64::from_le_bytes(chunk.try_into().expect("8 bytes"));
        }
        self.time_s = x[0];
        self.inputs = [x[1], x[2], x[3]];
        self.evaluate();
        Ok(())
    }

    fn check_state(bytes: &[u8]) -> Result<(), NotAFloorState> {
        if bytes.len() != 4 + 4 * 8 || &bytes[..4] != STATE_MAGIC {
            return Err(NotAFloorState { bytes: bytes.len() });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_echo_the_inputs_and_states_round_trip() {
        let variables = info().variables;
        let mut m = Echo::new();
        for (k, x) in [3.0, 5.0, 7.0].into_iter().enumerate() {
            variables[1 + k].set(&mut m, Value::Real(x)).unwrap();
        }
        m.evaluate();
        assert_eq!(variables.len(), 4 + OUTPUTS);
        for (k, v) in variables[4..].iter().enumerate() {
            assert_eq!(v.vr, FIRST_OUTPUT_VR + k as u32);
            let want = Value::Real([3.0, 5.0, 7.0][k % 3]);
            assert_eq!((v.get)(&m), want, "{}", v.name);
        }
        m.step(0.5).unwrap();
        let mut back = Echo::new();
        back.restore_state(&m.save_state(), true).unwrap();
        assert_eq!(back, m);
        assert!(back.restore_state(b"ECHO", true).is_err());
        let xml = model_description_xml();
        assert!(xml.contains("modelIdentifier=\"Floor\"") && !xml.contains("<ModelExchange"));
        assert_eq!(xml.matches("causality=\"output\"").count(), OUTPUTS);
    }
}
