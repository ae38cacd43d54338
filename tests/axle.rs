//! Rear-axle regen optimiser (seed 001): the closed form against clarabel, the paper's two
//! braking events, the constraints at every step, eq 8, time-step convergence, the Fig. 4
//! sweeps and the horizon (jerk-bounded) problem.

use regenblend::axle::event::{paper_decel_grid_g, paper_tolerance_grid};
use regenblend::axle::*;
use regenblend::params;
use std::path::Path;

/// SplitMix64: a small deterministic generator, so the random cases are reproducible
/// without a `rand` dependency.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn with_tolerance(tol: f64) -> AxleParams {
    AxleParams {
        nonlinear_tolerance: tol,
        ..Default::default()
    }
}

#[test]
fn parameter_file_loads_equal_to_the_defaults() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("params/axle_fsae.toml");
    let p: AxleParams = params::load(&path).unwrap();
    assert_eq!(p, AxleParams::default());
    let back: AxleParams = params::from_str(&params::to_toml(&p), "x.toml").unwrap();
    assert_eq!(back, p);
    let e = params::from_str::<AxleParams>("regen_power_limit_w = -5.0\n", "bad.toml").unwrap_err();
    assert!(e.message.contains("regen_power_limit_w = -5"), "{e}");
    let e = params::from_str::<AxleParams>("mass = 300.0\n", "bad.toml").unwrap_err();
    assert!(e.message.contains("mass"), "{e}");
}

#[test]
fn closed_form_matches_clarabel_on_10000_random_inputs() {
    let mut rng = SplitMix(2016);
    let mut counts = [0usize; 4]; // power cap, drivability, axle load, speed window
    let mut worst = 0.0f64;
    for case in 0..10_000 {
        let p = AxleParams {
            mass_kg: rng.uniform(150.0, 600.0),
            cog_height_m: rng.uniform(0.2, 0.6),
            wheelbase_m: rng.uniform(1.4, 2.0),
            static_rear_load_fraction: rng.uniform(0.3, 0.7),
            regen_power_limit_w: rng.uniform(300.0, 20_000.0),
            regen_efficiency: rng.uniform(0.5, 1.0),
            nonlinear_tolerance: rng.uniform(1.0, 4.0),
            ..Default::default()
        };
        let v = rng.uniform(0.0, 45.0);
        let demand = rng.uniform(0.0, 1.2) * p.gravity_m_s2;
        // Feasible: friction alone leaves the rear axle loaded (eq 11).
        let af = rng.uniform(0.0, 1.0) * demand.min(0.95 * p.rear_unload_decel_m_s2());
        let cf = optimise_step(&p, v, af, demand);
        let qp = optimise_step_qp(&p, v, af, demand).unwrap();
        let diff = (cf.regen_decel_m_s2 - qp.regen_decel_m_s2).abs();
        worst = worst.max(diff);
        assert!(diff < 1e-6, "case {case}: {cf:?} vs {qp:?}");
        // Same active limit unless two bounds coincide to within 1e-5.
        let b = step_bounds(&p, v, af, demand);
        let vertex = p.axle_load_vertex_m_s2(af);
        let near_tie = (b.drivability_m_s2 - b.power_cap_m_s2).abs() < 1e-5
            || (b.power_cap_reachable && vertex - b.power_cap_m_s2 < 1e-5);
        if !near_tie {
            assert_eq!(cf.active, qp.active, "case {case}: {b:?}");
        }
        counts[match cf.active {
            ActiveLimit::PowerCap => 0,
            ActiveLimit::Drivability => 1,
            ActiveLimit::AxleLoad => 2,
            ActiveLimit::SpeedWindow => 3,
        }] += 1;
    }
    println!(
        "active counts [cap, drivability, axle load, window] = {counts:?}, worst |Δa| = {worst:e}"
    );
    for (name, n) in ["power cap", "drivability", "axle load", "speed window"]
        .iter()
        .zip(counts)
    {
        assert!(n > 1000, "{name} bound only {n} of 10000 cases");
    }
}

#[test]
fn paper_event_energies_are_reproduced() {
    // The paper gives 2.7 kJ (η = 1.0) and 6.9 kJ (η = 1.3), rounded to 0.1 kJ: a
    // reproduction must lie within ±50 J of each.
    let e10 = run_event(&with_tolerance(1.0)).unwrap();
    let e13 = run_event(&with_tolerance(1.3)).unwrap();
    println!(
        "η = 1.0: {:.1} J; η = 1.3: {:.1} J",
        e10.energy_j, e13.energy_j
    );
    assert!((e10.energy_j - 2700.0).abs() <= 50.0, "{}", e10.energy_j);
    assert!((e13.energy_j - 6900.0).abs() <= 50.0, "{}", e13.energy_j);
    // The paper's "4.2 kJ difference".
    assert!((e13.energy_j - e10.energy_j - 4200.0).abs() <= 100.0);
    // Fig. 3a: at η = 1 the cap never binds (steady brake output); Fig. 3b: at 1.3 it does.
    assert_eq!(e10.active_counts()[0], 0);
    assert!(e13.active_counts()[0] > 1000);
}

fn check_constraints(p: &AxleParams, e: &BrakingEvent) {
    let dt = e.time_step_s;
    for (k, s) in e.steps.iter().enumerate() {
        let ar = s.regen_decel_m_s2;
        let at = format!(
            "η {} a_d {} step {k}: {s:?}",
            p.nonlinear_tolerance, p.desired_decel_g
        );
        assert!(ar >= 0.0, "{at}");
        assert!(
            s.regen_power_w <= p.regen_power_limit_w * (1.0 + 1e-12) + 1e-9,
            "eq 9 {at}"
        );
        assert!(
            ar <= (p.nonlinear_tolerance * s.drivability_reference_m_s2 - s.friction_decel_m_s2)
                .max(0.0)
                + 1e-12,
            "eq 12 {at}"
        );
        assert!(
            ar <= p.wheel_contact_bound_m_s2(s.friction_decel_m_s2),
            "eq 11 {at}"
        );
        if !p.in_speed_window(s.speed_m_s) {
            assert_eq!(ar, 0.0, "eq 10 {at}");
        }
        assert!((s.friction_decel_m_s2 - p.friction_share * s.demand_decel_m_s2).abs() < 1e-12);
        if let Some(next) = e.steps.get(k + 1) {
            let euler = s.speed_m_s - (s.friction_decel_m_s2 + ar) * dt;
            assert!((next.speed_m_s - euler).abs() < 1e-12, "Euler {at}");
        }
    }
    let last = e.steps.last().unwrap();
    assert!(last.speed_m_s - (last.friction_decel_m_s2 + last.regen_decel_m_s2) * dt <= 0.0);
}

#[test]
fn constraints_hold_at_every_step_of_every_event() {
    let mut n = 0;
    for tol in [1.0, 1.3, 2.0, 3.5, 9.0] {
        for g in [0.2, 0.3, 0.6, 1.0] {
            for reference in [
                DrivabilityReference::CurrentDemand,
                DrivabilityReference::FinalDemand,
            ] {
                let p = AxleParams {
                    nonlinear_tolerance: tol,
                    desired_decel_g: g,
                    drivability_reference: reference,
                    time_step_s: 2e-3,
                    ..Default::default()
                };
                check_constraints(&p, &run_event(&p).unwrap());
                n += 1;
            }
        }
    }
    assert_eq!(n, 40);
}

#[test]
fn energy_is_eq8_on_the_euler_grid() {
    for tol in [1.0, 1.3] {
        let p = with_tolerance(tol);
        let e = run_event(&p).unwrap();
        // Eq 8 from the raw symbols, independently of the library's helpers.
        let (m, h, g) = (p.mass_kg, p.cog_height_m, p.gravity_m_s2);
        let c = p.static_rear_load_fraction * p.wheelbase_m;
        let pref = p.regen_efficiency * m * h / (g * p.wheelbase_m);
        let integrand = |s: &EventStep| {
            let ar = s.regen_decel_m_s2;
            s.speed_m_s * ((g * c / h - s.friction_decel_m_s2) * ar - ar * ar)
        };
        let dt = e.time_step_s;
        let left: f64 = pref * e.steps.iter().map(integrand).sum::<f64>() * dt;
        let sum_p: f64 = e.steps.iter().map(|s| s.regen_power_w).sum::<f64>() * dt;
        assert!((left - e.energy_j).abs() < 1e-9 * e.energy_j);
        assert!((sum_p - e.energy_j).abs() < 1e-9 * e.energy_j);
        let trapezoid: f64 = pref
            * e.steps
                .windows(2)
                .map(|w| 0.5 * (integrand(&w[0]) + integrand(&w[1])))
                .sum::<f64>()
            * dt;
        assert!(
            (trapezoid - e.energy_j).abs() < 1e-3 * e.energy_j,
            "{trapezoid} vs {}",
            e.energy_j
        );
        // The equivalent rear mass never exceeds M, so P_R ≤ M a_R v (eq 1) and E ≤ ΔKE.
        let eq1: f64 = e
            .steps
            .iter()
            .map(|s| m * s.regen_decel_m_s2 * s.speed_m_s)
            .sum::<f64>()
            * dt;
        assert!(e.energy_j < eq1);
        assert!(e.energy_j < 0.5 * m * p.initial_speed_m_s.powi(2));
    }
}

#[test]
fn time_step_has_converged() {
    for tol in [1.0, 1.3] {
        let p = with_tolerance(tol);
        let e = run_event(&p).unwrap().energy_j;
        let half = run_event(&AxleParams {
            time_step_s: 0.5 * p.time_step_s,
            ..p
        })
        .unwrap()
        .energy_j;
        let rel = (e - half).abs() / half;
        println!(
            "η = {tol}: E(dt) = {e:.2} J, E(dt/2) = {half:.2} J, change {:.4} %",
            100.0 * rel
        );
        // docs/results.md's "halving dt changes it by < 0.02 %".
        assert!(rel < 2e-4, "{rel}");
    }
}

#[test]
fn deceleration_sweep_energy_falls_as_deceleration_rises() {
    let rows = sweep_desired_decel(&AxleParams::default(), &paper_decel_grid_g()).unwrap();
    assert_eq!(rows.len(), 17);
    assert!(rows.iter().all(|r| r.nonlinear_tolerance == 1.3));
    for w in rows.windows(2) {
        assert!(w[1].energy_j < w[0].energy_j, "{:?}", w);
    }
    // From 0.2 g to 1 g the energy more than halves (Fig. 4a).
    assert!(rows[16].energy_j < 0.5 * rows[0].energy_j);
    let csv = sweep_csv(&rows);
    assert_eq!(csv.lines().count(), 18);
}

#[test]
fn tolerance_sweep_rises_steeply_then_saturates_below_the_eq13_limit() {
    let p = AxleParams::default();
    let grid = paper_tolerance_grid();
    let rows = sweep_tolerance(&p, &grid).unwrap();
    for w in rows.windows(2) {
        assert!(w[1].energy_j >= w[0].energy_j, "{:?}", w);
    }
    let first = rows[1].energy_j - rows[0].energy_j;
    let last = rows[25].energy_j - rows[24].energy_j;
    assert!(first > 50.0 * last, "first step {first} J, last {last} J");
    // On the plateau eq 12 stops binding once (η − β) a_d exceeds the largest lower root in
    // the window (at v_min): well below the eq 13 limit g c/(h a_d).
    let ad = p.desired_decel_m_s2();
    let af = p.friction_share * ad;
    let eta_sat = p.friction_share + p.power_cap_bound_m_s2(p.min_regen_speed_m_s, af).0 / ad;
    let eq13 = p.tolerance_limit(ad);
    println!("saturation at η ≈ {eta_sat:.3}; eq 13 limit {eq13:.3}");
    assert!(eta_sat < eq13);
    let at = |eta: f64| {
        run_event(&AxleParams {
            nonlinear_tolerance: eta,
            ..p
        })
        .unwrap()
        .energy_j
    };
    let top = at(eq13);
    assert!(at(eta_sat) > 0.98 * top);
    assert!(rows[25].energy_j > 0.99 * top && rows[25].energy_j <= top);
    // Beyond eq 13 nothing changes on the plateau; only the ramp still feels eq 12.
    assert!((at(3.0 * eq13) - top).abs() < 0.01 * top);
}

#[test]
fn per_step_optimum_is_optimal_for_the_whole_default_event() {
    // The event energy is ∫ P_R/(a_F + a_R) dv; per-step maxima are optimal for the event
    // when they stay below the per-speed optimum a*. Check that, then check against
    // perturbed policies run through the same event.
    for tol in [1.0, 1.3] {
        let p = with_tolerance(tol);
        let e = run_event(&p).unwrap();
        for s in &e.steps {
            assert!(s.regen_decel_m_s2 <= p.per_speed_optimal_regen_m_s2(s.friction_decel_m_s2));
        }
        for scale in [0.9, 0.97, 0.99] {
            let scaled = run_event_with(&p, |_, v, af, ad| {
                let a = scale * optimise_step(&p, v, af, ad).regen_decel_m_s2;
                StepSolution {
                    regen_decel_m_s2: a,
                    regen_power_w: p.regen_power_w(v, af, a),
                    active: ActiveLimit::Drivability,
                }
            })
            .unwrap();
            assert!(scaled.energy_j < e.energy_j, "scale {scale}");
        }
    }
}

#[test]
fn per_step_optimum_is_not_event_optimal_when_it_exceeds_the_per_speed_optimum() {
    // A counterexample to §IV's "maximising a_R at each instant maximises the energy":
    // with regen allowed down to 0.5 m/s and a loose tolerance the per-step choice reaches
    // the vertex (g c/h − a_F)/2 at low speed, above a*, and capping it at a* recovers more.
    let p = AxleParams {
        min_regen_speed_m_s: 0.5,
        nonlinear_tolerance: 10.0,
        ..Default::default()
    };
    let greedy = run_event(&p).unwrap();
    assert!(greedy
        .steps
        .iter()
        .any(|s| s.regen_decel_m_s2 > p.per_speed_optimal_regen_m_s2(s.friction_decel_m_s2)));
    let capped = run_event_with(&p, |_, v, af, ad| {
        let a = optimise_step(&p, v, af, ad)
            .regen_decel_m_s2
            .min(p.per_speed_optimal_regen_m_s2(af));
        StepSolution {
            regen_decel_m_s2: a,
            regen_power_w: p.regen_power_w(v, af, a),
            active: ActiveLimit::AxleLoad,
        }
    })
    .unwrap();
    println!(
        "greedy {:.1} J, capped at a* {:.1} J",
        greedy.energy_j, capped.energy_j
    );
    assert!(capped.energy_j > greedy.energy_j * 1.001);
}

/// The horizon tests use a 5 ms grid to keep the debug-build QPs small; the per-step
/// reference is computed on the same grid.
fn horizon_params() -> AxleParams {
    AxleParams {
        time_step_s: 5e-3,
        ..Default::default()
    }
}

#[test]
fn horizon_scp_converges_and_respects_every_constraint() {
    let p = horizon_params();
    let mut previous = 0.0;
    for j in [1.0, 2.0, 5.0, 20.0] {
        let h = solve_horizon(
            &p,
            &HorizonOptions {
                jerk_limit_m_s3: j,
                ..Default::default()
            },
        )
        .unwrap();
        println!(
            "J = {j}: {:.2} J vs per-step {:.2} J in {} iterations: {:?}",
            h.energy_j,
            h.per_step_energy_j,
            h.energy_history_j.len(),
            h.energy_history_j
        );
        assert!(h.converged, "J = {j}: {:?}", h.energy_history_j);
        let hist = &h.energy_history_j;
        let n = hist.len();
        assert!(n >= 2 && (hist[n - 1] - hist[n - 2]).abs() < 1e-6 * hist[n - 1]);
        assert!((h.energy_j - hist[n - 1]).abs() < 1e-9 * h.energy_j);
        // A jerk bound can only cost energy, and less as it loosens.
        assert!(h.energy_j <= h.per_step_energy_j * (1.0 + 1e-9), "J = {j}");
        assert!(h.energy_j > previous);
        previous = h.energy_j;
        // Constraints at the final speeds.
        // The SCP stops at a 1e-6 relative energy change; the speeds then differ from the frozen
        // ones by about as much, and so may the cap.
        assert!(
            h.max_power_excess_w < 1e-6 * p.regen_power_limit_w,
            "{}",
            h.max_power_excess_w
        );
        assert_eq!(h.window_violations, 0);
        let mut prev = 0.0;
        for (k, &a) in h.regen_decel_m_s2.iter().enumerate() {
            assert!(a >= 0.0);
            assert!(
                (a - prev).abs() <= j * p.time_step_s * (1.0 + 1e-6) + 1e-8,
                "jerk at step {k}"
            );
            let demand = regenblend::axle::event::demand_decel_m_s2(&p, h.time_s[k]);
            assert!(
                a <= p
                    .drivability_bound_m_s2(h.friction_decel_m_s2[k], demand)
                    .max(0.0)
                    + 1e-8
            );
            prev = a;
        }
    }
}

#[test]
fn without_a_jerk_bound_the_horizon_is_the_per_step_solution() {
    let p = horizon_params();
    let h = solve_horizon(&p, &HorizonOptions::default()).unwrap();
    assert!(h.converged);
    assert!((h.energy_j - h.per_step_energy_j).abs() < 1e-6 * h.per_step_energy_j);
}

#[test]
fn per_step_is_optimal_once_the_bound_exceeds_its_own_jerk() {
    // With the cut-out at v_min exempt, the per-step solution's largest jerk is the ramp
    // slope (η − β) a_d / t_ramp; any bound above it leaves the per-step solution optimal.
    let p = horizon_params();
    let e = run_event(&p).unwrap();
    let j_star = e.max_regen_jerk_m_s3(false);
    let ramp = (p.nonlinear_tolerance - p.friction_share) * p.desired_decel_m_s2() / p.ramp_time_s;
    assert!((j_star - ramp).abs() < 1e-6 * ramp, "{j_star} vs {ramp}");
    let opts = HorizonOptions {
        jerk_applies_at_cutout: false,
        ..Default::default()
    };
    let above = solve_horizon(
        &p,
        &HorizonOptions {
            jerk_limit_m_s3: 1.05 * j_star,
            ..opts
        },
    )
    .unwrap();
    assert!(
        (above.energy_j - e.energy_j).abs() < 1e-6 * e.energy_j,
        "{} vs {}",
        above.energy_j,
        e.energy_j
    );
    let below = solve_horizon(
        &p,
        &HorizonOptions {
            jerk_limit_m_s3: 0.5 * j_star,
            ..opts
        },
    )
    .unwrap();
    assert!(below.energy_j < 0.999 * e.energy_j);
    // With the cut-out bounded too, the per-step solution needs J ≥ a_R(v_min)/dt.
    let with_cutout = e.max_regen_jerk_m_s3(true);
    let strict = solve_horizon(
        &p,
        &HorizonOptions {
            jerk_limit_m_s3: 1.05 * j_star,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(with_cutout > 100.0 * j_star);
    assert!(strict.energy_j < above.energy_j);
}

#[test]
fn csv_tables_have_one_row_per_step() {
    let e = run_event(&AxleParams {
        time_step_s: 0.01,
        ..Default::default()
    })
    .unwrap();
    let csv = event_csv(&e);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), e.steps.len() + 1);
    assert!(lines[0].starts_with("time_s,speed_m_s"));
    let cols: Vec<&str> = lines[200].split(',').collect();
    assert_eq!(cols.len(), 7);
    assert_eq!(cols[1].parse::<f64>().unwrap(), e.steps[199].speed_m_s);
    assert!(summary_table(&AxleParams::default(), &e).contains("energy regenerated"));
    let rows = jerk_study(
        &horizon_params(),
        &HorizonOptions::default(),
        &[f64::INFINITY],
    )
    .unwrap();
    assert!(jerk_csv(&rows).lines().nth(1).unwrap().starts_with("inf,"));
}

/// The jerk study on the default 1 ms grid, printed with timings. Slow in a debug build:
/// run with `cargo test --release --test axle jerk_study_on_the_default_grid -- --ignored --nocapture`.
#[test]
#[ignore]
fn jerk_study_on_the_default_grid() {
    let p = AxleParams::default();
    let jerks = [0.5, 1.0, 2.0, 2.2, 5.0, 20.0, 100.0, f64::INFINITY];
    for cutout in [true, false] {
        let t = std::time::Instant::now();
        let opts = HorizonOptions {
            jerk_applies_at_cutout: cutout,
            ..Default::default()
        };
        let rows = jerk_study(&p, &opts, &jerks).unwrap();
        let iterations: usize = rows.iter().map(|r| r.iterations).sum();
        println!(
            "jerk bound applies at the cut-out: {cutout}; {iterations} QPs in {:?}",
            t.elapsed()
        );
        print!("{}", jerk_csv(&rows));
        for w in rows.windows(2) {
            assert!(
                w[1].horizon_energy_j >= w[0].horizon_energy_j * (1.0 - 1e-9),
                "{w:?}"
            );
        }
        for r in &rows {
            assert!(r.converged, "{r:?}");
            assert!(
                r.horizon_energy_j <= r.per_step_energy_j * (1.0 + 1e-9),
                "{r:?}"
            );
        }
    }
    let t = std::time::Instant::now();
    let n = 1000;
    let mut sum = 0.0;
    for i in 0..n {
        sum += optimise_step(&p, 5.0 + 14.0 * i as f64 / n as f64, 2.6, 2.943).regen_decel_m_s2;
    }
    println!("closed form: {:?} per step ({sum:.3})", t.elapsed() / n);
    let t = std::time::Instant::now();
    for i in 0..n {
        sum += optimise_step_qp(&p, 5.0 + 14.0 * i as f64 / n as f64, 2.6, 2.943)
            .unwrap()
            .regen_decel_m_s2;
    }
    println!("clarabel QP: {:?} per step ({sum:.3})", t.elapsed() / n);
    let t = std::time::Instant::now();
    let e = run_event(&p).unwrap();
    println!("one event ({} steps): {:?}", e.steps.len(), t.elapsed());
}
