//! Outputs are continuous in the inputs. A relative change δ of the inputs may change a
//! real output y by at most K·δ·(|y| + s_y), s_y the output's scale (below):
//!
//! - The model is piecewise smooth in its inputs with bounded slopes (the table is linear
//!   between nodes), so its relative sensitivities |x ∂y/∂x| / (|y| + s_y) are O(1–100):
//!   copper loss ∝ T², iron loss ∝ ω², unmet force and torque ∝ demand; the steepest are in
//!   the table's last speed cell, where the capability region closes. K = 1e3 (and 1e5
//!   for one-ulp changes, where rounding amplified by cancellations dominates); the test
//!   prints the largest ratio it saw.
//! - A search that stops anywhere within its tolerance breaks this by orders of
//!   magnitude: the optimal strategy over the table once moved the copper loss by a
//!   millionth of itself for one ulp of speed, ten orders above the ulp bound.
//! - Exact mode solves P7 and the capability limits numerically per call, so it is
//!   continuous only up to those solvers' tolerances (P7's i_dm to 1e-5 A, which splits
//!   copper and iron losses; the capability limit to 1e-6 N·m, which sets the saturated
//!   torque beyond P1): a floor of 5e-7·(|y| + s_y) is allowed on top.
//!   Its optimal strategy no longer searches per call (which left 1e-4 N·m of noise).
//!
//! Strategies I, II and optimal are continuous by definition; III and IV move a point to
//! P6 or zero when its region changes, a jump the paper defines (Table II), so they are
//! left out, as is the region (an enumeration). So are the other jumps by definition:
//! where the machine stops being able to hold zero torque near its maximum speed, and the
//! maximum speed itself (both leave the range and say so: `machine.range`).

use regenblend::blend::{LossModel, Strategy};
use regenblend::cosim::{CoSim, CoSimParams, Outputs};

/// Relative input perturbation.
const DELTA: f64 = 1e-9;
/// Allowed amplification of a relative input change, and of a one-ulp change (module docs).
const K: f64 = 1e3;
const K_ULP: f64 = 1e5;
/// Exact mode: the solvers' tolerance floor, relative to |y| + s_y (module docs).
const EXACT_FLOOR: f64 = 5e-7;

/// xorshift64*: deterministic, dependency-free randomness.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The real outputs with their scales s_y.
fn outputs(o: &Outputs) -> [(&'static str, f64, f64); 15] {
    [
        ("machine.speed", o.machine_speed_rad_s, 1.0),
        ("machine.torque", o.machine_torque_nm, 10.0),
        (
            "friction.torque_at_wheels",
            o.friction_torque_wheel_nm,
            10.0,
        ),
        ("battery.current", o.battery_current_a, 10.0),
        ("battery.bus_voltage", o.bus_voltage_v, 1.0),
        ("battery.power", o.battery_power_w, 1e3),
        ("machine.mechanical_power", o.mechanical_power_w, 1e3),
        ("machine.copper_loss", o.copper_loss_w, 10.0),
        ("machine.iron_loss", o.iron_loss_w, 10.0),
        ("battery.loss", o.battery_loss_w, 10.0),
        ("unmet_drive_force", o.unmet_drive_force_n, 10.0),
        ("boundary.p1_torque", o.p1_torque_nm, 10.0),
        ("boundary.p2_torque", o.p2_torque_nm, 10.0),
        ("boundary.p4_torque", o.p4_torque_nm, 10.0),
        ("boundary.p6_torque", o.p6_torque_nm, 10.0),
    ]
}

fn at(m: &mut CoSim, x: [f64; 3]) -> Outputs {
    m.inputs.speed_m_s = x[0];
    m.inputs.brake_demand_n = x[1];
    m.inputs.drive_demand_n = x[2];
    m.evaluate();
    *m.outputs()
}

/// The worst ratios |Δy| / (δ (|y| + s_y)) over `n` random inputs, for relative changes δ
/// up to DELTA and for one-ulp changes (δ = ε), with where they occur.
fn worst_ratio(model: LossModel, strategy: Strategy, n: usize, seed: u64) -> [(f64, String); 2] {
    let mut m = CoSim::new(CoSimParams {
        loss_model: model,
        strategy,
        ..CoSimParams::default()
    })
    .unwrap();
    m.prepare().unwrap();
    let mut rng = Rng(seed);
    let mut worst = [(0.0f64, String::new()), (0.0f64, String::new())];
    for _ in 0..n {
        // Speeds over the whole range (the machine's maximum is 43.2 m/s), demands of
        // either sign and sometimes both.
        let v = 0.05 + 45.0 * rng.unit();
        let pick = rng.unit();
        let f = 6000.0 * rng.unit() * rng.unit();
        let (brake, drive) = if pick < 0.45 {
            (f, 0.0)
        } else if pick < 0.9 {
            (0.0, f)
        } else {
            (f, 3000.0 * rng.unit())
        };
        let x = [v, brake, drive];
        let y = outputs(&at(&mut m, x));
        for (variant, slot) in worst.iter_mut().enumerate() {
            // Each input scaled by 1 + δ_k, |δ_k| ≤ DELTA; or moved by one ulp.
            let (xp, d) = if variant == 0 {
                let xp = x.map(|xi| xi * (1.0 + DELTA * (2.0 * rng.unit() - 1.0)));
                (xp, DELTA)
            } else {
                (x.map(|xi| f64::from_bits(xi.to_bits() + 1)), f64::EPSILON)
            };
            let yp = outputs(&at(&mut m, xp));
            for ((name, a, s), (_, b, _)) in y.iter().zip(&yp) {
                let r = (b - a).abs() / (d * (a.abs() + s));
                if r > slot.0 {
                    *slot = (
                        r,
                        format!(
                            "{name}: {a} -> {b} at {x:?} -> {xp:?} ({})",
                            strategy.label()
                        ),
                    );
                }
            }
        }
    }
    worst
}

#[test]
fn tiny_input_changes_give_proportionally_tiny_output_changes_over_the_table() {
    for strategy in [
        Strategy::FrictionOnly,
        Strategy::ElectricAsRequested,
        Strategy::Optimal,
    ] {
        let [rel, ulp] = worst_ratio(LossModel::Table, strategy, 20_000, 0x9e37_79b9_7f4a_7c15);
        println!(
            "table {}: δ ≤ {DELTA}: {:.3e} at {}",
            strategy.label(),
            rel.0,
            rel.1
        );
        println!(
            "table {}: one ulp: {:.3e} at {}",
            strategy.label(),
            ulp.0,
            ulp.1
        );
        assert!(rel.0 <= K, "table: {:.3e} > {K} at {}", rel.0, rel.1);
        assert!(
            ulp.0 <= K_ULP,
            "table: {:.3e} > {K_ULP} at {}",
            ulp.0,
            ulp.1
        );
    }
}

#[test]
fn tiny_input_changes_give_proportionally_tiny_output_changes_in_exact_mode() {
    for strategy in [Strategy::ElectricAsRequested, Strategy::Optimal] {
        let [rel, ulp] = worst_ratio(LossModel::Exact, strategy, 600, 0x2545_f491_4f6c_dd1d);
        println!(
            "exact {}: δ ≤ {DELTA}: {:.3e} at {}",
            strategy.label(),
            rel.0,
            rel.1
        );
        println!(
            "exact {}: one ulp: {:.3e} at {}",
            strategy.label(),
            ulp.0,
            ulp.1
        );
        let (b_rel, b_ulp) = (K + EXACT_FLOOR / DELTA, K_ULP + EXACT_FLOOR / f64::EPSILON);
        assert!(
            rel.0 <= b_rel,
            "exact: {:.3e} > {b_rel:.3e} at {}",
            rel.0,
            rel.1
        );
        assert!(
            ulp.0 <= b_ulp,
            "exact: {:.3e} > {b_ulp:.3e} at {}",
            ulp.0,
            ulp.1
        );
    }
}

#[test]
fn the_optimal_torque_over_the_table_no_longer_jumps_at_udds_504_s() {
    // UDDS t = 504 s: 1 mph with 1425.7 N braking. One ulp of speed moved the copper loss
    // 108.39262 -> 108.39151 W (Brent stopping at -17.99998 or -17.99989 N·m near the
    // table's kink at -18); now the torque is the refined P6 there, the same to the bit.
    let mut m = CoSim::new(CoSimParams::default()).unwrap();
    m.prepare().unwrap();
    let v = 0.44704;
    let a = at(&mut m, [v, 1425.7, 0.0]);
    let b = at(&mut m, [f64::from_bits(v.to_bits() + 1), 1425.7, 0.0]);
    let c = at(&mut m, [f64::from_bits(v.to_bits() - 1), 1425.7, 0.0]);
    for o in [&b, &c] {
        assert!((o.copper_loss_w - a.copper_loss_w).abs() <= 1e-12 * a.copper_loss_w);
        assert!((o.machine_torque_nm - a.machine_torque_nm).abs() <= 1e-12 * 20.0);
    }
    // Exact P6 at this speed is -17.1405 N·m (the table's own minimum sits on the -18 node).
    assert!(
        (a.machine_torque_nm + 17.1405).abs() < 1e-3,
        "{}",
        a.machine_torque_nm
    );
}
