//! The file of table-mode tables the FMU ships in `resources/` ([`super::cache::SHIPPED_MAP_FILE`]):
//! the loss map ([`LossMap::to_bytes`], unchanged, with its own header and checksum) and
//! after it what the blender derives from the map — the boundary table
//! ([`BoundaryTable::from_loss_map`]) and the optimal strategy's column torques
//! ([`SmoothOptimum::build`]) — so that the first instantiation of a process reads them
//! instead of deriving them. They are written by the same code that derives them, so
//! reading gives the same bits (`tests/cache.rs`).
//!
//! Layout of the part after the map, little-endian: `RBDT`, its version (u32), the number
//! of boundary rows (u64), the rows (4 f64 each: P1, P2, P4, P6), the number of optimum
//! columns (u64), the column torques (f64), then a checksum of this part before it (u64,
//! the map file's FNV-1a).

use super::boundary_table::BoundaryTable;
use super::cache::Tables;
use super::optimal::SmoothOptimum;
use crate::machine::{map_file_checksum, LossMap, MapFileError};
use std::fmt;
use std::sync::Arc;

/// First bytes of the derived part.
pub const DERIVED_MAGIC: &[u8; 4] = b"RBDT";
/// Version of the derived part's layout; bumped whenever it (or the derivation) changes.
pub const DERIVED_VERSION: u32 = 1;

/// Why bytes are not a tables file.
#[derive(Debug, Clone, PartialEq)]
pub enum TablesFileError {
    /// The loss map at the start is not one.
    Map(MapFileError),
    /// Nothing, or not `RBDT`, after the map: a file of an older build (the map alone).
    NoDerivedTables,
    /// Derived tables of another layout version.
    DerivedVersion(u32),
    /// Derived tables whose size or row counts do not fit the map.
    DerivedSize,
    /// Derived tables whose checksum does not match.
    DerivedChecksum,
}

impl fmt::Display for TablesFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TablesFileError::Map(e) => write!(f, "{e}"),
            TablesFileError::NoDerivedTables => write!(
                f,
                "no derived tables after the loss map (a file of an older build: pack the \
                 FMU again)"
            ),
            TablesFileError::DerivedVersion(v) => write!(
                f,
                "derived-tables version {v}, this build reads {DERIVED_VERSION}"
            ),
            TablesFileError::DerivedSize => {
                write!(f, "derived tables of the wrong size for their loss map")
            }
            TablesFileError::DerivedChecksum => {
                write!(
                    f,
                    "the derived tables' checksum does not match their content"
                )
            }
        }
    }
}

impl std::error::Error for TablesFileError {}

/// The tables file of `map`: the map's bytes, then the tables derived from it.
pub fn to_bytes(map: &LossMap) -> Vec<u8> {
    let boundaries = BoundaryTable::from_loss_map(map);
    let optimum = SmoothOptimum::build(map);
    let mut out = map.to_bytes();
    let start = out.len();
    out.extend_from_slice(DERIVED_MAGIC);
    out.extend_from_slice(&DERIVED_VERSION.to_le_bytes());
    out.extend_from_slice(&(boundaries.rows().len() as u64).to_le_bytes());
    for x in boundaries.rows().iter().flatten() {
        out.extend_from_slice(&x.to_le_bytes());
    }
    out.extend_from_slice(&(optimum.torques().len() as u64).to_le_bytes());
    for x in optimum.torques() {
        out.extend_from_slice(&x.to_le_bytes());
    }
    let sum = map_file_checksum(&out[start..]);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// Reads [`to_bytes`] back into the tables the blender uses.
pub fn from_bytes(bytes: &[u8]) -> Result<Tables, TablesFileError> {
    let (map, rest) = LossMap::from_bytes_prefix(bytes).map_err(TablesFileError::Map)?;
    if rest.len() < 8 || &rest[..4] != DERIVED_MAGIC {
        return Err(TablesFileError::NoDerivedTables);
    }
    let version = u32::from_le_bytes(rest[4..8].try_into().expect("4 bytes"));
    if version != DERIVED_VERSION {
        return Err(TablesFileError::DerivedVersion(version));
    }
    // The rest in 8-byte words: row count, rows, column count, columns, checksum.
    let body = &rest[8..];
    if body.len() % 8 != 0 {
        return Err(TablesFileError::DerivedSize);
    }
    let words: Vec<u64> = body
        .chunks_exact(8)
        .map(|w| u64::from_le_bytes(w.try_into().expect("8 bytes")))
        .collect();
    use TablesFileError::DerivedSize;
    let count = |at: usize| words.get(at).and_then(|&n| usize::try_from(n).ok());
    let n_rows = count(0).ok_or(DerivedSize)?;
    let columns_at = n_rows
        .checked_mul(4)
        .and_then(|n| n.checked_add(1))
        .ok_or(DerivedSize)?;
    let n_columns = count(columns_at).ok_or(DerivedSize)?;
    if columns_at
        .checked_add(n_columns)
        .and_then(|n| n.checked_add(2))
        != Some(words.len())
    {
        return Err(DerivedSize);
    }
    let sum = words[words.len() - 1];
    if map_file_checksum(&rest[..rest.len() - 8]) != sum {
        return Err(TablesFileError::DerivedChecksum);
    }
    let rows = words[1..columns_at]
        .chunks_exact(4)
        .map(|r| std::array::from_fn(|k| f64::from_bits(r[k])))
        .collect();
    let torques = words[columns_at + 1..words.len() - 1]
        .iter()
        .map(|&w| f64::from_bits(w))
        .collect();
    let boundaries = BoundaryTable::from_rows(&map, rows).ok_or(DerivedSize)?;
    let optimum = SmoothOptimum::from_torques(&map, torques).ok_or(DerivedSize)?;
    Ok(Tables {
        loss_map: Some(Arc::new(map)),
        boundaries: Arc::new(boundaries),
        optimum: Some(Arc::new(optimum)),
    })
}
