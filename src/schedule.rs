//! EPA drive schedules: reading the files in `schedules/` (and any file of the same form).
//!
//! A schedule file is CSV text: any number of `#` comment lines and blank lines, a header
//! line that names the units, then one `time, speed` sample per line:
//!
//! ```text
//! # UDDS: Urban Dynamometer Driving Schedule
//! time_s,speed_mph
//! 0,0.0
//! 1,3.0
//! ```
//!
//! Accepted headers are `time_s,speed_mph` and `time_s,speed_m_s`. Speeds in mph are
//! converted once, on reading, with the exact 1 mph = 0.44704 m/s ([`MPH`]). Time must
//! increase strictly, speeds must be finite and ≥ 0 (the seed-000 model assumes forward
//! driving, eq 10), and a schedule has at least two samples.
//!
//! The five EPA schedules the study uses are compiled into the library ([`builtin`],
//! [`BUILTIN`]) so that the library and the FMU work without the files on disk.

use crate::params::MPH;
use std::fmt;
use std::path::Path;

/// Names of the schedules compiled into the library, for [`builtin`].
pub const BUILTIN: [&str; 5] = ["udds", "ftp", "us06", "nycc", "hwfet"];

/// The text of each built-in schedule file, in the order of [`BUILTIN`].
const BUILTIN_TEXT: [&str; 5] = [
    include_str!("../schedules/udds.csv"),
    include_str!("../schedules/ftp.csv"),
    include_str!("../schedules/us06.csv"),
    include_str!("../schedules/nycc.csv"),
    include_str!("../schedules/hwfet.csv"),
];

/// A drive schedule: vehicle speed against time, as the EPA tables give it.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Short name (e.g. `udds`, or the file stem for [`load`]).
    pub name: String,
    /// Sample times, s, strictly increasing.
    pub time_s: Vec<f64>,
    /// Vehicle speed at each sample time, m/s, finite and ≥ 0.
    pub speed_m_s: Vec<f64>,
}

impl Schedule {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// True when the schedule has no samples (never the case for a parsed schedule).
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Time from the first to the last sample, s.
    pub fn duration_s(&self) -> f64 {
        match (self.time_s.first(), self.time_s.last()) {
            (Some(first), Some(last)) => last - first,
            _ => 0.0,
        }
    }

    /// Distance driven, m, by the left-rectangle rule
    /// Σ_{k=0}^{n−2} v_k (t_{k+1} − t_k): each speed is held until the next sample
    /// (zero-order hold), the same rule the co-simulation integrates with. For the 1 Hz EPA
    /// tables this is the plain sum of the speeds but the last, i.e. the "1 Hz sums" of the
    /// provenance table.
    pub fn distance_m(&self) -> f64 {
        self.time_s
            .windows(2)
            .zip(&self.speed_m_s)
            .map(|(t, v)| v * (t[1] - t[0]))
            .sum()
    }

    /// Highest speed in the schedule, m/s (0 for an empty schedule).
    pub fn max_speed_m_s(&self) -> f64 {
        self.speed_m_s.iter().copied().fold(0.0, f64::max)
    }
}

/// A schedule that could not be read: the file, the 1-based line and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduleError {
    /// The file (or name given to [`parse`]) the problem is in.
    pub file: String,
    /// 1-based line number of the offending line; `None` when the problem is the file as a
    /// whole (cannot be read, too few samples, unknown built-in name).
    pub line: Option<usize>,
    /// What is wrong, quoting the offending value.
    pub message: String,
}

impl fmt::Display for ScheduleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}", self.file, line, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl std::error::Error for ScheduleError {}

/// The speed unit named by the header.
#[derive(Debug, Clone, Copy)]
enum SpeedUnit {
    Mph,
    MetrePerSecond,
}

impl SpeedUnit {
    fn column(self) -> &'static str {
        match self {
            SpeedUnit::Mph => "speed_mph",
            SpeedUnit::MetrePerSecond => "speed_m_s",
        }
    }

    fn to_m_s(self, value: f64) -> f64 {
        match self {
            SpeedUnit::Mph => value * MPH,
            SpeedUnit::MetrePerSecond => value,
        }
    }
}

/// Parses schedule text (see the module documentation for the format). `name` becomes the
/// schedule's name and is used as the file name in errors.
pub fn parse(text: &str, name: &str) -> Result<Schedule, ScheduleError> {
    let err = |line: Option<usize>, message: String| ScheduleError {
        file: name.to_string(),
        line,
        message,
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut unit: Option<SpeedUnit> = None;
    let mut time_s = Vec::new();
    let mut speed_m_s = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let Some(unit) = unit else {
            unit = Some(match fields.as_slice() {
                ["time_s", "speed_mph"] => SpeedUnit::Mph,
                ["time_s", "speed_m_s"] => SpeedUnit::MetrePerSecond,
                _ => {
                    let what = if fields.iter().all(|f| f.parse::<f64>().is_ok()) {
                        "missing header"
                    } else {
                        "unknown header"
                    };
                    return Err(err(
                        Some(line_no),
                        format!(
                            "{what} \"{line}\": expected \"time_s,speed_mph\" or \
                             \"time_s,speed_m_s\" before the samples"
                        ),
                    ));
                }
            });
            continue;
        };
        let columns = ["time_s", unit.column()];
        if fields.len() > 2 {
            return Err(err(
                Some(line_no),
                format!(
                    "extra columns in \"{line}\": expected 2 (time_s,{}), found {}",
                    unit.column(),
                    fields.len()
                ),
            ));
        }
        let mut values = [0.0; 2];
        for (i, column) in columns.iter().enumerate() {
            let field = match fields.get(i) {
                Some(f) if !f.is_empty() => *f,
                _ => {
                    return Err(err(
                        Some(line_no),
                        format!("truncated line \"{line}\": missing the {column} value"),
                    ))
                }
            };
            let value: f64 = field.parse().map_err(|_| {
                err(
                    Some(line_no),
                    format!("{column} value \"{field}\" is not a number"),
                )
            })?;
            if !value.is_finite() {
                return Err(err(
                    Some(line_no),
                    format!("{column} value \"{field}\" is not finite"),
                ));
            }
            values[i] = value;
        }
        let [t, speed] = values;
        if let Some(&previous) = time_s.last() {
            if t <= previous {
                return Err(err(
                    Some(line_no),
                    format!("time does not increase: time_s = {t} follows time_s = {previous}"),
                ));
            }
        }
        if speed < 0.0 {
            return Err(err(
                Some(line_no),
                format!(
                    "negative speed {} = {speed} (the model drives forwards only)",
                    unit.column()
                ),
            ));
        }
        time_s.push(t);
        speed_m_s.push(unit.to_m_s(speed));
    }
    if unit.is_none() {
        return Err(err(
            None,
            "missing header: expected \"time_s,speed_mph\" or \"time_s,speed_m_s\"".to_string(),
        ));
    }
    if time_s.len() < 2 {
        return Err(err(
            None,
            format!(
                "a schedule needs at least 2 samples, found {}",
                time_s.len()
            ),
        ));
    }
    Ok(Schedule {
        name: name.to_string(),
        time_s,
        speed_m_s,
    })
}

/// Reads a schedule file. Errors name the file as given; the schedule is named after the
/// file stem (`schedules/udds.csv` → `udds`).
pub fn load(path: &Path) -> Result<Schedule, ScheduleError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ScheduleError {
        file: file.clone(),
        line: None,
        message: format!("cannot read: {e}"),
    })?;
    let mut schedule = parse(&text, &file)?;
    if let Some(stem) = path.file_stem() {
        schedule.name = stem.to_string_lossy().into_owned();
    }
    Ok(schedule)
}

/// One of the EPA schedules compiled into the library, by name (see [`BUILTIN`]; the name
/// is matched without regard to case).
pub fn builtin(name: &str) -> Result<Schedule, ScheduleError> {
    let key = name.to_ascii_lowercase();
    match BUILTIN.iter().position(|&b| b == key) {
        Some(i) => parse(BUILTIN_TEXT[i], BUILTIN[i]),
        None => Err(ScheduleError {
            file: name.to_string(),
            line: None,
            message: format!(
                "unknown built-in schedule \"{name}\": expected one of {}",
                BUILTIN.join(", ")
            ),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::MILE;

    fn parse_err(text: &str) -> ScheduleError {
        parse(text, "t.csv").expect_err("the text should be rejected")
    }

    /// The figures of /work/shared/schedules-data/PROVENANCE.md:
    /// (name, samples, duration s, distance mi, max speed mph).
    const PROVENANCE: [(&str, usize, f64, f64, f64); 5] = [
        ("udds", 1370, 1369.0, 7.450, 56.7),
        ("ftp", 1875, 1874.0, 11.041, 56.7),
        ("us06", 601, 600.0, 8.008, 80.3),
        ("nycc", 599, 598.0, 1.180, 27.7),
        ("hwfet", 766, 765.0, 10.257, 59.9),
    ];

    #[test]
    fn builtin_schedules_match_the_provenance_table() {
        for (name, samples, duration_s, distance_mi, max_mph) in PROVENANCE {
            let s = builtin(name).unwrap();
            assert_eq!(s.name, name);
            assert_eq!(s.len(), samples, "{name}");
            assert_eq!(s.duration_s(), duration_s, "{name}");
            let miles = s.distance_m() / MILE;
            // The table rounds to 0.001 mi: the sum must lie within half a unit of it.
            assert!(
                (miles - distance_mi).abs() <= 5e-4,
                "{name}: {miles} mi vs {distance_mi} mi"
            );
            let mph = s.max_speed_m_s() / MPH;
            assert!((mph - max_mph).abs() < 1e-9, "{name}: {mph} mph");
        }
    }

    #[test]
    fn builtin_names_ignore_case_and_unknown_names_are_rejected() {
        assert_eq!(builtin("UDDS").unwrap(), builtin("udds").unwrap());
        let e = builtin("wltp").unwrap_err();
        assert!(e.message.contains("\"wltp\""), "{e}");
        assert!(e.message.contains("udds, ftp, us06, nycc, hwfet"), "{e}");
    }

    #[test]
    fn ftp_is_udds_then_its_first_505_seconds_again() {
        let udds = builtin("udds").unwrap();
        let ftp = builtin("ftp").unwrap();
        let n = udds.len();
        assert_eq!(ftp.speed_m_s[..n], udds.speed_m_s[..]);
        assert_eq!(ftp.speed_m_s[n..], udds.speed_m_s[1..=505]);
    }

    /// The reproducible conversion: each committed `schedules/*.csv` is the comment block
    /// followed by the source file's lines verbatim, so the samples are bit-identical.
    #[test]
    fn committed_schedules_are_bit_identical_to_the_source_data() {
        let dir = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../shared/schedules-data"
        ));
        if !dir.is_dir() {
            println!("skipped: source data {} not present", dir.display());
            return;
        }
        for (name, text) in BUILTIN.iter().zip(BUILTIN_TEXT) {
            let path = dir.join(format!("{name}.csv"));
            let source_text = std::fs::read_to_string(&path).unwrap();
            let data_lines = |t: &str| -> Vec<String> {
                t.lines()
                    .filter(|l| !l.starts_with('#'))
                    .map(str::to_string)
                    .collect()
            };
            assert_eq!(data_lines(text), data_lines(&source_text), "{name}");
            let source = load(&path).unwrap();
            let committed = builtin(name).unwrap();
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&committed.time_s), bits(&source.time_s), "{name}");
            assert_eq!(
                bits(&committed.speed_m_s),
                bits(&source.speed_m_s),
                "{name}"
            );
            assert_eq!(source.name, *name);
        }
    }

    #[test]
    fn units_are_converted_exactly_and_distance_is_the_left_rectangle_sum() {
        let mph = parse("# c\ntime_s,speed_mph\n0,10\n2,20\n5,0\n", "a").unwrap();
        assert_eq!(mph.speed_m_s, vec![10.0 * MPH, 20.0 * MPH, 0.0]);
        let si = parse("time_s, speed_m_s\r\n0,4\r\n0.5,6\r\n2,1\r\n", "b").unwrap();
        assert_eq!(si.speed_m_s, vec![4.0, 6.0, 1.0]);
        assert_eq!(si.time_s, vec![0.0, 0.5, 2.0]);
        // Non-uniform steps: 4·0.5 + 6·1.5; the last speed is never held.
        assert_eq!(si.distance_m(), 11.0);
        assert_eq!(si.duration_s(), 2.0);
        assert_eq!(mph.distance_m(), (10.0 * 2.0 + 20.0 * 3.0) * MPH);
    }

    #[test]
    fn truncated_line_is_rejected_with_its_line_number() {
        let e = parse_err("time_s,speed_mph\n0,0\n1\n");
        assert_eq!(e.line, Some(3));
        assert!(e.message.contains("truncated line \"1\""), "{e}");
        assert!(e.message.contains("speed_mph"), "{e}");
        let e = parse_err("time_s,speed_mph\n0,0\n1,\n");
        assert!(e.message.contains("truncated"), "{e}");
        assert_eq!(e.to_string(), format!("t.csv:3: {}", e.message));
    }

    #[test]
    fn extra_columns_are_rejected() {
        let e = parse_err("time_s,speed_mph\n0,0,7\n");
        assert_eq!(e.line, Some(2));
        assert!(e.message.contains("extra columns"), "{e}");
        assert!(e.message.contains("found 3"), "{e}");
    }

    #[test]
    fn non_numeric_values_are_quoted() {
        let e = parse_err("time_s,speed_mph\n0,0\n1,fast\n");
        assert_eq!(e.line, Some(3));
        assert!(e.message.contains("\"fast\" is not a number"), "{e}");
        let e = parse_err("time_s,speed_m_s\n0x1,0\n");
        assert!(e.message.contains("time_s value \"0x1\""), "{e}");
    }

    #[test]
    fn non_finite_values_are_rejected() {
        let e = parse_err("time_s,speed_mph\n0,0\n1,inf\n");
        assert_eq!(e.line, Some(3));
        assert!(e.message.contains("\"inf\" is not finite"), "{e}");
        let e = parse_err("time_s,speed_mph\nNaN,0\n");
        assert!(
            e.message.contains("time_s value \"NaN\" is not finite"),
            "{e}"
        );
    }

    #[test]
    fn non_increasing_time_names_both_times() {
        let e = parse_err("time_s,speed_mph\n0,0\n1,2\n1,3\n");
        assert_eq!(e.line, Some(4));
        assert!(e.message.contains("time_s = 1 follows time_s = 1"), "{e}");
        let e = parse_err("time_s,speed_mph\n0,0\n2.5,2\n2,3\n");
        assert!(e.message.contains("time_s = 2 follows time_s = 2.5"), "{e}");
    }

    #[test]
    fn negative_speed_is_rejected() {
        let e = parse_err("time_s,speed_mph\n0,0\n1,-0.5\n");
        assert_eq!(e.line, Some(3));
        assert!(e.message.contains("speed_mph = -0.5"), "{e}");
    }

    #[test]
    fn missing_or_unknown_header_is_rejected() {
        let e = parse_err("# no header\n0,0\n1,1\n");
        assert_eq!(e.line, Some(2));
        assert!(e.message.starts_with("missing header"), "{e}");
        let e = parse_err("time_s,speed_kmh\n0,0\n1,1\n");
        assert!(
            e.message.contains("unknown header \"time_s,speed_kmh\""),
            "{e}"
        );
        let e = parse_err("# only comments\n\n");
        assert_eq!(e.line, None);
        assert!(e.message.contains("missing header"), "{e}");
    }

    #[test]
    fn fewer_than_two_samples_are_rejected() {
        let e = parse_err("time_s,speed_mph\n0,1\n");
        assert_eq!(e.line, None);
        assert!(e.message.contains("at least 2 samples, found 1"), "{e}");
        assert_eq!(e.to_string(), format!("t.csv: {}", e.message));
    }

    #[test]
    fn load_names_the_file_and_the_schedule_after_its_stem() {
        let path = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/schedules/nycc.csv"));
        let s = load(path).unwrap();
        assert_eq!(s, builtin("nycc").unwrap());
        let e = load(Path::new("/nonexistent/x.csv")).unwrap_err();
        assert!(
            e.to_string().starts_with("/nonexistent/x.csv: cannot read"),
            "{e}"
        );
    }
}
