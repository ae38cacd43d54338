//! The blender's fixed tables (loss map, boundary table), the exact key they are built
//! from, and a bounded, thread-safe, process-wide cache of them, so that a second instance
//! with the same machine does not build them again.
//!
//! What the tables depend on: the machine parameters (all eight), the battery's
//! open-circuit voltage and internal resistance (the duty limit of eq 7 acts on
//! v_bus = V_bat − R_bat i_bus, and eq 5 turns terminal power into bus current), the loss
//! model and the resolution (the torque step in table mode only). Nothing else reaches
//! [`LossMap::build`] or the boundary solves: not the battery's capacities or initial SOC,
//! the vehicle, the modelling options, the strategy or the motoring limit
//! (`tests/blend.rs` checks both directions, bit for bit). A [`TableKey`] holds exactly
//! these values, as bits, and the tables are built from the machine the key describes,
//! so a cached entry is bit for bit what a fresh build for any parameter set with that
//! key gives.
//!
//! The cache holds immutable tables behind `Arc`: an entry is never changed after it is
//! built, only dropped (least recently used first) when the cache is over
//! [`CACHE_MAX_ENTRIES`] entries or [`CACHE_MAX_BYTES`] bytes. Two threads missing the
//! same key at once both build it (the builds are identical) and the first stored is
//! kept. Which entry a blender got, and whether it was cached, cannot be seen in any
//! result. The cache is emptied when the last [`Lease`] (held by each co-simulation model)
//! is dropped, so that an FMU library unloaded after its last instance leaks nothing.

use super::blender::{BlendError, BlendSettings, LossModel};
use super::boundary_table::BoundaryTable;
use super::optimal::SmoothOptimum;
use crate::machine::{
    machine_of_map_inputs, map_inputs, max_speed, LossMap, LossMapError, Machine, MAP_FILE_HEADER,
    MAX_BOUNDARY_ROWS,
};
use std::io::Read;
use std::path::Path;
use std::sync::{Arc, Mutex};

/// Most entries the process cache keeps.
pub const CACHE_MAX_ENTRIES: usize = 64;
/// Most bytes of tables the process cache keeps (an entry larger than this is not kept).
pub const CACHE_MAX_BYTES: usize = 256 << 20;

/// Everything the fixed tables are built from, as the bits of each value (so 0.0 and
/// −0.0, or two NaNs, are different keys: equal keys mean identical inputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TableKey {
    /// The eight [`MachineParams`] in declaration order, V_bat, R_bat, the torque step
    /// (0 in exact mode, which has no loss map) and the speed step.
    bits: [u64; 12],
    exact: bool,
}

impl TableKey {
    /// The key of the tables `settings` asks for, for `machine`.
    pub fn new(machine: &Machine, settings: &BlendSettings) -> Self {
        let exact = settings.loss_model == LossModel::Exact;
        let torque_step = if exact {
            0.0
        } else {
            settings.table_torque_step_nm
        };
        let values = map_inputs(machine, torque_step, settings.table_speed_step_rad_s);
        Self {
            bits: values.map(f64::to_bits),
            exact,
        }
    }

    /// The machine the tables are built from: the key's values, the battery's other
    /// fields (which no table reads) at their defaults.
    pub fn machine(&self) -> Machine {
        machine_of_map_inputs(&self.bits.map(f64::from_bits))
    }

    /// The loss model.
    pub fn loss_model(&self) -> LossModel {
        if self.exact {
            LossModel::Exact
        } else {
            LossModel::Table
        }
    }

    /// Loss-map torque step (table mode) and speed step, N·m and rad/s.
    pub fn steps(&self) -> (f64, f64) {
        (f64::from_bits(self.bits[10]), f64::from_bits(self.bits[11]))
    }
}

/// The tables a blender reads and never changes: the loss map (table mode), the
/// boundary table and (table mode) the optimal strategy's torque per speed column, read
/// off the loss map. Cheap to clone (three `Arc`s).
#[derive(Debug, Clone, PartialEq)]
pub struct Tables {
    pub loss_map: Option<Arc<LossMap>>,
    pub boundaries: Arc<BoundaryTable>,
    pub optimum: Option<Arc<SmoothOptimum>>,
}

impl Tables {
    /// Builds the tables of `key` (no cache): in table mode the loss map and the
    /// boundaries read off it, in exact mode the P1–P6 table solved every speed step.
    pub fn build(key: &TableKey) -> Result<Self, BlendError> {
        let machine = key.machine();
        let (torque_step, speed_step) = key.steps();
        if !(speed_step.is_finite() && speed_step > 0.0) {
            return Err(LossMapError::BadResolution {
                name: "speed step",
                value: speed_step,
            });
        }
        let loss_map = match key.loss_model() {
            LossModel::Table => Some(LossMap::build(&machine, torque_step, speed_step)?),
            LossModel::Exact => None,
        };
        let boundaries = match &loss_map {
            Some(map) => BoundaryTable::from_loss_map(map),
            None => {
                let max_speed = max_speed(&machine);
                let rows = (max_speed / speed_step).ceil() + 1.0;
                if rows.is_nan() || rows > MAX_BOUNDARY_ROWS as f64 {
                    let rows = rows.min(usize::MAX as f64) as usize;
                    return Err(LossMapError::too_large(rows, &machine, max_speed));
                }
                BoundaryTable::build(&machine, max_speed, speed_step)
            }
        };
        Ok(Self::of(loss_map, boundaries))
    }

    /// The tables around a loss map (table mode) or none, and the boundary table.
    pub fn of(loss_map: Option<LossMap>, boundaries: BoundaryTable) -> Self {
        Self {
            optimum: loss_map.as_ref().map(|m| Arc::new(SmoothOptimum::build(m))),
            loss_map: loss_map.map(Arc::new),
            boundaries: Arc::new(boundaries),
        }
    }

    /// Memory held, bytes (what the cache bound counts).
    pub fn memory_bytes(&self) -> usize {
        self.loss_map.as_ref().map_or(0, |m| m.memory_bytes())
            + self.boundaries.memory_bytes()
            + self.optimum.as_ref().map_or(0, |o| o.memory_bytes())
    }
}

/// The process cache: entries in use order, most recent last.
struct Cache {
    entries: Vec<(TableKey, Tables)>,
    bytes: usize,
    /// Live [`Lease`]s.
    leases: usize,
}

static CACHE: Mutex<Cache> = Mutex::new(Cache {
    entries: Vec::new(),
    bytes: 0,
    leases: 0,
});

/// Held by every co-simulation model (`CoSim`, and so every FMU instance and saved FMU
/// state): when the last lease of the process is dropped, the cache is emptied. An FMU
/// host frees its instances before it unloads the library, and a static is never
/// dropped, so without this the cached tables would leak at every unload. The price: a
/// host that frees every instance between runs builds a non-default key again. (Tools
/// that hold no lease, such as the CLI, keep the cache until the process ends.)
#[derive(Debug)]
pub struct Lease(());

impl Lease {
    pub fn new() -> Self {
        cache().leases += 1;
        Lease(())
    }
}

impl Default for Lease {
    fn default() -> Self {
        Self::new()
    }
}

impl Clone for Lease {
    fn clone(&self) -> Self {
        Self::new()
    }
}

impl Drop for Lease {
    fn drop(&mut self) {
        let mut c = cache();
        c.leases -= 1;
        if c.leases == 0 {
            let entries = std::mem::take(&mut c.entries);
            c.bytes = 0;
            drop(c);
            drop(entries); // freed outside the lock
        }
    }
}

fn cache() -> std::sync::MutexGuard<'static, Cache> {
    // The cache is consistent at every unlock (entries are only pushed or removed whole),
    // so a panic elsewhere while holding the lock leaves nothing half-done.
    CACHE.lock().unwrap_or_else(|p| p.into_inner())
}

impl Cache {
    fn get(&mut self, key: &TableKey) -> Option<Tables> {
        let i = self.entries.iter().position(|(k, _)| k == key)?;
        let entry = self.entries.remove(i);
        let tables = entry.1.clone();
        self.entries.push(entry);
        Some(tables)
    }

    /// Stores `tables` under `key` unless present, evicting least recently used entries
    /// to stay within the bounds; returns what the cache holds for `key` (or `tables`
    /// when it is too large to keep).
    fn insert(&mut self, key: TableKey, tables: Tables) -> Tables {
        if let Some(kept) = self.get(&key) {
            return kept;
        }
        let size = tables.memory_bytes();
        if size > CACHE_MAX_BYTES {
            return tables;
        }
        while !self.entries.is_empty()
            && (self.entries.len() >= CACHE_MAX_ENTRIES || self.bytes + size > CACHE_MAX_BYTES)
        {
            let (_, old) = self.entries.remove(0);
            self.bytes -= old.memory_bytes();
        }
        self.bytes += size;
        self.entries.push((key, tables.clone()));
        tables
    }
}

/// The tables of `key`, from the process cache or built (and then cached).
pub fn tables(key: &TableKey) -> Result<Tables, BlendError> {
    if let Some(t) = cache().get(key) {
        return Ok(t);
    }
    // Built outside the lock: other keys are served meanwhile.
    let built = Tables::build(key)?;
    Ok(cache().insert(*key, built))
}

/// Puts tables built elsewhere (e.g. a map shipped with the FMU) into the cache. The
/// caller vouches that they are what [`Tables::build`] gives for `key`.
pub fn insert(key: TableKey, tables: Tables) -> Tables {
    cache().insert(key, tables)
}

/// Whether the cache holds `key` (does not count as a use).
pub fn contains(key: &TableKey) -> bool {
    cache().entries.iter().any(|(k, _)| k == key)
}

/// (entries, bytes) held by the cache now.
pub fn usage() -> (usize, usize) {
    let c = cache();
    (c.entries.len(), c.bytes)
}

/// The file name of the tables the FMU ships in `resources/` (for its packed parameters;
/// [`super::tables_file`] layout: the loss map and what the blender derives from it).
pub const SHIPPED_MAP_FILE: &str = "loss_map.rblm";

/// The key of table-mode tables at a loss map's own machine and steps.
pub fn key_of_map(machine: &Machine, torque_step_nm: f64, speed_step_rad_s: f64) -> TableKey {
    TableKey::new(
        machine,
        &BlendSettings {
            loss_model: LossModel::Table,
            table_torque_step_nm: torque_step_nm,
            table_speed_step_rad_s: speed_step_rad_s,
            ..BlendSettings::default()
        },
    )
}

/// Why a tables file could not be put into the cache: the file and what is wrong.
#[derive(Debug)]
pub struct PreloadError {
    pub path: std::path::PathBuf,
    pub why: PreloadFailure,
}

/// What is wrong with a tables file.
#[derive(Debug)]
pub enum PreloadFailure {
    /// It exists but cannot be read.
    Io(std::io::Error),
    /// Its header is not a loss map of this format version.
    NotALossMap,
    /// Its tables are damaged or of another version.
    Tables(super::tables_file::TablesFileError),
}

impl std::fmt::Display for PreloadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "loss-map file {}: ", self.path.display())?;
        match &self.why {
            PreloadFailure::Io(e) => write!(f, "{e}"),
            PreloadFailure::NotALossMap => {
                write!(f, "not a RegenBlend loss map of this format version")
            }
            PreloadFailure::Tables(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for PreloadError {}

/// Puts the tables in file `path` (the loss map and the tables derived from it,
/// [`super::tables_file`]) into the cache,
/// unless the cache holds its key already (then only the header is read). Ok(false) when
/// the file does not exist or its key was cached; an error names the file and why it is
/// not a loss map.
pub fn preload_map_file(path: &Path) -> Result<bool, PreloadError> {
    let fail = |why| PreloadError {
        path: path.to_path_buf(),
        why,
    };
    let mut file = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(fail(PreloadFailure::Io(e))),
    };
    let mut header = vec![0u8; MAP_FILE_HEADER];
    file.read_exact(&mut header)
        .map_err(|e| fail(PreloadFailure::Io(e)))?;
    let (machine, t, w) =
        LossMap::peek_key(&header).ok_or_else(|| fail(PreloadFailure::NotALossMap))?;
    let key = key_of_map(&machine, t, w);
    if contains(&key) {
        return Ok(false);
    }
    // One allocation of the file's size (growing the buffer would map fresh pages at
    // every doubling: this runs in the first fmi2Instantiate of a process).
    let len = file
        .metadata()
        .map_err(|e| fail(PreloadFailure::Io(e)))?
        .len();
    let mut bytes = Vec::with_capacity(usize::try_from(len).unwrap_or(0).max(header.len()));
    bytes.extend_from_slice(&header);
    file.read_to_end(&mut bytes)
        .map_err(|e| fail(PreloadFailure::Io(e)))?;
    let tables =
        super::tables_file::from_bytes(&bytes).map_err(|e| fail(PreloadFailure::Tables(e)))?;
    insert(key, tables);
    Ok(true)
}
