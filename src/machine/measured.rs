//! A measured machine map: the losses of a machine and its inverter on a torque–speed grid,
//! as a dynamometer or a motor design tool gives them, read from a long-form CSV file into
//! the same [`LossMap`] the IPM model builds, so that P1–P6, the regions and every strategy
//! come from it exactly as they come from the IPM's map.
//!
//! **The file.** One row per grid point; a header row names the columns and their units:
//!
//! | column | meaning |
//! |---|---|
//! | `speed_rpm` or `speed_rad_s` | shaft speed, rpm or rad/s (one of the two) |
//! | `torque_nm` | shaft torque, N·m, positive motoring, negative braking |
//! | `loss_w` or `efficiency` | the loss between the shaft and the DC bus (machine and inverter; the battery's internal resistance is the car's `[battery]`), W; or the efficiency (one of the two): motoring P_bus / P_m in (0, 1], braking P_bus / |P_m| ≤ 1, negative where braking draws power (iron loss above the braking power); ignored where P_m = 0 |
//! | `copper_loss_w`, `iron_loss_w` | optional, together: the split of the loss (an IPM's); with `loss_w` their sum must equal it |
//! | `max_torque_nm`, `min_torque_nm` | optional: the torque envelope at the row's speed (the same on every row of a speed); without them the envelope at a speed is the extent of its rows |
//!
//! Blank lines and lines starting with `#` are skipped. Rows are ordered by speed, then by
//! torque, both ascending; the speeds are evenly spaced from 0 (the last may be closer, the
//! map's top speed); the torques of all rows form one evenly spaced axis, and each speed's
//! rows are a run of it without a hole. `regenblend lossmap` writes exactly this format.
//!
//! **Filling the grid** (documented choices; docs/your-car.md):
//! - a node outside a speed's rows takes the loss of that speed's nearest row (its edge), as
//!   the IPM's map holds the loss at the capability boundary outside it;
//! - from an efficiency η, the loss is P_m (1/η − 1) motoring and |P_m| (1 − η) braking,
//!   P_m = T ω; where P_m = 0 the efficiency says nothing of the loss: on the zero-torque
//!   row it is c + d T² through the rows ±k and ±2k either side (copper loss ∝ T²), at
//!   zero speed a + b ω² through the next two speeds (copper loss constant, iron loss
//!   ∝ ω²), each clamped to [0, the nearer neighbours'].

use super::loss_map::{LossMap, MapOrigin};
use super::model::Machine;
use crate::params::{BatteryParams, MachineParams};
use crate::text::Num;
use std::fmt;
use std::path::Path;

/// rad/s per rpm.
pub const RAD_S_PER_RPM: f64 = std::f64::consts::PI / 30.0;

/// Relative tolerance of the even spacing of an axis, of its step.
const SPACING_TOL: f64 = 1e-6;

/// The columns a map file may have, with their meaning (for the messages).
pub const COLUMNS: [(&str, &str); 9] = [
    ("speed_rpm", "shaft speed, rpm"),
    ("speed_rad_s", "shaft speed, rad/s"),
    ("torque_nm", "shaft torque, N·m"),
    ("loss_w", "loss between shaft and DC bus, W"),
    (
        "efficiency",
        "efficiency as a fraction: P_bus/P_m motoring, P_bus/|P_m| braking",
    ),
    ("copper_loss_w", "copper loss, W"),
    ("iron_loss_w", "iron loss, W"),
    (
        "max_torque_nm",
        "upper torque envelope at the row's speed, N·m",
    ),
    (
        "min_torque_nm",
        "lower torque envelope at the row's speed, N·m",
    ),
];

/// Why a map file cannot be used: the file, and where and what.
#[derive(Debug, Clone, PartialEq)]
pub struct MapError {
    /// The file (or "<string>").
    pub file: String,
    /// The line (1-based) the problem is on, where there is one.
    pub line: Option<usize>,
    /// The column named, where there is one.
    pub column: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for MapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "machine map {}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ", line {l}")?;
        }
        if let Some(c) = &self.column {
            write!(f, ", column {c}")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for MapError {}

/// What the loss of a row is given as.
#[derive(Debug, Clone, Copy, PartialEq)]
enum LossColumn {
    Watts(usize),
    Efficiency(usize),
}

/// The column positions of a header.
#[derive(Debug, Clone, Copy)]
struct Header {
    speed: usize,
    speed_scale: f64,
    torque: usize,
    loss: LossColumn,
    split: Option<(usize, usize)>,
    max_torque: Option<usize>,
    min_torque: Option<usize>,
    count: usize,
}

/// One data row, in SI units.
#[derive(Debug, Clone, Copy)]
struct Row {
    line: usize,
    speed: f64,
    torque: f64,
    /// The loss, W, or None where an efficiency does not define it (P_m = 0).
    loss: Option<f64>,
    split: Option<(f64, f64)>,
    max_torque: Option<f64>,
    min_torque: Option<f64>,
}

/// A measured map as read: the grid, the losses at its nodes and the envelope per speed.
/// [`MeasuredMap::loss_map`] turns it into a [`LossMap`] for a battery.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredMap {
    /// The file it was read from, for messages and descriptions.
    pub file: String,
    /// Speed columns, rad/s: 0, h, 2h, …, the last possibly closer.
    speeds: Vec<f64>,
    /// First torque node and the torque step, N·m, and the number of torque nodes.
    torque_min: f64,
    torque_step: f64,
    n_torque: usize,
    /// Per speed column: the feasible torque range (lo, hi), N·m.
    envelope: Vec<(f64, f64)>,
    /// Per node, speed-major: [copper, iron] when the split is known, else [loss, 0], W.
    nodes: Vec<[f64; 2]>,
    /// Whether the file gave the copper/iron split.
    split_known: bool,
    /// FNV-1a of the grid and its values (the map's identity).
    digest: u64,
}

fn err(file: &str, line: Option<usize>, column: Option<&str>, message: String) -> MapError {
    MapError {
        file: file.to_string(),
        line,
        column: column.map(str::to_string),
        message,
    }
}

fn parse_header(file: &str, line: usize, text: &str) -> Result<Header, MapError> {
    let names: Vec<&str> = text.split(',').map(str::trim).collect();
    let at = |name: &str| names.iter().position(|n| *n == name);
    let known: Vec<&str> = COLUMNS.iter().map(|(n, _)| *n).collect();
    for (k, n) in names.iter().enumerate() {
        if known.contains(n) {
            if names[..k].contains(n) {
                return Err(err(file, Some(line), Some(n), "named twice".into()));
            }
            continue;
        }
        let quantity = [
            "speed",
            "torque",
            "loss",
            "efficiency",
            "copper_loss",
            "iron_loss",
        ]
        .into_iter()
        .find(|q| n.starts_with(&format!("{q}_")) || *n == *q);
        let message = match quantity {
            Some(q) => format!(
                "unknown unit `{}`: the columns are {}",
                n.strip_prefix(q).map_or(*n, |u| u.trim_start_matches('_')),
                describe_columns()
            ),
            None => format!("unknown column: the columns are {}", describe_columns()),
        };
        return Err(err(file, Some(line), Some(n), message));
    }
    let one_of = |a: Option<usize>, b: Option<usize>, what: &str| match (a, b) {
        (Some(_), Some(_)) | (None, None) => Err(err(
            file,
            Some(line),
            None,
            format!("the header must name exactly one {what}"),
        )),
        _ => Ok(()),
    };
    let (rpm, rad) = (at("speed_rpm"), at("speed_rad_s"));
    one_of(rpm, rad, "speed column (speed_rpm or speed_rad_s)")?;
    let (loss, eff) = (at("loss_w"), at("efficiency"));
    let (cu, fe) = (at("copper_loss_w"), at("iron_loss_w"));
    if loss.is_none() && eff.is_none() && cu.is_some() && fe.is_some() {
        // The split alone gives the loss.
    } else {
        one_of(loss, eff, "loss column (loss_w or efficiency)")?;
    }
    if cu.is_some() != fe.is_some() {
        return Err(err(
            file,
            Some(line),
            None,
            "copper_loss_w and iron_loss_w come together (the split of the loss)".into(),
        ));
    }
    if eff.is_some() && cu.is_some() {
        return Err(err(
            file,
            Some(line),
            None,
            "an efficiency map takes no copper/iron split: give loss_w with the split".into(),
        ));
    }
    let torque = at("torque_nm").ok_or_else(|| {
        err(
            file,
            Some(line),
            None,
            "the header must name torque_nm".into(),
        )
    })?;
    Ok(Header {
        speed: rpm.or(rad).expect("one of them"),
        speed_scale: if rpm.is_some() { RAD_S_PER_RPM } else { 1.0 },
        torque,
        loss: match (loss, eff) {
            (Some(k), _) => LossColumn::Watts(k),
            (_, Some(k)) => LossColumn::Efficiency(k),
            // The split alone: the loss is its sum.
            _ => LossColumn::Watts(usize::MAX),
        },
        split: cu.zip(fe),
        max_torque: at("max_torque_nm"),
        min_torque: at("min_torque_nm"),
        count: names.len(),
    })
}

fn describe_columns() -> String {
    COLUMNS
        .iter()
        .map(|(n, d)| format!("{n} ({d})"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn parse_row(
    file: &str,
    line: usize,
    text: &str,
    h: &Header,
    names: &[&str],
) -> Result<Row, MapError> {
    let cells: Vec<&str> = text.split(',').map(str::trim).collect();
    if cells.len() != h.count {
        return Err(err(
            file,
            Some(line),
            None,
            format!(
                "{} values, the header names {} columns",
                cells.len(),
                h.count
            ),
        ));
    }
    let value = |k: usize| -> Result<f64, MapError> {
        let cell = cells[k];
        let v: f64 = cell.parse().map_err(|_| {
            err(
                file,
                Some(line),
                Some(names[k]),
                format!("`{cell}` is not a number"),
            )
        })?;
        if !v.is_finite() {
            return Err(err(
                file,
                Some(line),
                Some(names[k]),
                format!("{cell}: must be finite"),
            ));
        }
        Ok(v)
    };
    let speed = value(h.speed)? * h.speed_scale;
    if speed < 0.0 {
        return Err(err(
            file,
            Some(line),
            Some(names[h.speed]),
            format!(
                "{}: speeds are ≥ 0 (forward rotation)",
                Num(speed / h.speed_scale)
            ),
        ));
    }
    let torque = value(h.torque)?;
    // A loss column's value: a number, ≥ 0.
    let loss_value = |k: usize| -> Result<f64, MapError> {
        let x = value(k)?;
        if x < 0.0 {
            return Err(err(
                file,
                Some(line),
                Some(names[k]),
                format!("{}: a loss is ≥ 0", Num(x)),
            ));
        }
        Ok(x)
    };
    let split = match h.split {
        Some((c, i)) => Some((loss_value(c)?, loss_value(i)?)),
        None => None,
    };
    let loss = match h.loss {
        LossColumn::Watts(usize::MAX) => split.map(|(a, b)| a + b),
        LossColumn::Watts(k) => {
            let x = loss_value(k)?;
            if let Some((cu, fe)) = split {
                if (cu + fe - x).abs() > 1e-6 * x.max(1.0) {
                    return Err(err(
                        file,
                        Some(line),
                        Some(names[k]),
                        format!(
                            "{}: copper_loss_w + iron_loss_w = {} should equal it",
                            Num(x),
                            Num(cu + fe)
                        ),
                    ));
                }
            }
            Some(x)
        }
        LossColumn::Efficiency(k) => {
            let eta = value(k)?;
            let p_m = torque * speed;
            let bad = |why: String| Err(err(file, Some(line), Some(names[k]), why));
            if eta > 1.0 {
                let hint = if eta <= 100.0 {
                    " (a percentage? write the fraction)"
                } else {
                    ""
                };
                return bad(format!("{}: an efficiency above 1{hint}", Num(eta)));
            }
            if p_m > 0.0 && eta <= 0.0 {
                return bad(format!(
                    "{}: motoring, the efficiency lies in (0, 1] (give loss_w where it does not)",
                    Num(eta)
                ));
            }
            if p_m == 0.0 {
                None // no power converted: the efficiency says nothing of the loss
            } else if p_m > 0.0 {
                Some(p_m * (1.0 / eta - 1.0))
            } else {
                // Braking: eta = P_bus / |P_m|, negative where the machine draws power.
                Some(-p_m * (1.0 - eta))
            }
        }
    };
    Ok(Row {
        line,
        speed,
        torque,
        loss,
        split,
        max_torque: h.max_torque.map(value).transpose()?,
        min_torque: h.min_torque.map(value).transpose()?,
    })
}

/// FNV-1a over the bits of `values`.
fn digest(values: impl Iterator<Item = f64>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for v in values {
        h = (h ^ v.to_bits()).wrapping_mul(0x100_0000_01b3);
    }
    h
}

impl MeasuredMap {
    /// Reads a map file (see the module documentation).
    pub fn read(path: &Path) -> Result<Self, MapError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| err(&file, None, None, format!("cannot read: {e}")))?;
        Self::parse(&text, &file)
    }

    /// Reads map text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, MapError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(k, l)| (k + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (header_line, header_text) = lines
            .next()
            .ok_or_else(|| err(file, None, None, "no header row".into()))?;
        let h = parse_header(file, header_line, header_text)?;
        let names: Vec<&str> = header_text.split(',').map(str::trim).collect();
        let rows: Vec<Row> = lines
            .map(|(n, l)| parse_row(file, n, l, &h, &names))
            .collect::<Result<_, _>>()?;
        if rows.len() < 4 {
            return Err(err(
                file,
                None,
                None,
                format!(
                    "{} rows: a map needs two speeds and two torques at least",
                    rows.len()
                ),
            ));
        }
        Self::from_rows(file, &h, &names, rows)
    }

    fn from_rows(file: &str, h: &Header, names: &[&str], rows: Vec<Row>) -> Result<Self, MapError> {
        let speed_col = Some(names[h.speed]);
        let torque_col = Some(names[h.torque]);
        // Speed blocks, in order.
        let mut blocks: Vec<(f64, Vec<Row>)> = Vec::new();
        for r in rows {
            let last_speed = blocks.last().map(|(s, _)| *s);
            if last_speed == Some(r.speed) {
                let block = &mut blocks.last_mut().expect("a block").1;
                let last = block.last().expect("a block has a row");
                if r.torque == last.torque {
                    return Err(err(
                        file,
                        Some(r.line),
                        torque_col,
                        format!(
                            "duplicate point: torque {} at this speed is on line {} too",
                            Num(r.torque),
                            last.line
                        ),
                    ));
                }
                if r.torque < last.torque {
                    return Err(err(
                        file,
                        Some(r.line),
                        torque_col,
                        format!(
                            "{} after {} (line {}): rows are ordered by speed, then by torque \
                             ascending",
                            Num(r.torque),
                            Num(last.torque),
                            last.line
                        ),
                    ));
                }
                block.push(r);
            } else if let Some(s) = last_speed.filter(|&s| r.speed < s) {
                let shown = |x: f64| Num(x / h.speed_scale);
                let message = if blocks.iter().any(|(b, _)| *b == r.speed) {
                    format!(
                        "{} again after {}: each speed's rows together (a duplicate speed)",
                        shown(r.speed),
                        shown(s)
                    )
                } else {
                    format!(
                        "{} after {}: rows are ordered by speed ascending",
                        shown(r.speed),
                        shown(s)
                    )
                };
                return Err(err(file, Some(r.line), speed_col, message));
            } else {
                blocks.push((r.speed, vec![r]));
            }
        }
        let shown = |x: f64| Num(x / h.speed_scale);
        // The speed axis: 0, step, 2 step, …, the last possibly closer.
        if blocks[0].0 != 0.0 {
            return Err(err(
                file,
                Some(blocks[0].1[0].line),
                speed_col,
                format!(
                    "the first speed is {}: the map starts at 0 (standstill; an efficiency map's \
                     zero-speed rows take the next speed's losses)",
                    shown(blocks[0].0)
                ),
            ));
        }
        if blocks.len() < 2 {
            return Err(err(
                file,
                None,
                speed_col,
                "one speed only: a map needs two at least".into(),
            ));
        }
        let step = blocks[1].0;
        let n = blocks.len();
        for (j, (s, b)) in blocks.iter().enumerate() {
            let expected = j as f64 * step;
            let last = j == n - 1;
            let off = (s - expected).abs() > SPACING_TOL * step;
            if off && !(last && *s < expected && *s > expected - step) {
                return Err(err(
                    file,
                    Some(b[0].line),
                    speed_col,
                    format!(
                        "{}: the speeds are not evenly spaced ({} expected, every {} from 0; only \
                         the last may be closer); a hole or an uneven axis",
                        shown(*s),
                        shown(expected),
                        shown(step)
                    ),
                ));
            }
        }
        // The torque axis: the union of the rows' torques, evenly spaced.
        let mut axis: Vec<f64> = blocks
            .iter()
            .flat_map(|(_, b)| b.iter().map(|r| r.torque))
            .collect();
        axis.sort_by(f64::total_cmp);
        axis.dedup();
        if axis.len() < 2 {
            return Err(err(
                file,
                None,
                torque_col,
                "one torque only: a map needs two at least".into(),
            ));
        }
        let t_step = axis[1] - axis[0];
        let t_min = axis[0];
        for (i, &t) in axis.iter().enumerate() {
            let expected = t_min + i as f64 * t_step;
            if (t - expected).abs() > SPACING_TOL * t_step {
                let line = blocks
                    .iter()
                    .flat_map(|(_, b)| b.iter())
                    .find(|r| r.torque == t)
                    .map(|r| r.line);
                return Err(err(
                    file,
                    line,
                    torque_col,
                    format!(
                        "{}: the torques are not evenly spaced ({} expected, every {} from {})",
                        Num(t),
                        Num(expected),
                        Num(t_step),
                        Num(t_min)
                    ),
                ));
            }
        }
        let n_torque = axis.len();
        let index = |t: f64| ((t - t_min) / t_step).round() as usize;
        // Each speed's rows: a run of the axis without a hole.
        for (s, b) in &blocks {
            for pair in b.windows(2) {
                let (a, c) = (index(pair[0].torque), index(pair[1].torque));
                if c != a + 1 {
                    return Err(err(
                        file,
                        Some(pair[1].line),
                        torque_col,
                        format!(
                            "hole at speed {}: no row at torque {} between {} (line {}) and {}",
                            shown(*s),
                            Num(t_min + (a + 1) as f64 * t_step),
                            Num(pair[0].torque),
                            pair[0].line,
                            Num(pair[1].torque)
                        ),
                    ));
                }
            }
        }
        // The envelope per speed.
        let mut envelope = Vec::with_capacity(n);
        for (s, b) in &blocks {
            let (first, last) = (b[0].torque, b[b.len() - 1].torque);
            let pick = |get: fn(&Row) -> Option<f64>, col: Option<usize>, dflt: f64| {
                let Some(k) = col else {
                    return Ok(dflt);
                };
                let v = get(&b[0]).expect("the column is present");
                for r in b {
                    let x = get(r).expect("the column is present");
                    if x != v {
                        return Err(err(
                            file,
                            Some(r.line),
                            Some(names[k]),
                            format!(
                                "{} differs from {} on line {}: the envelope is one value per speed",
                                Num(x),
                                Num(v),
                                b[0].line
                            ),
                        ));
                    }
                }
                if v < first - t_step * (1.0 + SPACING_TOL)
                    || v > last + t_step * (1.0 + SPACING_TOL)
                {
                    return Err(err(
                        file,
                        Some(b[0].line),
                        Some(names[k]),
                        format!(
                            "{} at speed {} lies more than a torque step beyond the rows there \
                             ({} to {}): the loss is not known there",
                            Num(v),
                            shown(*s),
                            Num(first),
                            Num(last)
                        ),
                    ));
                }
                Ok(v)
            };
            let lo = pick(|r| r.min_torque, h.min_torque, first)?;
            let hi = pick(|r| r.max_torque, h.max_torque, last)?;
            if lo > hi {
                return Err(err(
                    file,
                    Some(b[0].line),
                    None,
                    format!(
                        "at speed {} the envelope is empty: min_torque_nm {} above max_torque_nm {}",
                        shown(*s),
                        Num(lo),
                        Num(hi)
                    ),
                ));
            }
            if *s > 0.0 && lo >= 0.0 {
                return Err(err(
                    file,
                    Some(b[0].line),
                    torque_col,
                    format!(
                        "missing braking quadrant at speed {}: no negative torque (the map needs \
                         the braking half for regeneration)",
                        shown(*s)
                    ),
                ));
            }
            envelope.push((lo, hi));
        }
        // The nodes: each speed's rows, held at its edges; losses an efficiency leaves open
        // filled from neighbours (module documentation).
        let split_known = h.split.is_some();
        let mut losses: Vec<Vec<Option<[f64; 2]>>> = blocks
            .iter()
            .map(|(_, b)| {
                let mut column = vec![None; n_torque];
                for r in b {
                    column[index(r.torque)] = r
                        .split
                        .map(|(cu, fe)| [cu, fe])
                        .or(r.loss.map(|l| [l, 0.0]));
                }
                column
            })
            .collect();
        let known =
            |c: &[Option<[f64; 2]>], i: Option<usize>| i.and_then(|i| c.get(i).copied().flatten());
        for (j, (s, b)) in blocks.iter().enumerate() {
            if *s == 0.0 {
                continue;
            }
            let (i0, i1) = (index(b[0].torque), index(b[b.len() - 1].torque));
            for i in i0..=i1 {
                if losses[j][i].is_some() {
                    continue;
                }
                // The zero-torque row: c + d T² through the torques either side, from the
                // pairs ±k and ±2k (copper loss ∝ T²), or the mean of ±k, or one neighbour.
                let c = &losses[j];
                let at = |d: isize| {
                    let k = i as isize + d;
                    (k >= i0 as isize && k <= i1 as isize).then_some(k as usize)
                };
                let pair = |d: isize| known(c, at(-d)).zip(known(c, at(d)));
                let mean =
                    |(a, b): ([f64; 2], [f64; 2])| [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
                losses[j][i] = match (pair(1).map(mean), pair(2).map(mean)) {
                    (Some(m1), Some(m2)) => Some(std::array::from_fn(|q| {
                        ((4.0 * m1[q] - m2[q]) / 3.0).clamp(0.0, m1[q])
                    })),
                    (Some(m1), None) => Some(m1),
                    _ => known(c, at(-1)).or(known(c, at(1))),
                };
            }
        }
        // Zero speed, where the efficiency left the loss open: a + b ω² through the next
        // two speeds (copper loss constant, iron loss ∝ ω², at low speed), or the next one.
        for i in 0..n_torque {
            if losses[0][i].is_none() {
                losses[0][i] = match (losses[1][i], losses.get(2).and_then(|c| c[i])) {
                    (Some(l1), Some(l2)) => Some(std::array::from_fn(|q| {
                        ((4.0 * l1[q] - l2[q]) / 3.0).clamp(0.0, l1[q])
                    })),
                    (l1, _) => l1,
                };
            }
        }
        let mut nodes = Vec::with_capacity(n * n_torque);
        for (j, (s, b)) in blocks.iter().enumerate() {
            let (i0, i1) = (index(b[0].torque), index(b[b.len() - 1].torque));
            for i in 0..n_torque {
                let v = losses[j][i.clamp(i0, i1)].ok_or_else(|| {
                    err(
                        file,
                        Some(b[0].line),
                        None,
                        format!(
                            "at speed {} the loss at torque {} is not defined (an efficiency \
                             map whose only rows there convert no power)",
                            shown(*s),
                            Num(t_min + i as f64 * t_step)
                        ),
                    )
                })?;
                nodes.push(v);
            }
        }
        // Interior speeds exactly on the grid; the top speed just below the last node when
        // it is on the grid, so that ceil(top / step) + 1 counts the columns (as every table
        // built on a loss map's speed grid does).
        let top = blocks[n - 1].0.min((n - 1) as f64 * step * (1.0 - 1e-12));
        let speeds: Vec<f64> = (0..n)
            .map(|j| if j + 1 == n { top } else { j as f64 * step })
            .collect();
        let digest = digest(
            speeds
                .iter()
                .copied()
                .chain([t_min, t_step])
                .chain(envelope.iter().flat_map(|&(a, b)| [a, b]))
                .chain(nodes.iter().flatten().copied())
                .chain([f64::from(u8::from(split_known))]),
        );
        Ok(Self {
            file: file.to_string(),
            speeds,
            torque_min: t_min,
            torque_step: t_step,
            n_torque,
            envelope,
            nodes,
            split_known,
            digest,
        })
    }

    /// Whether the file gave the copper/iron split of the loss (an IPM's); without it a
    /// [`LossMap`] of this map reports the whole loss as copper loss and its origin says so.
    pub fn split_known(&self) -> bool {
        self.split_known
    }

    /// The map's identity: a hash of its grid and values.
    pub fn digest(&self) -> u64 {
        self.digest
    }

    /// The highest speed of the map, rad/s.
    pub fn max_speed_rad_s(&self) -> f64 {
        *self.speeds.last().expect("two speeds at least")
    }

    /// (torque step, speed step), N·m and rad/s.
    pub fn steps(&self) -> (f64, f64) {
        (self.torque_step, self.speeds[1])
    }

    /// The loss map of this machine behind `battery` (eq 5 turns the terminal power into
    /// the bus current), on the map's own grid or, where `resolution` (torque step N·m,
    /// speed step rad/s: the blender's table resolution) is finer in either direction, on
    /// that grid: the nodes and the envelope resampled by cubic convolution (Keys'
    /// Catmull–Rom kernel, exact for quadratics), which follows the curvature of copper
    /// loss in torque and of field weakening in speed where bilinear cells of a coarse
    /// grid would not (docs/your-car.md gives the figures).
    pub fn loss_map(&self, battery: &BatteryParams, resolution: Option<(f64, f64)>) -> LossMap {
        let (k, h) = self.steps();
        let (k2, h2) = match resolution {
            Some((t, w)) if t < k * (1.0 - SPACING_TOL) || w < h * (1.0 - SPACING_TOL) => {
                (t.min(k), w.min(h))
            }
            _ => (k, h),
        };
        let origin = MapOrigin::Measured {
            digest: self.digest,
            split_known: self.split_known,
        };
        let machine = Machine::new(MachineParams::default(), *battery);
        let top = self.max_speed_rad_s();
        if (k2, h2) == (k, h) {
            return LossMap::from_parts(
                machine,
                origin,
                k,
                h,
                self.torque_min,
                self.n_torque,
                top,
                self.envelope.clone(),
                self.nodes.clone(),
            );
        }
        // The finer grid: its torque nodes cover the map's, its speed columns every h2 to
        // the top speed (just below a node there, as for the map itself).
        let t_max = self.torque_min + (self.n_torque - 1) as f64 * k;
        let i_lo = (self.torque_min / k2).floor();
        let n_t = ((t_max / k2).ceil() - i_lo) as usize + 1;
        let t_min = i_lo * k2;
        let n_w = (top / h2).ceil() as usize + 1;
        let top2 = top.min((n_w - 1) as f64 * h2 * (1.0 - 1e-12));
        let speed_of = |j: usize| if j + 1 == n_w { top2 } else { j as f64 * h2 };
        // Position of a speed on the map's columns (0, h, …, the top).
        let n = self.speeds.len();
        let speed_pos = |w: f64| {
            let j = ((w / h) as usize).min(n - 2);
            let (a, b) = (self.speeds[j], self.speeds[j + 1]);
            j as f64 + ((w - a) / (b - a)).clamp(0.0, 1.0)
        };
        let torque_pos =
            |t: f64| ((t - self.torque_min) / k).clamp(0.0, (self.n_torque - 1) as f64);
        let envelope: Vec<(f64, f64)> = (0..n_w)
            .map(|j| {
                let x = speed_pos(speed_of(j));
                let lo = cubic(x, n, |jj| self.envelope[jj].0);
                let hi = cubic(x, n, |jj| self.envelope[jj].1);
                (lo, hi.max(lo))
            })
            .collect();
        let mut nodes = Vec::with_capacity(n_w * n_t);
        for j in 0..n_w {
            let x = speed_pos(speed_of(j));
            for i in 0..n_t {
                let y = torque_pos(t_min + i as f64 * k2);
                let at = |q: usize| {
                    cubic(x, n, |jj| {
                        cubic(y, self.n_torque, |ii| {
                            self.nodes[jj * self.n_torque + ii][q]
                        })
                    })
                    .max(0.0)
                };
                nodes.push([at(0), at(1)]);
            }
        }
        LossMap::from_parts(machine, origin, k2, h2, t_min, n_t, top2, envelope, nodes)
    }
}

/// Cubic convolution (Keys, a = −1/2: Catmull–Rom) of the samples `f(0..n)` at position
/// `x` ∈ [0, n − 1], the samples beyond the ends extended linearly (exact for linear data
/// there, as Keys' boundary condition).
fn cubic(x: f64, n: usize, f: impl Fn(usize) -> f64) -> f64 {
    let j = (x as usize).min(n - 2);
    let u = x - j as f64;
    let sample = |k: isize| -> f64 {
        if k < 0 {
            2.0 * f(0) - f(1)
        } else if k as usize >= n {
            2.0 * f(n - 1) - f(n - 2)
        } else {
            f(k as usize)
        }
    };
    let j = j as isize;
    let (p0, p1, p2, p3) = (sample(j - 1), sample(j), sample(j + 1), sample(j + 2));
    p1 + 0.5
        * u
        * (p2 - p0 + u * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + u * (3.0 * (p1 - p2) + p3 - p0)))
}

/// `map` as a map file (the format [`MeasuredMap::read`] reads, module documentation):
/// every node of its grid with its loss, the copper/iron split where the map knows it,
/// and each speed's envelope. Values are written in Rust's shortest round-trip form, so
/// reading the file back gives the same nodes; rows beyond a speed's envelope carry the
/// loss the map holds there (the loss at the envelope, which cells across it interpolate
/// towards).
pub fn map_csv(map: &LossMap) -> String {
    let split = match map.origin() {
        MapOrigin::Ipm => true,
        MapOrigin::Measured { split_known, .. } => split_known,
    };
    let mut out = String::from(
        "# RegenBlend machine map: the loss between shaft and DC bus (machine and inverter)\n",
    );
    out.push_str(if split {
        "speed_rad_s,torque_nm,loss_w,copper_loss_w,iron_loss_w,min_torque_nm,max_torque_nm\n"
    } else {
        "speed_rad_s,torque_nm,loss_w,min_torque_nm,max_torque_nm\n"
    });
    for r in map.node_rows() {
        let [cu, fe] = r.losses_w;
        let (lo, hi) = r.envelope_nm;
        let (w, t) = (r.speed_rad_s, r.torque_nm);
        if split {
            out.push_str(&format!("{w},{t},{},{cu},{fe},{lo},{hi}\n", cu + fe));
        } else {
            out.push_str(&format!("{w},{t},{cu},{lo},{hi}\n"));
        }
    }
    out
}
