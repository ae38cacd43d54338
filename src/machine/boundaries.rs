//! Capability and regenerative-braking boundaries versus speed, problems P1–P6 of seed 000
//! §II-B (Fig. 2), and the classification of operating points into regions.
//!
//! At a speed ω the feasible torques form one interval [T_lo, T_hi] (the feasible currents
//! are a connected set and eq (1) is continuous), found by bisecting the P7 feasibility
//! test from a feasible torque outwards. With φ(T) the minimum bus current of P7 at
//! (T, ω):
//! - P1 = T_hi (if ≥ 0), P2 = T_lo (if ≤ 0), P3 = min(T_hi, 0);
//! - P6 = argmin φ over braking torques [T_lo, P3];
//! - P4, P5: the ends of {T ≤ 0 : φ(T) ≤ 0}, the roots of φ either side of P6.
//!
//! Minimising i_bus under the torque constraint is the same as minimising losses (P7), so
//! φ is exactly the bus current the machine draws when run at minimum loss.

use super::min_loss::{min_loss, min_loss_near, most_feasible};
use super::model::Machine;
use super::Region;
use crate::numeric::{boundary, brent_min};
use serde::Serialize;
use std::cell::Cell;

/// Absolute tolerance on boundary torques, N·m.
const TORQUE_TOL_NM: f64 = 1e-6;
/// Absolute tolerance on boundary speeds, rad/s.
const SPEED_TOL_RAD_S: f64 = 1e-6;
const MAX_ITER: usize = 200;

/// P1–P6 at one speed. A `None` torque means the problem has no solution at that speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedBoundaries {
    /// ω, rad/s.
    pub speed_rad_s: f64,
    /// P1: maximum motoring torque, N·m.
    pub p1_max_motoring_nm: Option<f64>,
    /// P2: minimum (most negative) braking torque, N·m.
    pub p2_min_braking_nm: Option<f64>,
    /// P3: maximum braking torque (0 unless zero torque is infeasible), N·m.
    pub p3_max_braking_nm: Option<f64>,
    /// P4: minimum regenerative torque (i_bus ≤ 0), N·m.
    pub p4_min_regen_nm: Option<f64>,
    /// P5: maximum regenerative torque (i_bus ≤ 0), N·m.
    pub p5_max_regen_nm: Option<f64>,
    /// P6: the braking torque of minimum bus current (maximum charging current), N·m.
    pub p6_max_regen_current_nm: Option<f64>,
    /// i_bus at P6, A (negative = charging; positive where no braking point charges).
    pub p6_bus_current_a: Option<f64>,
}

/// The minimum-loss bus current at (T, ω), +∞ where infeasible.
fn bus_current_at(m: &Machine, torque: f64, speed: f64) -> f64 {
    min_loss(m, torque, speed).map_or(f64::INFINITY, |op| op.bus_current_a)
}

fn violation_at(m: &Machine, torque: f64, speed: f64) -> f64 {
    most_feasible(m, torque, speed)
}

/// A torque feasible at `speed`, preferring zero; None when no torque is feasible.
fn feasible_torque(m: &Machine, speed: f64) -> Option<f64> {
    if violation_at(m, 0.0, speed) <= 0.0 {
        return Some(0.0);
    }
    let tb = m.torque_bound();
    let n = 41;
    let mut best = (0.0, f64::INFINITY);
    for k in 0..n {
        let t = -tb + 2.0 * tb * k as f64 / (n - 1) as f64;
        let h = violation_at(m, t, speed);
        if h < best.1 {
            best = (t, h);
        }
    }
    if best.1 <= 0.0 {
        return Some(best.0);
    }
    let dt = 2.0 * tb / (n - 1) as f64;
    let (t, h) = brent_min(
        |t| violation_at(m, t, speed),
        best.0 - dt,
        best.0 + dt,
        TORQUE_TOL_NM,
        MAX_ITER,
    );
    (h <= 0.0).then_some(t)
}

/// Whether any torque is feasible at `speed`.
pub fn speed_is_feasible(m: &Machine, speed: f64) -> bool {
    feasible_torque(m, speed).is_some()
}

/// The feasible torque interval [T_lo, T_hi] at `speed`.
pub fn torque_range(m: &Machine, speed: f64) -> Option<(f64, f64)> {
    let t0 = feasible_torque(m, speed)?;
    let tb = m.torque_bound();
    let g = |t: f64| violation_at(m, t, speed);
    let hi = boundary(g, t0, tb, TORQUE_TOL_NM, MAX_ITER);
    let lo = boundary(g, t0, -tb, TORQUE_TOL_NM, MAX_ITER);
    Some((lo, hi))
}

/// As [`torque_range`], starting from a nearby speed's range `prev` (as when sweeping the
/// speed columns of a loss map): each limit is bracketed by stepping out from its previous
/// value in doubling steps, so the searches span a few N·m instead of the whole torque axis.
pub fn torque_range_near(m: &Machine, speed: f64, prev: (f64, f64)) -> Option<(f64, f64)> {
    let g = |t: f64| violation_at(m, t, speed);
    let tb = m.torque_bound();
    // The limit on the side `dir` (+1: upper, −1: lower) near `start`.
    let limit = |start: f64, dir: f64| -> Option<f64> {
        let mut step = 1.0;
        if g(start) <= 0.0 {
            let mut inside = start;
            loop {
                let out = (inside + dir * step).clamp(-tb, tb);
                if g(out) > 0.0 {
                    return Some(boundary(g, inside, out, TORQUE_TOL_NM, MAX_ITER));
                }
                if out.abs() >= tb {
                    return Some(out);
                }
                inside = out;
                step *= 2.0;
            }
        } else {
            let mut outside = start;
            let other = if dir > 0.0 { prev.0 } else { prev.1 };
            loop {
                let inside = outside - dir * step;
                if dir * (inside - other) < 0.0 {
                    break; // stepped past the whole previous range: search afresh
                }
                if g(inside) <= 0.0 {
                    return Some(boundary(g, inside, outside, TORQUE_TOL_NM, MAX_ITER));
                }
                outside = inside;
                step *= 2.0;
            }
            None
        }
    };
    match (limit(prev.0, -1.0), limit(prev.1, 1.0)) {
        (Some(lo), Some(hi)) if lo <= hi => Some((lo, hi)),
        _ => torque_range(m, speed),
    }
}

/// Solves P1–P6 at one speed.
pub fn boundaries_at(m: &Machine, speed_rad_s: f64) -> SpeedBoundaries {
    boundaries_in_range(m, speed_rad_s, torque_range(m, speed_rad_s))
}

/// Solves P1–P6 at one speed given its feasible torque range (from [`torque_range`], or a
/// loss map that has already computed it), with exact P7 solves for φ.
pub fn boundaries_in_range(
    m: &Machine,
    speed_rad_s: f64,
    range: Option<(f64, f64)>,
) -> SpeedBoundaries {
    // φ(T), each P7 solve warm-started from the previous one (the searches move T in ever
    // smaller steps, so the previous optimum is a good guess).
    let last_i_dm = Cell::new(None::<f64>);
    let phi = |t: f64| {
        let op = match last_i_dm.get() {
            Some(x) => min_loss_near(m, t, speed_rad_s, x),
            None => min_loss(m, t, speed_rad_s),
        };
        last_i_dm.set(op.map(|op| op.i_dm));
        op.map_or(f64::INFINITY, |op| op.bus_current_a)
    };
    boundaries_from(speed_rad_s, range, phi)
}

/// P1–P6 at one speed from its feasible torque range and any minimum-loss bus current
/// function φ(T) (exact P7, or a loss map's interpolant so that the boundaries agree with
/// the losses that map reports).
pub fn boundaries_from(
    speed_rad_s: f64,
    range: Option<(f64, f64)>,
    phi: impl Fn(f64) -> f64,
) -> SpeedBoundaries {
    let mut b = SpeedBoundaries {
        speed_rad_s,
        p1_max_motoring_nm: None,
        p2_min_braking_nm: None,
        p3_max_braking_nm: None,
        p4_min_regen_nm: None,
        p5_max_regen_nm: None,
        p6_max_regen_current_nm: None,
        p6_bus_current_a: None,
    };
    let Some((lo, hi)) = range else {
        return b;
    };
    b.p1_max_motoring_nm = (hi >= 0.0).then_some(hi);
    if lo > 0.0 {
        return b;
    }
    let p3 = hi.min(0.0);
    b.p2_min_braking_nm = Some(lo);
    b.p3_max_braking_nm = Some(p3);
    let (mut t6, mut i6) = if p3 - lo > TORQUE_TOL_NM {
        brent_min(&phi, lo, p3, TORQUE_TOL_NM, MAX_ITER)
    } else {
        (p3, phi(p3))
    };
    for t in [lo, p3] {
        let i = phi(t);
        if i < i6 {
            (t6, i6) = (t, i);
        }
    }
    b.p6_max_regen_current_nm = Some(t6);
    b.p6_bus_current_a = Some(i6);
    if i6 > 0.0 {
        return b;
    }
    let i_lo = phi(lo);
    b.p4_min_regen_nm = Some(if i_lo <= 0.0 {
        lo
    } else {
        boundary(&phi, t6, lo, TORQUE_TOL_NM, MAX_ITER)
    });
    let i_hi = phi(p3);
    b.p5_max_regen_nm = Some(if i_hi <= 0.0 {
        p3
    } else {
        boundary(&phi, t6, p3, TORQUE_TOL_NM, MAX_ITER)
    });
    b
}

/// The highest speed at which any torque is feasible, rad/s.
pub fn max_speed(m: &Machine) -> f64 {
    let p = &m.machine;
    // No-load back-EMF speed as a first guess, then double until infeasible.
    let mut hi = (p.duty_limit * m.battery.open_circuit_voltage_v
        / (p.pole_pairs * p.rotor_flux_wb))
        .max(1.0);
    let mut lo = 0.0;
    while speed_is_feasible(m, hi) {
        lo = hi;
        hi *= 2.0;
        if hi > 1e7 {
            return f64::INFINITY;
        }
    }
    boundary(
        |w| if speed_is_feasible(m, w) { -1.0 } else { 1.0 },
        lo,
        hi,
        SPEED_TOL_RAD_S,
        MAX_ITER,
    )
}

/// The region of seed 000 Fig. 2 that (T, ω) lies in, given P6 at that speed (from
/// [`boundaries_at`] or an interpolated table) and the minimum-loss bus current there.
pub fn classify(torque_nm: f64, bus_current_a: Option<f64>, p6_torque_nm: Option<f64>) -> Region {
    let Some(i_bus) = bus_current_a else {
        return Region::Infeasible;
    };
    if torque_nm >= 0.0 {
        Region::Motoring
    } else if i_bus <= 0.0 {
        Region::Regenerative
    } else if p6_torque_nm.is_some_and(|t6| torque_nm < t6) {
        Region::NonRegenerativeLowSpeed
    } else {
        Region::NonRegenerativeHighSpeed
    }
}

/// The boundary curves over a speed range, and where each braking region exists.
#[derive(Debug, Clone, Serialize)]
pub struct BoundaryCurves {
    /// P1–P6 at each sampled speed.
    pub rows: Vec<SpeedBoundaries>,
    /// The highest feasible speed, rad/s.
    pub max_speed_rad_s: f64,
    /// Speed intervals (rad/s) where some braking point charges the battery.
    pub regenerative_speeds: Vec<(f64, f64)>,
    /// Speed intervals where braking harder than P6 drains the battery (low-speed region).
    pub low_speed_nonregen_speeds: Vec<(f64, f64)>,
    /// Speed intervals where braking softer than P6 drains the battery (high-speed region).
    pub high_speed_nonregen_speeds: Vec<(f64, f64)>,
}

fn low_speed_nonregen(m: &Machine, b: &SpeedBoundaries) -> bool {
    match (b.p2_min_braking_nm, b.p4_min_regen_nm) {
        (Some(_), None) => b.speed_rad_s > 0.0,
        (Some(p2), Some(p4)) => {
            p4 > p2 + TORQUE_TOL_NM && bus_current_at(m, p2, b.speed_rad_s) > 0.0
        }
        _ => false,
    }
}

fn high_speed_nonregen(b: &SpeedBoundaries) -> bool {
    match (b.p3_max_braking_nm, b.p5_max_regen_nm) {
        (Some(_), None) => b.speed_rad_s > 0.0,
        (Some(p3), Some(p5)) => p5 < p3 - TORQUE_TOL_NM,
        _ => false,
    }
}

/// Intervals of the sampled speeds where `pred` holds, with each transition refined by
/// bisection on the predicate.
fn intervals(
    m: &Machine,
    rows: &[SpeedBoundaries],
    pred: impl Fn(&Machine, &SpeedBoundaries) -> bool,
) -> Vec<(f64, f64)> {
    let flags: Vec<bool> = rows.iter().map(|b| pred(m, b)).collect();
    let refine = |a: f64, b: f64, a_holds: bool| {
        let g = |w: f64| {
            let holds = pred(m, &boundaries_at(m, w));
            if holds == a_holds {
                -1.0
            } else {
                1.0
            }
        };
        boundary(g, a, b, 1e-3, 60)
    };
    let mut out = Vec::new();
    let mut start: Option<f64> = None;
    for k in 0..rows.len() {
        let w = rows[k].speed_rad_s;
        if flags[k] && start.is_none() {
            start = Some(if k == 0 {
                w
            } else {
                refine(rows[k - 1].speed_rad_s, w, false)
            });
        }
        if !flags[k] {
            if let Some(s) = start.take() {
                out.push((s, refine(rows[k - 1].speed_rad_s, w, true)));
            }
        }
    }
    if let Some(s) = start {
        out.push((s, rows.last().map_or(s, |r| r.speed_rad_s)));
    }
    out
}

/// P1–P6 of a loss map (an IPM's or a measured one) at `n` speeds evenly spaced from 0 to
/// its top speed, from its torque limits and interpolated bus current (as the blender's
/// boundary table reads them); each region's speed interval is where the sampled speeds
/// show it, to the sample spacing.
pub fn map_boundary_curves(map: &super::LossMap, n: usize) -> BoundaryCurves {
    let w_max = map.max_speed_rad_s();
    let n = n.max(2);
    let current = |t: f64, w: f64| map.lookup(t, w).map_or(f64::INFINITY, |p| p.bus_current_a);
    let rows: Vec<SpeedBoundaries> = (0..n)
        .map(|k| {
            let w = w_max * k as f64 / (n - 1) as f64;
            boundaries_from(w, map.torque_range(w), |t| current(t, w))
        })
        .collect();
    let sampled = |pred: &dyn Fn(&SpeedBoundaries) -> bool| {
        let mut out = Vec::new();
        let mut start: Option<f64> = None;
        for (k, b) in rows.iter().enumerate() {
            match (pred(b), start) {
                (true, None) => start = Some(b.speed_rad_s),
                (false, Some(s)) => {
                    out.push((s, rows[k - 1].speed_rad_s));
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(s) = start {
            out.push((s, w_max));
        }
        out
    };
    let low = |b: &SpeedBoundaries| match (b.p2_min_braking_nm, b.p4_min_regen_nm) {
        (Some(_), None) => b.speed_rad_s > 0.0,
        (Some(p2), Some(p4)) => p4 > p2 + TORQUE_TOL_NM && current(p2, b.speed_rad_s) > 0.0,
        _ => false,
    };
    BoundaryCurves {
        regenerative_speeds: sampled(&|b| b.p6_bus_current_a.is_some_and(|i| i < 0.0)),
        low_speed_nonregen_speeds: sampled(&low),
        high_speed_nonregen_speeds: sampled(&high_speed_nonregen),
        rows: rows.clone(),
        max_speed_rad_s: w_max,
    }
}

/// P1–P6 at `n` speeds evenly spaced from 0 to the maximum feasible speed.
pub fn boundary_curves(m: &Machine, n: usize) -> BoundaryCurves {
    let w_max = max_speed(m);
    let n = n.max(2);
    let rows: Vec<SpeedBoundaries> = (0..n)
        .map(|k| boundaries_at(m, w_max * k as f64 / (n - 1) as f64))
        .collect();
    let regen = |_: &Machine, b: &SpeedBoundaries| b.p6_bus_current_a.is_some_and(|i| i < 0.0);
    BoundaryCurves {
        regenerative_speeds: intervals(m, &rows, regen),
        low_speed_nonregen_speeds: intervals(m, &rows, low_speed_nonregen),
        high_speed_nonregen_speeds: intervals(m, &rows, |_, b| high_speed_nonregen(b)),
        rows,
        max_speed_rad_s: w_max,
    }
}
