//! Packs an FMU archive with reproducible bytes. Used by the workspace `build.rs`
//! (`#[path]`-included, since a build script cannot depend on the crate it builds) and
//! tested by `modelDescription/tests/pack.rs`.
//!
//! Reproducible: entries sorted by name, forward slashes only, every timestamp
//! 1980-01-01 00:00:00, permissions 0644 (0755 for shared libraries), Unix host system,
//! deflate level 6 — nothing depends on the host, the clock or the file system order.

use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// Every file under `root` as (archive name with forward slashes, path on disk).
pub fn collect(root: &Path) -> std::io::Result<Vec<(String, PathBuf)>> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<(String, PathBuf)>) -> std::io::Result<()> {
        for entry in std::fs::read_dir(dir)? {
            let path = entry?.path();
            if path.is_dir() {
                walk(root, &path, out)?;
            } else {
                let rel = path.strip_prefix(root).expect("under root");
                let name: Vec<String> = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                out.push((name.join("/"), path));
            }
        }
        Ok(())
    }
    let mut out = Vec::new();
    walk(root, root, &mut out)?;
    out.sort();
    Ok(out)
}

/// The archive bytes of `files` (name, content); names must use forward slashes.
pub fn pack(files: &[(String, Vec<u8>)]) -> Result<Vec<u8>, String> {
    let mut sorted: Vec<&(String, Vec<u8>)> = files.iter().collect();
    sorted.sort_by(|a, b| a.0.cmp(&b.0));
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    for (name, bytes) in sorted {
        if name.contains('\\') || name.starts_with('/') || name.is_empty() {
            return Err(format!("bad archive path {name:?}"));
        }
        let mode = if name.ends_with(".so") { 0o755 } else { 0o644 };
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .compression_level(Some(6))
            .last_modified_time(DateTime::DEFAULT)
            .unix_permissions(mode);
        zip.start_file(name.as_str(), options)
            .map_err(|e| format!("{name}: {e}"))?;
        zip.write_all(bytes).map_err(|e| format!("{name}: {e}"))?;
    }
    let cursor = zip
        .finish()
        .map_err(|e| format!("finishing the archive: {e}"))?;
    Ok(cursor.into_inner())
}
