//! The reference trajectory: a schedule's samples joined by straight lines, the speed a
//! driver following the schedule exactly would have at any time, with its exact integral
//! (the distance) and its slope (the acceleration).
//!
//! Before the first sample the speed is held at the first value, after the last at the last
//! value (the EPA schedules start and end at rest).

use regenblend::schedule::Schedule;

/// How close to a sample a time is taken as the sample by [`Reference::at_rest`], s: far
/// above the rounding of any host's clock over a schedule (1e-12 s at 2000 s), far below
/// any step a host takes.
pub const SAMPLE_SNAP_S: f64 = 1e-9;

/// A schedule as a piecewise-linear speed trace.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The schedule's name.
    pub name: String,
    time_s: Vec<f64>,
    speed_m_s: Vec<f64>,
    /// ∫ v dt from the first sample to each sample, m (trapezoids: exact for the lines).
    distance_m: Vec<f64>,
}

impl Reference {
    /// The piecewise-linear trace through `schedule`'s samples (at least two, strictly
    /// increasing in time, as `regenblend::schedule` guarantees).
    pub fn new(schedule: &Schedule) -> Self {
        let (t, v) = (&schedule.time_s, &schedule.speed_m_s);
        let mut distance_m = Vec::with_capacity(t.len());
        let mut x = 0.0;
        distance_m.push(x);
        for k in 1..t.len() {
            x += 0.5 * (v[k - 1] + v[k]) * (t[k] - t[k - 1]);
            distance_m.push(x);
        }
        Self {
            name: schedule.name.clone(),
            time_s: t.clone(),
            speed_m_s: v.clone(),
            distance_m,
        }
    }

    /// Time of the first and of the last sample, s.
    pub fn span_s(&self) -> (f64, f64) {
        (self.time_s[0], self.time_s[self.time_s.len() - 1])
    }

    /// The segment [t_j, t_{j+1}] holding `t` (clamped to the first and last segment).
    fn segment(&self, t: f64) -> usize {
        let after = self.time_s.partition_point(|&s| s <= t);
        after.saturating_sub(1).min(self.time_s.len() - 2)
    }

    /// (speed at the segment start, slope, time into the segment) at `t`, inside the span;
    /// `None` outside it.
    fn local(&self, t: f64) -> Option<(usize, f64, f64, f64)> {
        let (first, last) = self.span_s();
        if !(first..=last).contains(&t) {
            return None;
        }
        let j = self.segment(t);
        let dt = self.time_s[j + 1] - self.time_s[j];
        let slope = (self.speed_m_s[j + 1] - self.speed_m_s[j]) / dt;
        Some((j, self.speed_m_s[j], slope, t - self.time_s[j]))
    }

    /// Reference speed at `t`, m/s.
    pub fn speed(&self, t: f64) -> f64 {
        match self.local(t) {
            Some((_, v, slope, tau)) => v + slope * tau,
            None if t < self.time_s[0] => self.speed_m_s[0],
            None => self.speed_m_s[self.speed_m_s.len() - 1],
        }
    }

    /// Reference acceleration at `t`, m/s²: the slope of the segment `t` lies in (the later
    /// one at a sample); 0 outside the span.
    pub fn slope(&self, t: f64) -> f64 {
        self.local(t).map_or(0.0, |(_, _, slope, _)| slope)
    }

    /// ∫ v_ref dt from the first sample to `t`, m (negative before it).
    pub fn distance(&self, t: f64) -> f64 {
        match self.local(t) {
            Some((j, v, slope, tau)) => self.distance_m[j] + v * tau + 0.5 * slope * tau * tau,
            None if t < self.time_s[0] => self.speed_m_s[0] * (t - self.time_s[0]),
            None => {
                let n = self.time_s.len() - 1;
                self.distance_m[n] + self.speed_m_s[n] * (t - self.time_s[n])
            }
        }
    }

    /// `t`, or the sample within [`SAMPLE_SNAP_S`] of it: a host's clock (the sum of its
    /// steps, whole nanoseconds, start + k h) lands a few ulps on either side of a sample,
    /// and a decision taken at the sample must not depend on which side (whether the
    /// reference is at rest; whether the mean speed over a step ending at a stop is zero,
    /// where eq (10)'s rolling force jumps).
    pub fn snapped(&self, t: f64) -> f64 {
        let after = self.time_s.partition_point(|&s| s < t);
        [after.checked_sub(1), Some(after)]
            .into_iter()
            .flatten()
            .filter_map(|k| self.time_s.get(k).copied())
            .find(|&s| (s - t).abs() <= SAMPLE_SNAP_S)
            .unwrap_or(t)
    }

    /// Whether the reference is at rest over the whole of [t0, t1] (each end within
    /// [`SAMPLE_SNAP_S`] of a sample taken at the sample).
    pub fn at_rest(&self, t0: f64, t1: f64) -> bool {
        let (t0, t1) = (self.snapped(t0), self.snapped(t1));
        if self.speed(t0) != 0.0 || self.speed(t1) != 0.0 {
            return false;
        }
        let from = self.time_s.partition_point(|&s| s <= t0);
        let to = self.time_s.partition_point(|&s| s < t1);
        self.speed_m_s[from..to.max(from)].iter().all(|&v| v == 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use regenblend::schedule::{builtin, parse};

    fn trace() -> Reference {
        Reference::new(&parse("time_s,speed_m_s\n0,0\n2,4\n3,4\n5,0\n6,0\n", "t").unwrap())
    }

    #[test]
    fn speed_slope_and_distance_follow_the_lines() {
        let r = trace();
        assert_eq!(r.speed(1.0), 2.0);
        assert_eq!(r.speed(2.5), 4.0);
        assert_eq!(r.speed(4.0), 2.0);
        assert_eq!(r.slope(0.5), 2.0);
        assert_eq!(r.slope(2.0), 0.0, "the later segment at a sample");
        assert_eq!(r.slope(4.5), -2.0);
        assert_eq!(r.slope(7.0), 0.0);
        // Triangle 4 m, rectangle 4 m, triangle 4 m.
        assert_eq!(r.distance(2.0), 4.0);
        assert_eq!(r.distance(1.0), 1.0);
        assert_eq!(r.distance(4.0), 8.0 + 3.0);
        assert_eq!(r.distance(6.0), 12.0);
        assert_eq!(r.distance(9.0), 12.0);
        assert_eq!(r.speed(-1.0), 0.0);
        assert_eq!(r.speed(9.0), 0.0);
    }

    #[test]
    fn rest_is_the_whole_interval() {
        let r = trace();
        assert!(r.at_rest(5.0, 6.0));
        assert!(r.at_rest(5.5, 8.0));
        assert!(!r.at_rest(4.9, 6.0));
        assert!(!r.at_rest(-1.0, 0.5));
        assert!(r.at_rest(-1.0, 0.0));
        // Zero at both ends, moving in between.
        let bump = Reference::new(&parse("time_s,speed_m_s\n0,0\n1,1\n2,0\n", "b").unwrap());
        assert!(!bump.at_rest(0.0, 2.0));
        assert!(bump.at_rest(2.0, 2.0));
        // A reference leaving rest at 20 s: an interval ending a few ulps either side of
        // that sample (a host's clock) is at rest, as one ending at the sample is.
        let wait = Reference::new(&parse("time_s,speed_m_s\n0,0\n20,0\n21,1\n", "w").unwrap());
        for end in [20.0, 20.0 + 4e-15, 20.0 - 4e-15, 20.0 + 0.9e-9] {
            assert!(wait.at_rest(19.9, end), "{end}");
        }
        assert!(!wait.at_rest(19.9, 20.0 + 2e-9));
    }

    #[test]
    fn distance_over_a_schedule_is_its_trapezoid_sum() {
        // From rest to rest the trapezoid and the schedule's left-rectangle sums agree.
        for name in BUILTIN_NAMES {
            let s = builtin(name).unwrap();
            let r = Reference::new(&s);
            let (first, last) = r.span_s();
            let rel =
                (r.distance(last) - r.distance(first) - s.distance_m()).abs() / s.distance_m();
            assert!(rel < 1e-12, "{name}: {rel}");
        }
    }

    const BUILTIN_NAMES: [&str; 5] = regenblend::schedule::BUILTIN;
}
