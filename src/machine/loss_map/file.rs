//! A loss map as bytes, for the map the FMU ships in `resources/` for its default
//! parameters (built by `write-model-description` with the same code as
//! [`LossMap::build`], so loading it gives the same bits as building it).
//!
//! Layout, little-endian: `RBLM`, the format version (u32), the twelve values the map is
//! built from (the eight machine parameters in declaration order, V_bat, R_bat, the torque
//! and speed steps, f64), the first torque node and the maximum speed (f64), the torque
//! and speed node counts (u64), the per-column torque range (2 f64 per column), the nodes
//! (copper and iron loss, 2 f64 each, speed-major), then a checksum of everything before it (u64: FNV-1a over
//! 8-byte words). Loading checks the magic, version, sizes and checksum; whether the map
//! fits a parameter set is decided by the caller from [`LossMap::machine`] and
//! [`LossMap::steps`], which come from the header values exactly.

use super::LossMap;
use crate::machine::Machine;
use crate::params::{BatteryParams, MachineParams};
use std::fmt;

/// First bytes of a loss-map file.
pub const MAGIC: &[u8; 4] = b"RBLM";
/// Version of the layout; bumped whenever it changes.
pub const FORMAT_VERSION: u32 = 2;
/// Bytes before the per-column data: all [`LossMap::peek_key`] reads.
pub const HEADER: usize = 4 + 4 + 12 * 8 + 2 * 8 + 2 * 8;

/// Why bytes are not a loss map.
#[derive(Debug, Clone, PartialEq)]
pub enum MapFileError {
    /// Not `RBLM` at the start, or shorter than a header.
    NotAMap,
    /// Written in another layout version.
    Version(u32),
    /// The sizes in the header do not match the length.
    Size { expected: usize, actual: usize },
    /// The checksum does not match the content.
    Checksum,
}

impl fmt::Display for MapFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MapFileError::NotAMap => write!(
                f,
                "not a RegenBlend loss map (bad magic bytes or too short)"
            ),
            MapFileError::Version(v) => {
                write!(
                    f,
                    "loss-map format version {v}, this build reads {FORMAT_VERSION}"
                )
            }
            MapFileError::Size { expected, actual } => {
                write!(
                    f,
                    "loss map of {actual} bytes, its header describes {expected}"
                )
            }
            MapFileError::Checksum => write!(f, "loss-map checksum mismatch (corrupt file)"),
        }
    }
}

impl std::error::Error for MapFileError {}

/// FNV-1a over 8-byte little-endian words (a trailing partial word zero-padded).
pub fn checksum(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut words = bytes.chunks_exact(8);
    for w in &mut words {
        h = (h ^ u64::from_le_bytes(w.try_into().expect("8 bytes"))).wrapping_mul(0x100_0000_01b3);
    }
    let rest = words.remainder();
    if !rest.is_empty() {
        let mut last = [0u8; 8];
        last[..rest.len()].copy_from_slice(rest);
        h = (h ^ u64::from_le_bytes(last)).wrapping_mul(0x100_0000_01b3);
    }
    h
}

/// The twelve values a loss map is built from, in file order: the eight machine
/// parameters in declaration order, V_bat, R_bat, the torque step and the speed step.
pub fn map_inputs(machine: &Machine, torque_step_nm: f64, speed_step_rad_s: f64) -> [f64; 12] {
    let m = &machine.machine;
    let b = &machine.battery;
    [
        m.pole_pairs,
        m.copper_resistance_ohm,
        m.iron_resistance_ohm,
        m.d_inductance_h,
        m.q_inductance_h,
        m.rotor_flux_wb,
        m.current_limit_a,
        m.duty_limit,
        b.open_circuit_voltage_v,
        b.internal_resistance_ohm,
        torque_step_nm,
        speed_step_rad_s,
    ]
}

/// The machine of [`map_inputs`] values; the battery's capacities and initial SOC, which
/// no map reads, at their defaults.
pub fn machine_of_map_inputs(k: &[f64; 12]) -> Machine {
    Machine::new(
        MachineParams {
            pole_pairs: k[0],
            copper_resistance_ohm: k[1],
            iron_resistance_ohm: k[2],
            d_inductance_h: k[3],
            q_inductance_h: k[4],
            rotor_flux_wb: k[5],
            current_limit_a: k[6],
            duty_limit: k[7],
        },
        BatteryParams {
            open_circuit_voltage_v: k[8],
            internal_resistance_ohm: k[9],
            ..BatteryParams::default()
        },
    )
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn word(&mut self) -> [u8; 8] {
        let w = self.bytes[self.at..self.at + 8]
            .try_into()
            .expect("8 bytes");
        self.at += 8;
        w
    }
    fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.word())
    }
    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.word())
    }
}

impl LossMap {
    /// The map as bytes (see the module documentation). An IPM's map only: the header
    /// names the machine a map was built from, which a measured map has not.
    pub fn to_bytes(&self) -> Vec<u8> {
        assert_eq!(
            self.origin,
            super::MapOrigin::Ipm,
            "a measured map travels as its CSV file, not as loss-map bytes"
        );
        let mut out = Vec::with_capacity(HEADER + self.memory_bytes() + 8);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        let mut put = |x: f64| out.extend_from_slice(&x.to_le_bytes());
        map_inputs(&self.machine, self.torque_step, self.speed_step)
            .into_iter()
            .for_each(&mut put);
        put(self.torque_min);
        put(self.max_speed);
        out.extend_from_slice(&(self.n_torque as u64).to_le_bytes());
        out.extend_from_slice(&(self.n_speed as u64).to_le_bytes());
        for &(lo, hi) in &self.column_range {
            out.extend_from_slice(&lo.to_le_bytes());
            out.extend_from_slice(&hi.to_le_bytes());
        }
        for node in &self.nodes {
            for x in node {
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
        let sum = checksum(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        out
    }

    /// The machine, torque step and speed step in the header of map bytes, without
    /// reading the rest (None if `bytes` do not start with a valid header).
    pub fn peek_key(bytes: &[u8]) -> Option<(Machine, f64, f64)> {
        if bytes.len() < HEADER || &bytes[..4] != MAGIC {
            return None;
        }
        if u32::from_le_bytes(bytes[4..8].try_into().expect("4 bytes")) != FORMAT_VERSION {
            return None;
        }
        let mut r = Reader { bytes, at: 8 };
        let k: [f64; 12] = std::array::from_fn(|_| r.f64());
        let machine = machine_of_map_inputs(&k);
        Some((machine, k[10], k[11]))
    }

    /// Reads [`LossMap::to_bytes`] back: the map with the machine of its header (the
    /// battery's capacities and initial SOC, which no map reads, at their defaults).
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, MapFileError> {
        let (map, rest) = Self::from_bytes_prefix(bytes)?;
        if !rest.is_empty() {
            return Err(MapFileError::Size {
                expected: bytes.len() - rest.len(),
                actual: bytes.len(),
            });
        }
        Ok(map)
    }

    /// [`LossMap::from_bytes`] of the map at the start of `bytes`, and the bytes after it
    /// (what a file that carries more than the map holds next).
    pub fn from_bytes_prefix(bytes: &[u8]) -> Result<(Self, &[u8]), MapFileError> {
        if bytes.len() < HEADER + 8 || &bytes[..4] != MAGIC {
            return Err(MapFileError::NotAMap);
        }
        let version = u32::from_le_bytes(bytes[4..8].try_into().expect("4 bytes"));
        if version != FORMAT_VERSION {
            return Err(MapFileError::Version(version));
        }
        let (machine, torque_step, speed_step) =
            Self::peek_key(bytes).ok_or(MapFileError::NotAMap)?;
        let mut r = Reader {
            bytes,
            at: 8 + 12 * 8,
        };
        let torque_min = r.f64();
        let max_speed = r.f64();
        let (n_torque, n_speed) = (r.u64(), r.u64());
        let expected = (n_speed as u128) * 16
            + (n_speed as u128) * (n_torque as u128) * 16
            + HEADER as u128
            + 8;
        if expected > bytes.len() as u128 || n_torque < 2 || n_speed < 2 {
            return Err(MapFileError::Size {
                expected: expected.min(usize::MAX as u128) as usize,
                actual: bytes.len(),
            });
        }
        let (bytes, rest) = bytes.split_at(expected as usize);
        let mut r = Reader { bytes, at: r.at };
        let body = bytes.len() - 8;
        let sum = u64::from_le_bytes(bytes[body..].try_into().expect("8 bytes"));
        if checksum(&bytes[..body]) != sum {
            return Err(MapFileError::Checksum);
        }
        let (n_torque, n_speed) = (n_torque as usize, n_speed as usize);
        let column_range = (0..n_speed).map(|_| (r.f64(), r.f64())).collect();
        let nodes = (0..n_speed * n_torque)
            .map(|_| [r.f64(), r.f64()])
            .collect();
        let map = Self {
            machine,
            origin: super::MapOrigin::Ipm,
            torque_step,
            speed_step,
            torque_min,
            n_torque,
            n_speed,
            max_speed,
            column_range,
            nodes,
        };
        Ok((map, rest))
    }

    /// The machine the map was built for.
    pub fn machine(&self) -> &Machine {
        &self.machine
    }

    /// (torque step, speed step), N·m and rad/s.
    pub fn steps(&self) -> (f64, f64) {
        (self.torque_step, self.speed_step)
    }
}
