//! Integration tests of the IPM machine model (seed 000 §II, eqs 1–9, P1–P7).
//!
//! Every test draws its random points from a fixed-seed SplitMix64 generator written here,
//! and every assertion message names the seed and the point, so a failure can be
//! reproduced exactly. Tolerances are derived in the comment next to each one.

use regenblend::machine::{
    boundaries_at, boundary_curves, classify, max_speed, min_loss, min_loss_near,
    speed_is_feasible, torque_range, LossMap, Machine, OperatingPoint, Region, SpeedBoundaries,
};
use regenblend::params::{self, Params};
use std::path::Path;

/// SplitMix64 (Steele, Lea & Flood 2014): small, fast, and good enough to spread test
/// points; deterministic for a given seed.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform on [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

fn table_i_machine() -> Machine {
    let p = Params::default();
    Machine::new(p.machine, p.battery)
}

fn rel_err(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale.max(f64::MIN_POSITIVE)
}

/// Solver tolerance on i_dm in `min_loss` (CURRENT_TOL_A in src/machine/min_loss.rs), A.
const SOLVER_CURRENT_TOL_A: f64 = 1e-7;
/// A generous bound on |∂(total loss)/∂i_dm| along the torque constraint for ‖i‖ ≤ I_max:
/// copper 2R‖i‖ ≈ 180 W/A, iron and battery terms are an order of magnitude smaller. With
/// the solver's 1e-7 A this gives the loss the solver may leave on the table: 1e-4 W.
const LOSS_SLOPE_BOUND_W_PER_A: f64 = 1000.0;
const SOLVER_LOSS_TOL_W: f64 = LOSS_SLOPE_BOUND_W_PER_A * SOLVER_CURRENT_TOL_A;

/// Checks eqs (1)–(9) on an operating point, recomputing each from the paper's form, and
/// the power balance P_e = T ω + W_copper + W_iron + W_battery to 1e-9 relative.
fn check_identities(m: &Machine, op: &OperatingPoint, ctx: &str) {
    let p = &m.machine;
    let b = &m.battery;
    let nw = p.pole_pairs * op.speed_rad_s;
    // Power scale for relative comparisons: the largest power term present.
    let scale = op
        .electrical_power_w
        .abs()
        .max(op.mechanical_power_w.abs())
        .max(op.total_loss_w())
        .max(1.0);
    // Eq (1).
    let torque = p.pole_pairs
        * (p.rotor_flux_wb + (p.d_inductance_h - p.q_inductance_h) * op.i_dm)
        * op.i_qm;
    assert!(
        rel_err(op.torque_nm, torque, torque.abs().max(1.0)) < 1e-12,
        "{ctx}: eq (1) T = {} vs {torque}",
        op.torque_nm
    );
    // Eq (2), the four rows as residuals (V and A·Ω, compared with the voltage scale).
    let v_scale = op.v_d.hypot(op.v_q).max(1.0);
    let rows = [
        -op.v_d + p.copper_resistance_ohm * op.i_d + p.iron_resistance_ohm * (op.i_d - op.i_dm),
        -op.v_q + p.copper_resistance_ohm * op.i_q + p.iron_resistance_ohm * (op.i_q - op.i_qm),
        p.iron_resistance_ohm * (op.i_dm - op.i_d) - nw * p.q_inductance_h * op.i_qm,
        p.iron_resistance_ohm * (op.i_qm - op.i_q)
            + nw * (p.d_inductance_h * op.i_dm + p.rotor_flux_wb),
    ];
    for (k, r) in rows.iter().enumerate() {
        assert!(
            r.abs() / v_scale < 1e-12,
            "{ctx}: eq (2) row {} residual {r}",
            k + 1
        );
    }
    // Eqs (3)–(4): i_bus = u_d i_d + u_q i_q with u = v / v_bus, i.e. i_bus v_bus = v·i.
    let terminal_power = op.v_d * op.i_d + op.v_q * op.i_q;
    assert!(
        rel_err(op.bus_current_a * op.bus_voltage_v, terminal_power, scale) < 1e-9,
        "{ctx}: eq (4) i_bus v_bus = {} vs v_d i_d + v_q i_q = {terminal_power}",
        op.bus_current_a * op.bus_voltage_v
    );
    let (u_d, u_q) = (op.v_d / op.bus_voltage_v, op.v_q / op.bus_voltage_v);
    assert!(
        rel_err(op.duty, u_d.hypot(u_q), 1.0) < 1e-12,
        "{ctx}: eq (3)/(7) duty {} vs {}",
        op.duty,
        u_d.hypot(u_q)
    );
    // Eq (5), and the physical root: the other root is above V_bat / (2 R_bat).
    let v_bus = b.open_circuit_voltage_v - b.internal_resistance_ohm * op.bus_current_a;
    assert!(
        rel_err(op.bus_voltage_v, v_bus, b.open_circuit_voltage_v) < 1e-12,
        "{ctx}: eq (5) v_bus = {} vs {v_bus}",
        op.bus_voltage_v
    );
    assert!(
        op.bus_current_a < b.open_circuit_voltage_v / (2.0 * b.internal_resistance_ohm),
        "{ctx}: i_bus = {} is the non-physical root",
        op.bus_current_a
    );
    // Eq (6).
    let copper = p.copper_resistance_ohm * (op.i_d * op.i_d + op.i_q * op.i_q);
    let iron = p.iron_resistance_ohm * ((op.i_d - op.i_dm).powi(2) + (op.i_q - op.i_qm).powi(2));
    let battery = b.internal_resistance_ohm * op.bus_current_a.powi(2);
    for (name, got, want) in [
        ("copper", op.copper_loss_w, copper),
        ("iron", op.iron_loss_w, iron),
        ("battery", op.battery_loss_w, battery),
    ] {
        assert!(
            rel_err(got, want, scale) < 1e-12,
            "{ctx}: eq (6) {name} loss {got} vs {want}"
        );
    }
    // Eq (7) quantities.
    assert!(
        rel_err(op.current_a, op.i_d.hypot(op.i_q), 1.0) < 1e-12,
        "{ctx}: ‖i‖"
    );
    // Eq (8) and the power balance.
    assert_eq!(
        op.electrical_power_w,
        b.open_circuit_voltage_v * op.bus_current_a,
        "{ctx}: P_e"
    );
    assert!(
        rel_err(op.mechanical_power_w, op.torque_nm * op.speed_rad_s, scale) < 1e-15,
        "{ctx}: P_m"
    );
    let balance = op.mechanical_power_w + op.copper_loss_w + op.iron_loss_w + op.battery_loss_w;
    assert!(
        rel_err(op.electrical_power_w, balance, scale) < 1e-9,
        "{ctx}: P_e = {} but T ω + losses = {balance} (rel {:e})",
        op.electrical_power_w,
        rel_err(op.electrical_power_w, balance, scale)
    );
    // Eq (9): losses are non-negative, so the efficiency lies in [0, 1].
    let eta = op.efficiency();
    assert!((0.0..=1.0).contains(&eta), "{ctx}: efficiency {eta}");
}

#[test]
fn power_balance_and_eqs_1_to_9_hold_at_random_current_points() {
    let seed = 0x5EED_0001;
    let mut rng = SplitMix64(seed);
    let m = table_i_machine();
    let w_max = max_speed(&m);
    let i_max = m.machine.current_limit_a;
    let (mut feasible, mut total) = (0, 0);
    while feasible < 2000 {
        let (i_dm, i_qm) = (rng.uniform(-i_max, i_max), rng.uniform(-i_max, i_max));
        let w = rng.uniform(0.0, 1.1 * w_max);
        total += 1;
        let Ok(op) = m.operating_point(i_dm, i_qm, w) else {
            continue;
        };
        let ctx = format!("seed {seed:#x}, i_dm {i_dm}, i_qm {i_qm}, ω {w}");
        // The identities hold for any point with a bus voltage, limits or not.
        check_identities(&m, &op, &ctx);
        if op.within_limits(&m, 0.0) {
            feasible += 1;
        }
        assert!(
            total < 100_000,
            "too few feasible points: {feasible} of {total}"
        );
    }
    println!("power balance: {feasible} feasible of {total} random current points");
}

/// A random (T, ω) inside the capability region at a random speed in (0, w_max).
fn random_capable_point(m: &Machine, rng: &mut SplitMix64, w_max: f64) -> (f64, f64) {
    let w = rng.uniform(1.0, 0.999 * w_max);
    let (lo, hi) = torque_range(m, w).expect("every speed below max_speed has torques");
    (rng.uniform(lo, hi), w)
}

/// The loss and bus current at i_dm on the exact torque-constraint manifold at (T, ω), if
/// the point exists and meets eq (7) exactly.
fn on_manifold(m: &Machine, torque: f64, w: f64, i_dm: f64) -> Option<OperatingPoint> {
    let i_qm = m.q_current_for_torque(torque, i_dm)?;
    let op = m.operating_point(i_dm, i_qm, w).ok()?;
    op.within_limits(m, 0.0).then_some(op)
}

#[test]
fn p7_optima_meet_limits_and_torque_and_beat_a_1d_brute_force() {
    let seed = 0x5EED_0002;
    let mut rng = SplitMix64(seed);
    let m = table_i_machine();
    let w_max = max_speed(&m);
    let i_max = m.machine.current_limit_a;
    // Brute force along the exact constraint manifold: i_dm on a uniform grid wide enough
    // for every feasible point (|i_d − i_dm| = N ω L_q |i_qm| / R_i < 4 A at Table I's
    // limits), i_qm from eq (1). Every feasible grid point is a genuine competitor of P7,
    // so P7's loss may exceed the grid's least loss only by the solver's own tolerance.
    let n = 6001;
    let (lo, hi) = (-i_max - 10.0, i_max + 10.0);
    let h = (hi - lo) / (n - 1) as f64;
    let (mut compared, mut worst_gap_w, mut worst_idm) = (0, 0.0f64, 0.0f64);
    for case in 0..40 {
        let (t, w) = random_capable_point(&m, &mut rng, w_max);
        let ctx = format!("seed {seed:#x} case {case}: T {t} N·m, ω {w} rad/s");
        let op = min_loss(&m, t, w).unwrap_or_else(|| panic!("{ctx}: P7 infeasible"));
        check_identities(&m, &op, &ctx);
        assert!(op.within_limits(&m, 1e-12), "{ctx}: limits {op:?}");
        assert!(
            rel_err(op.torque_nm, t, t.abs().max(1e-3)) < 1e-9,
            "{ctx}: torque {} ≠ {t}",
            op.torque_nm
        );
        assert_eq!(op.speed_rad_s, w, "{ctx}");

        let mut best_loss: Option<(f64, f64)> = None; // (loss, i_dm)
        let mut best_bus: Option<(f64, f64)> = None; // (i_bus, i_dm)
        for k in 0..n {
            let x = lo + h * k as f64;
            let Some(p) = on_manifold(&m, t, w, x) else {
                continue;
            };
            if best_loss.is_none_or(|b| p.total_loss_w() < b.0) {
                best_loss = Some((p.total_loss_w(), x));
            }
            if best_bus.is_none_or(|b| p.bus_current_a < b.0) {
                best_bus = Some((p.bus_current_a, x));
            }
        }
        // Near the capability boundary the feasible set can be narrower than h.
        let (Some((scan_loss, scan_x)), Some((scan_bus, bus_x))) = (best_loss, best_bus) else {
            continue;
        };
        compared += 1;
        assert!(
            op.total_loss_w() <= scan_loss + SOLVER_LOSS_TOL_W,
            "{ctx}: P7 loss {} W at i_dm {} but the scan found {scan_loss} W at i_dm {scan_x}",
            op.total_loss_w(),
            op.i_dm
        );
        // Minimum loss and minimum bus current are one problem: at fixed T ω,
        // loss = V_bat i_bus − T ω is an increasing affine function of i_bus, so both
        // minimise at the same grid point and the P7 point has the least bus current.
        assert_eq!(scan_x, bus_x, "{ctx}: loss and bus-current argmins differ");
        let v_bat = m.battery.open_circuit_voltage_v;
        assert!(
            op.bus_current_a <= scan_bus + SOLVER_LOSS_TOL_W / v_bat,
            "{ctx}: P7 i_bus {} A, scan {scan_bus} A at i_dm {bus_x}",
            op.bus_current_a
        );
        // The grid's argmin lies within one spacing of P7's i_dm, unless the loss is flat
        // between them to the grid's resolution (two near-equal minima): then the losses
        // must agree to what one grid step can change (slope bound × h).
        let gap = scan_loss - op.total_loss_w();
        worst_gap_w = worst_gap_w.max(gap);
        if (scan_x - op.i_dm).abs() > 2.0 * h {
            assert!(
                gap <= LOSS_SLOPE_BOUND_W_PER_A * h,
                "{ctx}: bus-current argmin i_dm {bus_x} far from P7 i_dm {} (gap {gap} W)",
                op.i_dm
            );
        }
        worst_idm = worst_idm.max((scan_x - op.i_dm).abs());
    }
    println!(
        "P7 vs 1-D scan (h = {h:.4} A): {compared} cases compared, scan − P7 loss ≤ {worst_gap_w:.3e} W, \
         |Δi_dm| ≤ {worst_idm:.4} A"
    );
    assert!(
        compared >= 30,
        "only {compared} cases had feasible scan points"
    );
}

#[test]
fn p7_optima_beat_a_2d_brute_force_scan() {
    // The 2-D scan over (i_dm, i_qm) cannot hit the requested torque exactly. Rather than
    // bounding how much loss a torque error δ can buy (which needs ∂loss*/∂T), each
    // feasible grid point in a band |T' − T| ≤ δ is compared with P7 solved at its own
    // torque T': P7 must be at least as good as every feasible point of its own problem,
    // up to the solver tolerance. This is sound with no derivative estimate, and checks P7
    // at hundreds of torques around each random (T, ω). The grid is independent of P7's
    // one-dimensional parametrisation, so a feasible branch P7's search misses shows up.
    let seed = 0x5EED_0003;
    let mut rng = SplitMix64(seed);
    let m = table_i_machine();
    let w_max = max_speed(&m);
    let i_max = m.machine.current_limit_a;
    let n = 401;
    // Wide enough for the whole feasible set: |i_dm − i_d| < 4 A and |i_qm − i_q| < 8 A at
    // Table I's maximum speed (eq 2, rows 3–4).
    let (lo, hi) = (-i_max - 10.0, i_max + 10.0);
    let h = (hi - lo) / (n - 1) as f64;
    let delta_nm = 3.0;
    let mut band_points = 0;
    for case in 0..8 {
        let (t, w) = random_capable_point(&m, &mut rng, w_max);
        let ctx = format!("seed {seed:#x} case {case}: T {t} N·m, ω {w} rad/s");
        let mut in_band = 0;
        for a in 0..n {
            let i_dm = lo + h * a as f64;
            for c in 0..n {
                let i_qm = lo + h * c as f64;
                let t_point = m.torque(i_dm, i_qm);
                if (t_point - t).abs() > delta_nm {
                    continue;
                }
                let Ok(p) = m.operating_point(i_dm, i_qm, w) else {
                    continue;
                };
                if !p.within_limits(&m, 0.0) {
                    continue;
                }
                in_band += 1;
                let opt = min_loss(&m, t_point, w).unwrap_or_else(|| {
                    panic!("{ctx}: feasible grid point (i_dm {i_dm}, i_qm {i_qm}) at T' {t_point} but P7 says infeasible")
                });
                assert!(
                    opt.total_loss_w() <= p.total_loss_w() + SOLVER_LOSS_TOL_W,
                    "{ctx}: at T' {t_point}, grid point (i_dm {i_dm}, i_qm {i_qm}) loses {} W, P7 {} W at i_dm {}",
                    p.total_loss_w(),
                    opt.total_loss_w(),
                    opt.i_dm
                );
            }
        }
        band_points += in_band;
    }
    println!(
        "P7 vs 2-D scan (h = {h:.3} A, δ = {delta_nm} N·m): {band_points} feasible band points"
    );
    assert!(
        band_points > 1000,
        "the scan hit too few feasible points: {band_points}"
    );
}

/// Speeds where the boundaries are checked: low speed (P4 > P2), the MTPA/field-weakening
/// transition, field weakening, and near the maximum speed (where zero torque is
/// infeasible).
fn boundary_speeds(m: &Machine) -> Vec<f64> {
    let w_max = max_speed(m);
    vec![
        30.0,
        50.0,
        80.0,
        150.0,
        250.0,
        400.0,
        600.0,
        800.0,
        1000.0,
        w_max - 5.0,
        w_max - 0.5,
    ]
}

fn bus(m: &Machine, t: f64, w: f64) -> Option<f64> {
    min_loss(m, t, w).map(|op| op.bus_current_a)
}

/// Step beyond a boundary, N·m: 1000× the boundary solver's 1e-6 N·m tolerance, still
/// 1e-5 of the torque range.
const STEP_NM: f64 = 1e-3;

#[test]
fn capability_boundaries_p1_p2_p3_are_feasible_and_a_step_beyond_is_not() {
    let m = table_i_machine();
    for w in boundary_speeds(&m) {
        let b = boundaries_at(&m, w);
        let ctx = format!("ω {w}: {b:?}");
        let p2 = b
            .p2_min_braking_nm
            .expect("braking is feasible at every speed");
        let p3 = b.p3_max_braking_nm.expect("P3 exists with P2");
        assert!(min_loss(&m, p2, w).is_some(), "{ctx}: P2 infeasible");
        assert!(
            min_loss(&m, p2 + STEP_NM, w).is_some(),
            "{ctx}: P2 + ε infeasible"
        );
        assert!(
            min_loss(&m, p2 - STEP_NM, w).is_none(),
            "{ctx}: P2 − ε feasible"
        );
        match b.p1_max_motoring_nm {
            Some(p1) => {
                assert!(p1 >= 0.0, "{ctx}");
                assert_eq!(p3, 0.0, "{ctx}: P3 with motoring possible");
                assert!(min_loss(&m, p1, w).is_some(), "{ctx}: P1 infeasible");
                assert!(min_loss(&m, p1 - STEP_NM, w).is_some(), "{ctx}: P1 − ε");
                assert!(
                    min_loss(&m, p1 + STEP_NM, w).is_none(),
                    "{ctx}: P1 + ε feasible"
                );
            }
            None => {
                // Zero torque is infeasible: P3 < 0 is the upper end of the capability.
                assert!(p3 < 0.0, "{ctx}");
                assert!(min_loss(&m, 0.0, w).is_none(), "{ctx}: T = 0 feasible");
                assert!(min_loss(&m, p3, w).is_some(), "{ctx}: P3 infeasible");
                assert!(
                    min_loss(&m, p3 + STEP_NM, w).is_none(),
                    "{ctx}: P3 + ε feasible"
                );
            }
        }
    }
}

#[test]
fn regenerative_boundaries_p4_p5_p6_lose_their_property_a_step_beyond() {
    let m = table_i_machine();
    let mut low_speed_cases = 0;
    for w in boundary_speeds(&m) {
        let b: SpeedBoundaries = boundaries_at(&m, w);
        let ctx = format!("ω {w}: {b:?}");
        let p2 = b.p2_min_braking_nm.unwrap();
        let p3 = b.p3_max_braking_nm.unwrap();
        let (Some(p4), Some(p5), Some(p6)) = (
            b.p4_min_regen_nm,
            b.p5_max_regen_nm,
            b.p6_max_regen_current_nm,
        ) else {
            panic!("{ctx}: Table I regenerates at every speed above zero");
        };
        assert!(p2 <= p4 && p4 <= p6 && p6 <= p5 && p5 <= p3, "{ctx}: order");
        let i4 = bus(&m, p4, w).expect("P4 feasible");
        let i5 = bus(&m, p5, w).expect("P5 feasible");
        let i6 = bus(&m, p6, w).expect("P6 feasible");
        // On the boundary i_bus = 0; the boundaries come from warm-started solves and this
        // check from cold ones. Both locate i_dm to ~1e-7 A, which on a voltage-limited
        // optimum moves i_bus by up to ~1e-8 A, so allow 1e-7 A (4e-5 W at the battery).
        assert!(
            i4 <= 1e-7 && i5 <= 1e-7,
            "{ctx}: i_bus(P4) {i4}, i_bus(P5) {i5}"
        );
        // The reported current comes from a warm-started solve, this one from a cold
        // start: the same optimum to rounding, not necessarily the same bits.
        let reported = b.p6_bus_current_a.expect("P6 current reported");
        assert!(
            (i6 - reported).abs() <= 1e-9 * (1.0 + i6.abs()),
            "{ctx}: reported P6 current {reported}, recomputed {i6}"
        );
        assert!(i6 < 0.0, "{ctx}: P6 does not charge");
        if p4 > p2 + STEP_NM {
            low_speed_cases += 1;
            let below = bus(&m, p4 - STEP_NM, w).expect("P4 − ε is above P2");
            assert!(below > 0.0, "{ctx}: i_bus(P4 − ε) = {below} ≤ 0");
            assert!(bus(&m, p4 + STEP_NM, w).unwrap() <= 0.0, "{ctx}: P4 + ε");
        }
        if p5 < p3 - STEP_NM {
            let above = bus(&m, p5 + STEP_NM, w).expect("P5 + ε is below P3");
            assert!(above > 0.0, "{ctx}: i_bus(P5 + ε) = {above} ≤ 0");
            assert!(bus(&m, p5 - STEP_NM, w).unwrap() <= 0.0, "{ctx}: P5 − ε");
        }
        // P6: a step either side (where feasible) draws more, and a brute-force scan of
        // the whole braking range [P2, P3] finds no torque of lower bus current. P6 is
        // found by Brent to 1e-6 N·m, which at a smooth interior minimum costs O(1e-12) A,
        // and each φ(T) is a P7 solve good to SOLVER_LOSS_TOL_W / V_bat ≈ 3e-7 A; 1e-6 A
        // covers both.
        let tol_a = 1e-6;
        for t in [p6 - 0.1, p6 + 0.1] {
            if t >= p2 && t <= p3 {
                let i = bus(&m, t, w).unwrap();
                assert!(
                    i >= i6 - tol_a,
                    "{ctx}: i_bus({t}) = {i} < i_bus(P6) = {i6}"
                );
            }
        }
        let n = 2001;
        for k in 0..n {
            let t = p2 + (p3 - p2) * k as f64 / (n - 1) as f64;
            if let Some(i) = bus(&m, t, w) {
                assert!(
                    i >= i6 - tol_a,
                    "{ctx}: scan i_bus({t}) = {i} < i_bus(P6) = {i6}"
                );
            }
        }
    }
    assert!(low_speed_cases >= 3, "expected P4 > P2 at 30, 50, 80 rad/s");
}

#[test]
fn max_speed_separates_feasible_from_infeasible_speeds() {
    let m = table_i_machine();
    let w_max = max_speed(&m);
    let eps = 1e-3; // 1000× the speed tolerance of max_speed (1e-6 rad/s)
    assert!(speed_is_feasible(&m, w_max - eps), "just below {w_max}");
    assert!(!speed_is_feasible(&m, w_max + eps), "just above {w_max}");
    let (lo, hi) = torque_range(&m, w_max - eps).expect("range just below max speed");
    assert!(min_loss(&m, 0.5 * (lo + hi), w_max - eps).is_some());
    // Independently of speed_is_feasible: no torque on a 0.5 N·m grid is feasible above.
    let tb = m.torque_bound();
    let n = (2.0 * tb / 0.5) as usize;
    for k in 0..=n {
        let t = -tb + 0.5 * k as f64;
        assert!(
            min_loss(&m, t, w_max + eps).is_none(),
            "T {t} feasible at ω {} > max speed {w_max}",
            w_max + eps
        );
    }
    println!("max speed {w_max:.6} rad/s; capability just below: [{lo:.3}, {hi:.3}] N·m");
}

#[test]
fn nonregenerative_speed_ranges_match_the_boundaries() {
    let m = table_i_machine();
    let curves = boundary_curves(&m, 60);
    println!(
        "low-speed non-regen: {:?}; high-speed non-regen: {:?}; regen: {:?}",
        curves.low_speed_nonregen_speeds,
        curves.high_speed_nonregen_speeds,
        curves.regenerative_speeds
    );
    let inside = |ranges: &[(f64, f64)], w: f64| ranges.iter().any(|&(a, b)| w >= a && w <= b);
    // Probe speeds away from the interval ends by 1 rad/s (the ends are refined to 1e-3).
    let w_max = curves.max_speed_rad_s;
    for k in 1..200 {
        let w = w_max * k as f64 / 200.0;
        let near_end = curves
            .low_speed_nonregen_speeds
            .iter()
            .chain(&curves.high_speed_nonregen_speeds)
            .any(|&(a, b)| (w - a).abs() < 1.0 || (w - b).abs() < 1.0);
        if near_end {
            continue;
        }
        let b = boundaries_at(&m, w);
        let p2 = b.p2_min_braking_nm.unwrap();
        let p3 = b.p3_max_braking_nm.unwrap();
        // Low-speed region exists iff braking at P2 drains the battery.
        let low = bus(&m, p2, w).unwrap() > 0.0;
        // High-speed region exists iff braking at P3 drains the battery.
        let high = bus(&m, p3, w).unwrap() > 0.0;
        assert_eq!(
            inside(&curves.low_speed_nonregen_speeds, w),
            low,
            "ω {w}: low-speed range vs i_bus(P2)"
        );
        assert_eq!(
            inside(&curves.high_speed_nonregen_speeds, w),
            high,
            "ω {w}: high-speed range vs i_bus(P3)"
        );
    }
}

#[test]
fn regions_classify_points_chosen_in_each_region() {
    let m = table_i_machine();
    let class =
        |t: f64, w: f64, b: &SpeedBoundaries| classify(t, bus(&m, t, w), b.p6_max_regen_current_nm);
    // Hand-placed points at a low and a field-weakening speed.
    for w in [50.0, 800.0] {
        let b = boundaries_at(&m, w);
        let (p1, p2) = (b.p1_max_motoring_nm.unwrap(), b.p2_min_braking_nm.unwrap());
        let (p4, p5, p6) = (
            b.p4_min_regen_nm.unwrap(),
            b.p5_max_regen_nm.unwrap(),
            b.p6_max_regen_current_nm.unwrap(),
        );
        let ctx = format!("ω {w}: {b:?}");
        assert_eq!(class(0.5 * p1, w, &b), Region::Motoring, "{ctx}");
        assert_eq!(class(0.0, w, &b), Region::Motoring, "{ctx}: zero torque");
        assert_eq!(class(p1 + 1.0, w, &b), Region::Infeasible, "{ctx}");
        assert_eq!(class(p2 - 1.0, w, &b), Region::Infeasible, "{ctx}");
        assert_eq!(class(0.5 * (p4 + p6), w, &b), Region::Regenerative, "{ctx}");
        assert_eq!(class(0.5 * (p6 + p5), w, &b), Region::Regenerative, "{ctx}");
        assert_eq!(
            class(0.5 * p5, w, &b),
            Region::NonRegenerativeHighSpeed,
            "{ctx}"
        );
        if w < 100.0 {
            assert!(p4 > p2 + 1.0, "{ctx}: low-speed region expected");
            assert_eq!(
                class(0.5 * (p2 + p4), w, &b),
                Region::NonRegenerativeLowSpeed,
                "{ctx}"
            );
        } else {
            assert_eq!(p4, p2, "{ctx}: no low-speed region expected");
            assert_eq!(class(p2 + 0.1, w, &b), Region::Regenerative, "{ctx}");
        }
    }
    // Random points: the region from the boundaries alone must match classify.
    let seed = 0x5EED_0004;
    let mut rng = SplitMix64(seed);
    let w_max = max_speed(&m);
    let mut counts = [0usize; 5];
    for case in 0..300 {
        // Half the speeds below 150 rad/s, where the low-speed region lives.
        let w = if case % 2 == 0 {
            rng.uniform(1.0, 150.0)
        } else {
            rng.uniform(1.0, w_max - 0.01)
        };
        let b = boundaries_at(&m, w);
        let p2 = b.p2_min_braking_nm.unwrap();
        let p3 = b.p3_max_braking_nm.unwrap();
        let (p4, p5) = (b.p4_min_regen_nm.unwrap(), b.p5_max_regen_nm.unwrap());
        let top = b.p1_max_motoring_nm.unwrap_or(p3);
        // Torques spanning the capability with 10 N·m either side (for infeasible points).
        let t = rng.uniform(p2 - 10.0, top + 10.0);
        let edges = [p2, p3, p4, p5, top];
        if edges.iter().any(|&e| (t - e).abs() < STEP_NM) {
            continue;
        }
        let expected = if t < p2 || t > top {
            Region::Infeasible
        } else if t >= 0.0 {
            Region::Motoring
        } else if t < p4 {
            Region::NonRegenerativeLowSpeed
        } else if t <= p5 {
            Region::Regenerative
        } else {
            Region::NonRegenerativeHighSpeed
        };
        let got = class(t, w, &b);
        assert_eq!(
            got, expected,
            "seed {seed:#x} case {case}: T {t}, ω {w}, {b:?}"
        );
        counts[match got {
            Region::Motoring => 0,
            Region::Regenerative => 1,
            Region::NonRegenerativeLowSpeed => 2,
            Region::NonRegenerativeHighSpeed => 3,
            Region::Infeasible => 4,
        }] += 1;
    }
    println!("random region counts [motoring, regen, low, high, infeasible]: {counts:?}");
    assert!(
        counts.iter().all(|&c| c > 0),
        "every region sampled: {counts:?}"
    );
}

#[test]
fn loss_map_interpolation_error_against_exact_and_power_balance() {
    let m = table_i_machine();
    let (dt, dw) = (5.0, 20.0);
    let map = LossMap::build(&m, dt, dw).expect("map builds");
    let v_bat = m.battery.open_circuit_voltage_v;
    // Power balance at every grid node the map reports as feasible.
    let mut nodes = 0;
    for (t, w, p) in map.grid_points() {
        let Some(p) = p else { continue };
        nodes += 1;
        let scale = p
            .electrical_power_w
            .abs()
            .max(p.mechanical_power_w.abs())
            .max(1.0);
        let balance = p.mechanical_power_w + p.copper_loss_w + p.iron_loss_w + p.battery_loss_w;
        assert!(
            rel_err(p.electrical_power_w, balance, scale) < 1e-9,
            "node (T {t}, ω {w}): P_e {} vs {balance}",
            p.electrical_power_w
        );
    }
    assert!(nodes > 1000, "{nodes} feasible nodes");

    // Random lookups against exact P7. "Interior" points lie in a cell whose four nodes,
    // and the nodes one torque step beyond them, are strictly inside the exact capability
    // of their columns, so the bilinear interpolant sees only true P7 values and the
    // curvature stencil below stays feasible; "edge" points lie in cells cut by the
    // capability boundary, where nodes outside hold boundary values (reported, and bounded
    // only loosely: there the map trades accuracy for never extrapolating).
    let seed = 0x5EED_0005;
    let mut rng = SplitMix64(seed);
    let w_max = map.max_speed_rad_s();
    let loss_at =
        |t: f64, w: f64| min_loss(&m, t, w).map(|op| op.total_loss_w() - op.battery_loss_w);
    let (mut interior, mut edge) = (Vec::new(), Vec::new());
    // Largest second differences of the exact machine loss W_copper + W_iron (what the map
    // interpolates) across one cell, in T and in ω, W/(N·m)² and W/(rad/s)².
    let (mut d2t_max, mut d2w_max) = (0.0f64, 0.0f64);
    let mut worst = (0.0, 0.0, 0.0);
    for _ in 0..3000 {
        let w = rng.uniform(0.0, w_max * 0.999);
        let Some((lo, hi)) = map.torque_range(w) else {
            continue;
        };
        let t = rng.uniform(lo, hi);
        let (Some(approx), Some(exact)) = (map.lookup(t, w), min_loss(&m, t, w)) else {
            continue;
        };
        let scale = approx.electrical_power_w.abs().max(1.0);
        let balance = approx.mechanical_power_w
            + approx.copper_loss_w
            + approx.iron_loss_w
            + approx.battery_loss_w;
        assert!(
            rel_err(approx.electrical_power_w, balance, scale) < 1e-9,
            "lookup balance"
        );
        let err = (approx.bus_current_a - exact.bus_current_a).abs();
        let (w0, w1) = ((w / dw).floor() * dw, ((w / dw).floor() + 1.0) * dw);
        let (t0, t1) = ((t / dt).floor() * dt, ((t / dt).floor() + 1.0) * dt);
        let cell_inside = [w0, w1.min(w_max * (1.0 - 1e-9))]
            .iter()
            .all(|&wc| torque_range(&m, wc).is_some_and(|(l, h)| t0 - dt > l && t1 + dt < h));
        if !cell_inside {
            edge.push(err);
            continue;
        }
        interior.push(err);
        if err > worst.0 {
            worst = (err, t, w);
        }
        let l0 = exact.total_loss_w() - exact.battery_loss_w;
        if let (Some(a), Some(b)) = (loss_at(t - dt, w), loss_at(t + dt, w)) {
            d2t_max = d2t_max.max((a - 2.0 * l0 + b).abs() / (dt * dt));
        }
        if let (Some(a), Some(b)) = (loss_at(t, w - dw), loss_at(t, w + dw)) {
            d2w_max = d2w_max.max((a - 2.0 * l0 + b).abs() / (dw * dw));
        }
    }
    let stats = |v: &[f64]| {
        let max = v.iter().cloned().fold(0.0, f64::max);
        (max, v.iter().sum::<f64>() / v.len().max(1) as f64, v.len())
    };
    let (imax, imean, ni) = stats(&interior);
    let (emax, emean, ne) = stats(&edge);
    // Bilinear interpolation error ≤ (h_T² max|∂²L/∂T²| + h_ω² max|∂²L/∂ω²|)/8 for a smooth
    // L. P7's loss has kinks where a limit of eq (7) becomes active (the corner speed and
    // field weakening); across a kink of slope jump Δs the interpolation error is up to
    // Δs·h/4 while a second difference over ±h sees at least Δs/(h)·(1 − |offset|/h), so
    // the smooth bound is taken twice: (h²/4)·max D². The curvatures are measured from
    // exact P7 at the sample points (not from the map), and the loss error becomes a bus
    // current error through ∂i_bus/∂P = 1/(V_bat − 2 R_bat i_bus) ≤ 1/(0.9 V_bat) for
    // |i_bus| ≤ I_max-scale currents. In the MTPA region, for scale, L ≈ R (T/NΛ)² +
    // (NΛω)²/R_i gives 0.67 W/(N·m)² and 0.0074 W/(rad/s)², i.e. ≈ 0.007 A: the
    // voltage-limited region's curvature dominates.
    let bound_a = (dt * dt * d2t_max + dw * dw * d2w_max) / 4.0 / (0.9 * v_bat);
    println!(
        "loss map {dt} N·m × {dw} rad/s: interior cells |Δi_bus| max {imax:.4} A (at T {:.2}, ω {:.2}), \
         mean {imean:.5} A ({ni} pts); edge cells max {emax:.4} A, mean {emean:.5} A ({ne} pts); \
         max D²_T {d2t_max:.4} W/(N·m)², max D²_ω {d2w_max:.5} W/(rad/s)², bound {bound_a:.4} A",
        worst.1, worst.2
    );
    assert!(ni > 1000, "{ni} interior points");
    assert!(
        imax <= bound_a,
        "interior max |Δi_bus| {imax} A > bound {bound_a} A (seed {seed:#x})"
    );
    // The mean is dominated by the smooth MTPA region, far below the worst case.
    assert!(imean <= bound_a / 10.0, "interior mean |Δi_bus| {imean} A");
}

#[test]
fn parameters_round_trip_through_toml_and_json() {
    let p = Params::default();
    let toml_text = params::to_toml(&p);
    let back: Params = params::from_str(&toml_text, "table_i.toml").expect("TOML reads back");
    assert_eq!(back, p, "TOML round trip");
    let json = serde_json::to_string_pretty(&p).expect("serializes");
    let back: Params = params::from_str(&json, "table_i.json").expect("JSON reads back");
    assert_eq!(back, p, "JSON round trip");
    // Table I figures survive the round trip in SI (the mH and mΩ converted once).
    assert_eq!(back.machine.q_inductance_h, 0.6039e-3);
    assert_eq!(back.battery.internal_resistance_ohm, 24.7e-3);
    assert_eq!(back.machine.current_limit_a, 300.0);
}

#[test]
fn table_i_parameter_file_equals_the_defaults() {
    // Table I under the paper's preset is the car file in params/ (every entry).
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("params/table_i.toml");
    assert!(
        path.exists(),
        "{} is missing: Table I ships as a car file",
        path.display()
    );
    let car = regenblend::car::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        car.params,
        regenblend::cosim::CoSimParams::paper(),
        "{} differs from Table I under the paper's preset",
        path.display()
    );
    assert_eq!(car.driver, regenblend::driver::DriverParams::default());
}

#[test]
fn warm_started_p7_matches_the_global_solve() {
    // The loss map and the exact-mode searches start P7 from a nearby solution's i_dm
    // (`min_loss_near`). From any guess within a few amperes of the optimum it must reach
    // the global solve's loss, including near the capability boundary where the feasible
    // i_dm set is narrow; guesses far off (±60 A) must still never give a worse point.
    let m = table_i_machine();
    let w_max = max_speed(&m);
    let seed = 0x5EED_0007;
    let mut rng = SplitMix64(seed);
    let (mut near_boundary, mut compared) = (0, 0);
    for k in 0..3000 {
        let (t, w) = if k % 3 == 0 {
            // Within 1 N·m of a capability limit.
            let w = rng.uniform(1.0, 0.999 * w_max);
            let (lo, hi) = torque_range(&m, w).unwrap();
            let edge = if rng.uniform(0.0, 1.0) < 0.5 { lo } else { hi };
            near_boundary += 1;
            ((edge + rng.uniform(-1.0, 1.0)).clamp(lo, hi), w)
        } else {
            random_capable_point(&m, &mut rng, w_max)
        };
        let Some(global) = min_loss(&m, t, w) else {
            continue;
        };
        for spread in [3.0, 60.0] {
            let guess = global.i_dm + rng.uniform(-spread, spread);
            let near = min_loss_near(&m, t, w, guess)
                .unwrap_or_else(|| panic!("seed {seed:#x}: T {t} ω {w} guess {guess}: no point"));
            assert!(
                near.within_limits(&m, 1e-9),
                "seed {seed:#x}: T {t} ω {w}: limits"
            );
            let (a, b) = (near.total_loss_w(), global.total_loss_w());
            assert!(
                a <= b + 1e-6 * b.max(1.0),
                "seed {seed:#x}: T {t} ω {w} guess {guess}: warm loss {a} W > global {b} W"
            );
            compared += 1;
        }
    }
    assert!(
        compared > 5000 && near_boundary > 900,
        "{compared} {near_boundary}"
    );
}

#[test]
fn efficiency_is_zero_where_no_power_is_converted() {
    use regenblend::machine::efficiency;
    // Eq (9) in both quadrants.
    assert_eq!(efficiency(10.0, 12.5), 0.8);
    assert_eq!(efficiency(-10.0, -8.0), 0.8);
    assert_eq!(efficiency(-10.0, 2.0), 0.0);
    // A host's interpolation a few ulps off zero speed (fmuCheck's, at rest): T omega of
    // 4e-17 W over an iron loss of 7.5e-9 W is no conversion, not an efficiency of 5e-9.
    assert_eq!(efficiency(3.99e-17, 7.5e-9), 0.0);
    assert_eq!(efficiency(-1e-4, -1e-5), 0.0);
}
