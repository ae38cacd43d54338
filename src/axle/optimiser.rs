//! The per-step problem of seed 001 §IV–V: maximise the regenerated power (eq 7) over the
//! regen deceleration a_R at one instant, given the speed, the friction deceleration and
//! the demand. Solved in closed form (eqs 14–19) and, as a cross-check, as a QP by clarabel.
//!
//! # Why the power cap becomes a linear bound
//!
//! With `A = g c/h − a_F`, the cap (eq 9) is `k (A a − a²) ≤ P_Rmax`, `k = ε_R M h v/(g(c+d))`.
//! Its feasible set `{a ≤ a₋} ∪ {a ≥ a₊}` (when the roots are real) is the complement of an
//! interval: not convex, so it cannot be handed to a convex solver as it stands (it is not
//! a second-order cone either: a concave quadratic on the small side of `≤`). The paper's
//! way out (§IV) is that the objective only increases on `[0, A/2]` (eq 16–17), so nothing
//! beyond the vertex need be considered, and on `[0, A/2]` the cap set is exactly the
//! interval `[0, Re a₋]` (eq 19): the power is increasing there and reaches `P_Rmax` at
//! `a₋`, or never reaches it when the roots are complex (then `Re a₋ = A/2`). The upper
//! root `a₊` gives the same power as `a₋` with more deceleration, so it never beats it.
//! The QP therefore carries the cap as the linear bound `a ≤ Re a₋`; it is equivalent to
//! eq 9 on the region that can contain the optimum.

use super::model::AxleParams;
use crate::params::ParamError;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT::NonnegativeConeT,
    SupportedConeT::ZeroConeT,
};
use serde::{Deserialize, Serialize};

/// Which limit sets the regen deceleration at a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActiveLimit {
    /// Outside the speed window (eq 10): no regen.
    SpeedWindow,
    /// The power cap (eq 9) through the lower root (eqs 15, 19).
    PowerCap,
    /// The drivability tolerance (eq 12). Also reported when eq 12 leaves no room at all
    /// (`η a_desired ≤ a_F`, e.g. zero demand), where a_R = 0.
    Drivability,
    /// The load transfer itself: the unconstrained vertex of eq 7 (eqs 16–17), where more
    /// regen would shift so much load forward that the power falls. Also reported when
    /// friction alone unloads the rear axle (eq 11 with a_R = 0), where a_R = 0.
    AxleLoad,
}

impl ActiveLimit {
    /// A short lower-case name, as used in CSV output.
    pub fn name(self) -> &'static str {
        match self {
            ActiveLimit::SpeedWindow => "speed_window",
            ActiveLimit::PowerCap => "power_cap",
            ActiveLimit::Drivability => "drivability",
            ActiveLimit::AxleLoad => "axle_load",
        }
    }
}

/// The optimum of one step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepSolution {
    /// a_R, regen deceleration, m/s² (≥ 0).
    pub regen_decel_m_s2: f64,
    /// P_R at that a_R, W (eq 7).
    pub regen_power_w: f64,
    /// The limit that sets a_R.
    pub active: ActiveLimit,
}

/// The three upper bounds on a_R at one step, before clamping at a_R ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepBounds {
    /// Eq 19: real part of the lower root (the vertex `A/2` when the roots are complex).
    pub power_cap_m_s2: f64,
    /// Whether the roots of eq 14 are real (the cap can be reached).
    pub power_cap_reachable: bool,
    /// Eq 12.
    pub drivability_m_s2: f64,
    /// Eq 11 (implied by eq 19, kept to show it).
    pub wheel_contact_m_s2: f64,
    /// Eq 10.
    pub in_speed_window: bool,
}

/// All bounds of the per-step problem (eqs 10–12, 19).
pub fn step_bounds(
    p: &AxleParams,
    speed_m_s: f64,
    friction_decel_m_s2: f64,
    desired_decel_m_s2: f64,
) -> StepBounds {
    let (power_cap_m_s2, power_cap_reachable) =
        p.power_cap_bound_m_s2(speed_m_s, friction_decel_m_s2);
    StepBounds {
        power_cap_m_s2,
        power_cap_reachable,
        drivability_m_s2: p.drivability_bound_m_s2(friction_decel_m_s2, desired_decel_m_s2),
        wheel_contact_m_s2: p.wheel_contact_bound_m_s2(friction_decel_m_s2),
        in_speed_window: p.in_speed_window(speed_m_s),
    }
}

/// The per-step optimum in closed form: `a_R = max(0, min(Re a₋, η a_desired − a_F))`
/// (eqs 12, 19 and a_R ≥ 0), zero outside the speed window (eq 10), with the limit that
/// set it. Ties go to drivability, then the power cap. Inputs are not checked: a speed
/// that is not a number falls outside the window and gives zero regen.
///
/// This is the function to call once per co-simulation step to bound electric braking on
/// the rear axle.
pub fn optimise_step(
    p: &AxleParams,
    speed_m_s: f64,
    friction_decel_m_s2: f64,
    desired_decel_m_s2: f64,
) -> StepSolution {
    let b = step_bounds(p, speed_m_s, friction_decel_m_s2, desired_decel_m_s2);
    let (a, active) = if !b.in_speed_window {
        (0.0, ActiveLimit::SpeedWindow)
    } else if b.wheel_contact_m_s2 <= 0.0 {
        (0.0, ActiveLimit::AxleLoad)
    } else if b.drivability_m_s2 <= b.power_cap_m_s2 {
        (b.drivability_m_s2.max(0.0), ActiveLimit::Drivability)
    } else if b.power_cap_reachable {
        (b.power_cap_m_s2, ActiveLimit::PowerCap)
    } else {
        (b.power_cap_m_s2, ActiveLimit::AxleLoad)
    };
    StepSolution {
        regen_decel_m_s2: a,
        regen_power_w: p.regen_power_w(speed_m_s, friction_decel_m_s2, a),
        active,
    }
}

/// Quiet clarabel settings with tolerances tight enough for 1e-8 agreement.
pub(crate) fn quiet_settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        tol_gap_abs: 1e-10,
        tol_gap_rel: 1e-10,
        tol_feas: 1e-10,
        ..DefaultSettings::default()
    }
}

pub(crate) fn solver_error(what: &str, e: impl std::fmt::Debug) -> ParamError {
    ParamError {
        source: "axle".into(),
        message: format!("{what}: clarabel failed: {e:?}"),
    }
}

/// The same per-step problem posed to clarabel as a QP:
///
/// `minimise a² − A a` (eq 7 divided by the positive constant `k`, negated)
/// subject to `a ≤ Re a₋` (eq 19), `a ≤ η a_desired − a_F` (eq 12), `a ≤ A` (eq 11),
/// `−a ≤ 0`, all in the non-negative cone; outside the speed window, or when the upper
/// bounds leave only `a = 0`, the single equality `a = 0` (zero cone).
/// The active limit is read from the solution: the binding inequality with a positive
/// multiplier, or the vertex (`AxleLoad`) when none binds.
pub fn optimise_step_qp(
    p: &AxleParams,
    speed_m_s: f64,
    friction_decel_m_s2: f64,
    desired_decel_m_s2: f64,
) -> Result<StepSolution, ParamError> {
    let b = step_bounds(p, speed_m_s, friction_decel_m_s2, desired_decel_m_s2);
    let headroom = b.wheel_contact_m_s2;
    let p_mat = CscMatrix::new(1, 1, vec![0, 1], vec![0], vec![2.0]);
    let q = [-headroom];
    // Upper-bound rows: eq 19 only in case 1 (real roots); in case 2 the paper drops the
    // cap (its bound would coincide with the vertex, a degenerate active constraint).
    let mut upper: Vec<(f64, Option<ActiveLimit>)> = Vec::new();
    if b.power_cap_reachable {
        upper.push((b.power_cap_m_s2, Some(ActiveLimit::PowerCap)));
    }
    upper.push((b.drivability_m_s2, Some(ActiveLimit::Drivability)));
    upper.push((b.wheel_contact_m_s2, None));
    let forced_zero = !b.in_speed_window || upper.iter().any(|u| u.0 <= 0.0);
    let (a_mat, rhs, cones) = if forced_zero {
        (
            CscMatrix::new(1, 1, vec![0, 1], vec![0], vec![1.0]),
            vec![0.0],
            vec![ZeroConeT(1)],
        )
    } else {
        let m = upper.len() + 1;
        let mut vals = vec![1.0; m];
        vals[m - 1] = -1.0;
        let mut rhs: Vec<f64> = upper.iter().map(|u| u.0).collect();
        rhs.push(0.0);
        (
            CscMatrix::new(m, 1, vec![0, m], (0..m).collect(), vals),
            rhs,
            vec![NonnegativeConeT(m)],
        )
    };
    let mut solver = DefaultSolver::new(&p_mat, &q, &a_mat, &rhs, &cones, quiet_settings())
        .map_err(|e| solver_error("per-step QP setup", e))?;
    solver.solve();
    if solver.solution.status != SolverStatus::Solved {
        return Err(solver_error("per-step QP", solver.solution.status));
    }
    let a = solver.solution.x[0];
    let active = if !b.in_speed_window {
        ActiveLimit::SpeedWindow
    } else if b.wheel_contact_m_s2 <= 0.0 {
        ActiveLimit::AxleLoad
    } else if forced_zero {
        ActiveLimit::Drivability
    } else {
        // The upper bound with the largest multiplier; none binding → the interior vertex.
        let z = &solver.solution.z;
        let scale = 1e-6 * headroom.abs().max(1.0);
        upper
            .iter()
            .zip(z.iter())
            .filter(|(u, zi)| u.1.is_some() && **zi > scale)
            .max_by(|x, y| x.1.total_cmp(y.1))
            .and_then(|(u, _)| u.1)
            .unwrap_or(ActiveLimit::AxleLoad)
    };
    Ok(StepSolution {
        regen_decel_m_s2: a,
        regen_power_w: p.regen_power_w(speed_m_s, friction_decel_m_s2, a),
        active,
    })
}

/// The regen bound at one step when the friction brakes are blended by wire, i.e. fill
/// exactly what regen leaves of the demand: a_F = a_desired − a_R, so the total deceleration
/// a_T = a_desired is fixed and eq 7 becomes linear in a_R,
/// `P_R = ε_R M h v/(g(c+d)) (g c/h − a_desired) a_R`.
///
/// Then a_R ≤ a_desired (regen never brakes harder than asked), a_R ≤ P_Rmax / (that
/// slope) (eq 9), zero outside the speed window (eq 10), and zero once a_desired alone
/// unloads the rear axle (eq 11 with a_T = a_desired). `Drivability` here reports that
/// the demand itself is the bound (tolerance 1: blended braking never over-brakes).
pub fn blended_step(p: &AxleParams, speed_m_s: f64, desired_decel_m_s2: f64) -> StepSolution {
    let a_d = desired_decel_m_s2;
    let headroom = p.rear_unload_decel_m_s2() - a_d;
    let (a, active) = if !p.in_speed_window(speed_m_s) {
        (0.0, ActiveLimit::SpeedWindow)
    } else if a_d.is_nan() || a_d <= 0.0 {
        (0.0, ActiveLimit::Drivability)
    } else if headroom <= 0.0 {
        (0.0, ActiveLimit::AxleLoad)
    } else {
        let slope = p.regen_efficiency * p.load_transfer_kg_s2_per_m() * speed_m_s * headroom;
        let cap = p.regen_power_limit_w / slope;
        if a_d <= cap {
            (a_d, ActiveLimit::Drivability)
        } else {
            (cap, ActiveLimit::PowerCap)
        }
    };
    StepSolution {
        regen_decel_m_s2: a,
        regen_power_w: p.regen_power_w(speed_m_s, a_d - a, a),
        active,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn blended_step_is_the_largest_regen_within_cap_and_demand() {
        let p = AxleParams::default();
        let mut seen = std::collections::HashSet::new();
        for iv in 0..40 {
            for id in 0..40 {
                let v = 1.0 + iv as f64; // 1..40 m/s, both sides of the window
                let a_d = 0.75 * id as f64; // 0..29.25 m/s², past g c/h ≈ 28.3
                let s = blended_step(&p, v, a_d);
                seen.insert(s.active.name());
                let a = s.regen_decel_m_s2;
                assert!(a >= 0.0 && a <= a_d + 1e-12, "v {v} a_d {a_d}: {s:?}");
                assert!(
                    s.regen_power_w <= p.regen_power_limit_w * (1.0 + 1e-12),
                    "{s:?}"
                );
                // Brute force: no larger a_R on a fine grid satisfies every constraint.
                if p.in_speed_window(v) && a_d < p.rear_unload_decel_m_s2() {
                    for k in 1..=400 {
                        let b = a_d * k as f64 / 400.0;
                        let ok = p.regen_power_w(v, a_d - b, b) <= p.regen_power_limit_w;
                        if ok {
                            assert!(b <= a + 1e-9, "v {v} a_d {a_d}: {b} feasible above {a}");
                        }
                    }
                } else {
                    assert_eq!(a, 0.0);
                }
            }
        }
        for name in ["speed_window", "power_cap", "drivability", "axle_load"] {
            assert!(seen.contains(name), "{name} never active: {seen:?}");
        }
    }

    use super::*;

    #[test]
    fn each_limit_is_reported() {
        let p = AxleParams::default();
        let ad = p.desired_decel_m_s2();
        let af = p.friction_share * ad;
        assert_eq!(
            optimise_step(&p, 3.0, af, ad).active,
            ActiveLimit::SpeedWindow
        );
        assert_eq!(
            optimise_step(&p, 19.0, af, ad).active,
            ActiveLimit::PowerCap
        );
        assert_eq!(
            optimise_step(&p, 8.0, af, ad).active,
            ActiveLimit::Drivability
        );
        let loose = AxleParams {
            nonlinear_tolerance: 20.0,
            min_regen_speed_m_s: 0.1,
            ..p
        };
        let s = optimise_step(&loose, 0.5, af, ad);
        assert_eq!(s.active, ActiveLimit::AxleLoad);
        assert!((s.regen_decel_m_s2 - p.axle_load_vertex_m_s2(af)).abs() < 1e-12);
        let capped = optimise_step(&p, 19.0, af, ad);
        assert!((capped.regen_power_w - p.regen_power_limit_w).abs() < 1e-9);
    }

    #[test]
    fn closed_form_beats_a_brute_force_search_over_eq9() {
        // Brute force on the original, non-convex eq 9 (no lower-root reduction).
        let p = AxleParams::default();
        let ad = p.desired_decel_m_s2();
        for &(v, tol) in &[
            (19.0, 1.3),
            (19.0, 3.0),
            (8.0, 1.3),
            (12.0, 2.0),
            (6.0, 9.0),
        ] {
            let q = AxleParams {
                nonlinear_tolerance: tol,
                ..p
            };
            let af = q.friction_share * ad;
            let s = optimise_step(&q, v, af, ad);
            let mut best = 0.0f64;
            let top = q.wheel_contact_bound_m_s2(af);
            for i in 0..=200_000 {
                let a = top * i as f64 / 200_000.0;
                let pw = q.regen_power_w(v, af, a);
                if pw <= q.regen_power_limit_w && a <= q.drivability_bound_m_s2(af, ad) {
                    best = best.max(pw);
                }
            }
            assert!(
                s.regen_power_w >= best - 1e-9,
                "v {v} tol {tol}: {} < {best}",
                s.regen_power_w
            );
            assert!(
                s.regen_power_w - best < 1e-2 * best.max(1.0),
                "v {v} tol {tol}"
            );
        }
    }
}
