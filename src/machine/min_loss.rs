//! Minimum-loss operation, problem P7 of seed 000 §II-B.
//!
//! At a given (T, ω) the torque equation (1) fixes i_qm for every i_dm, so P7 is a search
//! over i_dm alone. The feasible set of i_dm (eq 7 with eqs 2–5) need not be one interval,
//! so the search is global first — a uniform scan of the whole admissible i_dm range —
//! and then refined by Brent's method on the best feasible bracket, whose ends are moved
//! onto the constraint boundary where a neighbour is infeasible. When no scan point is
//! feasible the constraint violation itself is minimised, so that a feasible set narrower
//! than the scan spacing (near the capability boundary) is still found.
//!
//! Since P_e = V_bat i_bus = T ω + W_copper + W_iron + W_battery and i_bus increases
//! with the terminal power v_d i_d + v_q i_q = T ω + W_copper + W_iron, minimising the
//! losses, the terminal power and the bus current at fixed (T, ω) are one problem. The
//! search minimises the terminal power, which needs no square root.

use super::model::{Machine, OperatingPoint};
use crate::numeric::{boundary, brent_min};

/// Scan points across the admissible i_dm range.
const SCAN_POINTS: usize = 25;
/// Absolute tolerance on i_dm, A.
const CURRENT_TOL_A: f64 = 1e-7;
/// Absolute tolerance on i_dm when minimising the terminal power, A. The power is a sum of
/// terms of order |v||i| ≈ 1e5 W computed with rounding noise of ≈ 1e-11 W, and its
/// curvature in i_dm is of order 1 W/A², so differences below √(1e-11) ≈ 3e-6 A are noise:
/// asking Brent for less only buys golden-section steps on rounding. The loss error of a
/// 1e-5 A miss is ½ f'' δ² ≈ 1e-10 W. (Constraint boundaries, found by root finding on a
/// well-conditioned violation, keep [`CURRENT_TOL_A`].)
const POWER_MIN_TOL_A: f64 = 1e-5;
/// Step used to test the slope of the power at a constraint boundary, A (above the
/// rounding noise of the power, below anything that matters for the loss).
const SLOPE_PROBE_A: f64 = 1e-4;
const MAX_ITER: usize = 100;

/// The i_dm range that can satisfy ‖i_dq‖ ≤ I_max at torque `torque_nm`: the terminal
/// d-current is i_dm shifted by N ω L_q i_qm / R_i (eq 2), so the range is the current
/// limit shifted by that amount (with i_qm at its no-saliency value, padded).
fn d_current_range(m: &Machine, torque_nm: f64, speed: f64) -> (f64, f64) {
    let p = &m.machine;
    let i_qm = torque_nm / (p.pole_pairs * p.rotor_flux_wb);
    let shift = p.pole_pairs * speed * p.q_inductance_h * i_qm / p.iron_resistance_ohm;
    let half = 1.05 * p.current_limit_a + 1.0;
    (shift - half, shift + half)
}

/// The search state along i_dm at fixed (T, ω).
struct Line<'a> {
    m: &'a Machine,
    torque: f64,
    speed: f64,
}

impl Line<'_> {
    /// (terminal power, violation) at i_dm = x.
    #[inline]
    fn at(&self, x: f64) -> (f64, f64) {
        match self.m.q_current_for_torque(self.torque, x) {
            Some(y) => {
                let p = self.m.probe(x, y, self.speed);
                (p.terminal_power_w, p.violation)
            }
            None => (f64::INFINITY, f64::INFINITY),
        }
    }

    fn power(&self, x: f64) -> f64 {
        self.at(x).0
    }

    fn violation(&self, x: f64) -> f64 {
        self.at(x).1
    }
}

/// Minimises the violation on [x − dx, x + dx] around the least-violating scan point.
/// Shared by [`most_feasible`] and [`min_loss`] so that both agree on feasibility.
fn least_violation(line: &Line, x: f64, dx: f64) -> (f64, f64) {
    brent_min(
        |x| line.violation(x),
        x - dx,
        x + dx,
        CURRENT_TOL_A,
        MAX_ITER,
    )
}

/// The smallest eq (7) violation over i_dm at (T, ω); ≤ 0 means P7 has a feasible point.
pub(crate) fn most_feasible(m: &Machine, torque_nm: f64, speed: f64) -> f64 {
    let line = Line {
        m,
        torque: torque_nm,
        speed,
    };
    let (lo, hi) = d_current_range(m, torque_nm, speed);
    let dx = (hi - lo) / (SCAN_POINTS - 1) as f64;
    let mut best = (lo, f64::INFINITY);
    for k in 0..SCAN_POINTS {
        let x = lo + dx * k as f64;
        let h = line.violation(x);
        if h < best.1 {
            best = (x, h);
        }
    }
    if best.1 <= 0.0 {
        return best.1;
    }
    least_violation(&line, best.0, dx).1.min(best.1)
}

/// Solves P7 at (T, ω): the feasible operating point of least total loss, or None when no
/// currents satisfy eqs (1)–(7) there.
pub fn min_loss(m: &Machine, torque_nm: f64, speed_rad_s: f64) -> Option<OperatingPoint> {
    if !(torque_nm.is_finite() && speed_rad_s.is_finite()) {
        return None;
    }
    let line = Line {
        m,
        torque: torque_nm,
        speed: speed_rad_s,
    };
    let (lo, hi) = d_current_range(m, torque_nm, speed_rad_s);
    let dx = (hi - lo) / (SCAN_POINTS - 1) as f64;

    // Global stage: scan, keep the best feasible point and the least-violating one.
    let mut scan = [(0.0, 0.0, 0.0); SCAN_POINTS];
    for (k, s) in scan.iter_mut().enumerate() {
        let x = lo + dx * k as f64;
        let (p, h) = line.at(x);
        *s = (x, p, h);
    }
    let best = scan
        .iter()
        .enumerate()
        .filter(|(_, s)| s.2 <= 0.0)
        .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
        .map(|(k, _)| k);

    let (a, b, seed) = match best {
        Some(k) => (
            scan[k.saturating_sub(1)],
            scan[(k + 1).min(SCAN_POINTS - 1)],
            scan[k],
        ),
        None => {
            let k = scan
                .iter()
                .enumerate()
                .min_by(|a, b| a.1 .2.total_cmp(&b.1 .2))
                .map(|(k, _)| k)
                .expect("scan is not empty");
            let (x, h) = least_violation(&line, scan[k].0, dx);
            if h > 0.0 {
                return None;
            }
            let (p, _) = line.at(x);
            let lo_x = scan[k].0 - dx;
            let hi_x = scan[k].0 + dx;
            let (pl, hl) = line.at(lo_x);
            let (ph, hh) = line.at(hi_x);
            ((lo_x, pl, hl), (hi_x, ph, hh), (x, p, h))
        }
    };

    let chosen = refine(&line, a, b, seed, CURRENT_TOL_A);
    let i_qm = m.q_current_for_torque(torque_nm, chosen.0)?;
    m.operating_point(chosen.0, i_qm, speed_rad_s).ok()
}

/// A scanned point: (i_dm, terminal power, violation).
type Sample = (f64, f64, f64);

/// The refinement stage shared by the global and the warm-started solve: move infeasible
/// bracket ends [a, b] onto the constraint boundary (from the feasible `seed`), run Brent
/// on the bracket, and keep the best feasible of its result, its ends and the seed.
fn refine(line: &Line, a: Sample, b: Sample, seed: Sample, tol: f64) -> Sample {
    // Move infeasible bracket ends onto the constraint boundary.
    let (mut a, mut b) = (a, b);
    let (a_moved, b_moved) = (a.2 > 0.0, b.2 > 0.0);
    if a.2 > 0.0 {
        let x = boundary(|x| line.violation(x), seed.0, a.0, tol, MAX_ITER);
        let (p, h) = line.at(x);
        a = (x, p, h);
    }
    if b.2 > 0.0 {
        let x = boundary(|x| line.violation(x), seed.0, b.0, tol, MAX_ITER);
        let (p, h) = line.at(x);
        b = (x, p, h);
    }

    // Refine: Brent on the bracket, then the best feasible of it, its ends and the seed.
    let mut chosen = seed;
    for cand in [a, b] {
        if cand.2 <= 0.0 && cand.1 < chosen.1 {
            chosen = cand;
        }
    }
    // A minimum on a constraint boundary (field weakening: the voltage limit) is common;
    // Brent would creep towards it by golden sections. If the power rises from a moved
    // end into the bracket, that end is the constrained minimum (f is convex along the
    // short bracket), and the search is done.
    let rises_from = |end: Sample, inward: f64| line.power(end.0 + inward * SLOPE_PROBE_A) >= end.1;
    let at_boundary = (a_moved && rises_from(a, 1.0)) || (b_moved && rises_from(b, -1.0));
    if !at_boundary && b.0 - a.0 > POWER_MIN_TOL_A {
        let (x, _) = brent_min(|x| line.power(x), a.0, b.0, POWER_MIN_TOL_A, MAX_ITER);
        let (p, h) = line.at(x);
        if h <= 0.0 && p < chosen.1 {
            chosen = (x, p, h);
        }
    }
    chosen
}

/// Bracket half-width of the warm-started solve, A.
const WARM_BRACKET_A: f64 = 0.25;
/// Tolerance on i_dm of the warm-started solve, A: the reference solve's, so that both
/// agree to rounding (a coarser one saved no time: Brent's parabolic steps converge fast).
const WARM_TOL_A: f64 = CURRENT_TOL_A;

/// P7 started from a nearby solution's i_dm (as when sweeping torque along a loss-map
/// column): Brent on a small bracket around the guess, accepted only when its minimum is
/// interior to the bracket or on a constraint boundary; otherwise (or when the guess is
/// infeasible) the global [`min_loss`] decides. Same answer, about a third of the work.
pub fn min_loss_near(
    m: &Machine,
    torque_nm: f64,
    speed_rad_s: f64,
    i_dm_guess: f64,
) -> Option<OperatingPoint> {
    if !(torque_nm.is_finite() && speed_rad_s.is_finite() && i_dm_guess.is_finite()) {
        return None;
    }
    let line = Line {
        m,
        torque: torque_nm,
        speed: speed_rad_s,
    };
    let sample = |x: f64| {
        let (p, h) = line.at(x);
        (x, p, h)
    };
    let a = sample(i_dm_guess - WARM_BRACKET_A);
    let b = sample(i_dm_guess + WARM_BRACKET_A);
    let mut seed = sample(i_dm_guess);
    if seed.2 > 0.0 {
        // On a constraint boundary the guess may sit just outside; either bracket end will do.
        match [a, b]
            .into_iter()
            .filter(|s| s.2 <= 0.0)
            .min_by(|x, y| x.1.total_cmp(&y.1))
        {
            Some(s) => seed = s,
            None => {
                return min_loss(m, torque_nm, speed_rad_s);
            }
        }
    }
    let chosen = refine(&line, a, b, seed, WARM_TOL_A);
    // A minimum at a feasible bracket end may continue outside the bracket.
    let at_free_end = (a.2 <= 0.0 && (chosen.0 - a.0).abs() < 10.0 * WARM_TOL_A)
        || (b.2 <= 0.0 && (chosen.0 - b.0).abs() < 10.0 * WARM_TOL_A);
    if at_free_end {
        return min_loss(m, torque_nm, speed_rad_s);
    }
    let i_qm = m.q_current_for_torque(torque_nm, chosen.0)?;
    m.operating_point(chosen.0, i_qm, speed_rad_s).ok()
}
