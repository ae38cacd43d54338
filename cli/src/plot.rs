//! SVG plots for the command-line tool (plotters, SVG backend only: no font or image
//! libraries needed). Each function writes one figure.

use crate::error::CliError;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// A named series of (x, y) points.
pub struct Series<'a> {
    pub name: &'a str,
    pub points: Vec<(f64, f64)>,
    /// Draw as a line (true) or as dots (false).
    pub line: bool,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

fn bounds(series: &[Series]) -> ((f64, f64), (f64, f64)) {
    let mut xr = (f64::INFINITY, f64::NEG_INFINITY);
    let mut yr = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for &(x, y) in &s.points {
            if x.is_finite() && y.is_finite() {
                xr = (xr.0.min(x), xr.1.max(x));
                yr = (yr.0.min(y), yr.1.max(y));
            }
        }
    }
    let pad = |r: (f64, f64)| {
        if !r.0.is_finite() {
            (0.0, 1.0)
        } else if r.1 - r.0 < 1e-12 {
            (r.0 - 1.0, r.1 + 1.0)
        } else {
            let p = 0.03 * (r.1 - r.0);
            (r.0 - p, r.1 + p)
        }
    };
    (pad(xr), pad(yr))
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
type DrawError = DrawingAreaErrorKind<std::io::Error>;

/// The speed axis of a machine plot: ω in rad/s, each tick with the wheel speed it is in
/// km/h (`kmh_per_rad_s` of the car's gear and wheel).
#[derive(Debug, Clone, Copy)]
pub struct SpeedAxis {
    pub kmh_per_rad_s: f64,
}

impl SpeedAxis {
    /// The axis of a car: v = ω r_w / ξ.
    pub fn of(v: &regenblend::params::VehicleParams) -> Self {
        Self {
            kmh_per_rad_s: regenblend::params::KMH_PER_M_S * v.wheel_radius_m / v.gear_ratio,
        }
    }
}

/// A white canvas with a caption, labelled axes and a mesh over the given ranges; with
/// `speed`, the x ticks also in km/h at the wheels.
fn axes<'a, 'b>(
    root: &'a Area<'b>,
    caption: &str,
    x_label: &str,
    y_label: &str,
    (x, y): (std::ops::Range<f64>, std::ops::Range<f64>),
    speed: Option<SpeedAxis>,
) -> Result<Chart<'a, 'b>, DrawError> {
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(root)
        .caption(caption, ("sans-serif", 21))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(65)
        .build_cartesian_2d(x, y)?;
    let label = speed.map_or_else(
        || x_label.to_string(),
        |_| format!("{x_label} (km/h at the wheels)"),
    );
    let ticks = move |w: &f64| match speed {
        Some(s) => format!("{w:.0} ({:.0})", w * s.kmh_per_rad_s),
        None => format!("{w}"),
    };
    chart
        .configure_mesh()
        .x_desc(label)
        .y_desc(y_label)
        .x_label_formatter(&ticks)
        .draw()?;
    Ok(chart)
}

/// Lines and scatter series on one pair of axes.
pub fn xy_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    speed: Option<SpeedAxis>,
) -> Result<(), CliError> {
    let ((x0, x1), (y0, y1)) = bounds(series);
    let root = SVGBackend::new(path, (1000, 700)).into_drawing_area();
    let err = |source: DrawError| CliError::Plot {
        path: path.to_path_buf(),
        source,
    };
    let mut chart = axes(&root, title, x_label, y_label, (x0..x1, y0..y1), speed).map_err(err)?;
    for (k, s) in series.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let pts = s
            .points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite());
        let drawn = if s.line {
            chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))
        } else {
            chart.draw_series(pts.map(|p| Circle::new(p, 2, color.filled())))
        }
        .map_err(err)?;
        drawn
            .label(s.name)
            .legend(move |(x, y)| Rectangle::new([(x, y - 4), (x + 16, y + 4)], color.filled()));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Most cells a heat map draws across and up (each an SVG rectangle: this bounds a figure
/// to a few hundred kB).
const MAP_COLUMNS: usize = 90;
const MAP_ROWS: usize = 55;

/// Cell values binned onto a `MAP_COLUMNS` × `MAP_ROWS` grid over `(x0..x1, y0..y1)`: the mean
/// of the cells whose centre falls in each (None where none does).
fn binned(
    cells: &[(f64, f64, f64)],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> Vec<Vec<Option<f64>>> {
    let mut sum = vec![vec![(0.0, 0usize); MAP_ROWS]; MAP_COLUMNS];
    for &(x, y, v) in cells.iter().filter(|c| c.2.is_finite()) {
        let i = (((x - x0) / (x1 - x0)) * MAP_COLUMNS as f64).floor() as isize;
        let j = (((y - y0) / (y1 - y0)) * MAP_ROWS as f64).floor() as isize;
        if (0..MAP_COLUMNS as isize).contains(&i) && (0..MAP_ROWS as isize).contains(&j) {
            let c = &mut sum[i as usize][j as usize];
            *c = (c.0 + v, c.1 + 1);
        }
    }
    sum.into_iter()
        .map(|col| {
            col.into_iter()
                .map(|(s, n)| (n > 0).then(|| s / n as f64))
                .collect()
        })
        .collect()
}

/// The segments where the binned field crosses `level` (marching squares over the cell
/// centres; a cell touching a blank one is skipped).
fn contour(
    grid: &[Vec<Option<f64>>],
    level: f64,
    at: impl Fn(f64, f64) -> (f64, f64),
) -> Vec<[(f64, f64); 2]> {
    let mut out = Vec::new();
    for i in 0..grid.len().saturating_sub(1) {
        for j in 0..grid[i].len().saturating_sub(1) {
            let corners = [
                (0.0, 0.0, grid[i][j]),
                (1.0, 0.0, grid[i + 1][j]),
                (1.0, 1.0, grid[i + 1][j + 1]),
                (0.0, 1.0, grid[i][j + 1]),
            ];
            if corners.iter().any(|c| c.2.is_none()) {
                continue;
            }
            let mut crossing = Vec::new();
            for k in 0..4 {
                let (xa, ya, a) = corners[k];
                let (xb, yb, b) = corners[(k + 1) % 4];
                let (a, b) = (a.expect("checked"), b.expect("checked"));
                if (a < level) != (b < level) {
                    let f = (level - a) / (b - a);
                    crossing.push(at(
                        i as f64 + 0.5 + xa + f * (xb - xa),
                        j as f64 + 0.5 + ya + f * (yb - ya),
                    ));
                }
            }
            for pair in crossing.chunks_exact(2) {
                out.push([pair[0], pair[1]]);
            }
        }
    }
    out
}

/// A heat map of `value(x, y)` given at grid cells (blank where there is none), binned to
/// at most `MAP_COLUMNS` × `MAP_ROWS`, with a colour bar, iso-lines at `levels` (labelled)
/// and `overlay` lines (the boundaries).
#[allow(clippy::too_many_arguments)]
pub fn heat_map(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    cells: &[(f64, f64, f64)],
    levels: &[f64],
    overlay: &[Series],
    speed: Option<SpeedAxis>,
) -> Result<(), CliError> {
    let finite: Vec<f64> = cells
        .iter()
        .map(|c| c.2)
        .filter(|v| v.is_finite())
        .collect();
    let (vmin, vmax) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let ((x0, x1), (y0, y1)) = bounds(&[Series {
        name: "",
        points: cells.iter().map(|c| (c.0, c.1)).collect(),
        line: false,
    }]);
    let root = SVGBackend::new(path, (1100, 700)).into_drawing_area();
    let err = |source: DrawError| CliError::Plot {
        path: path.to_path_buf(),
        source,
    };
    root.fill(&WHITE).map_err(err)?;
    let (plot, bar) = root.split_horizontally(1000);
    let mut chart = axes(&plot, title, x_label, y_label, (x0..x1, y0..y1), speed).map_err(err)?;
    let span = (vmax - vmin).max(1e-300);
    let colour = |v: f64| HSLColor(0.66 * (1.0 - ((v - vmin) / span).clamp(0.0, 1.0)), 0.9, 0.5);
    let grid = binned(cells, (x0, x1), (y0, y1));
    let (dx, dy) = ((x1 - x0) / MAP_COLUMNS as f64, (y1 - y0) / MAP_ROWS as f64);
    let at = |i: f64, j: f64| (x0 + i * dx, y0 + j * dy);
    chart
        .draw_series(grid.iter().enumerate().flat_map(|(i, col)| {
            col.iter().enumerate().filter_map(move |(j, v)| {
                v.map(|v| {
                    let (a, b) = (at(i as f64, j as f64), at(i as f64 + 1.0, j as f64 + 1.0));
                    Rectangle::new([a, b], colour(v).filled())
                })
            })
        }))
        .map_err(err)?;
    for &level in levels {
        let segments = contour(&grid, level, at);
        let label = segments.get(segments.len() / 2).map(|s| s[0]);
        chart
            .draw_series(
                segments
                    .into_iter()
                    .map(|s| PathElement::new(s.to_vec(), BLACK.mix(0.6).stroke_width(1))),
            )
            .map_err(err)?;
        if let Some(p) = label {
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("{level}"),
                    p,
                    ("sans-serif", 13).into_font().color(&BLACK),
                )))
                .map_err(err)?;
        }
    }
    for s in overlay {
        chart
            .draw_series(LineSeries::new(
                s.points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite()),
                BLACK.stroke_width(2),
            ))
            .map_err(err)?;
    }
    // The colour bar: the value scale, low at the bottom.
    let mut scale = ChartBuilder::on(&bar)
        .margin_top(45)
        .margin_bottom(60)
        .margin_right(10)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, vmin..vmax.max(vmin + 1e-300))
        .map_err(err)?;
    scale
        .configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .disable_y_mesh()
        .y_label_formatter(&|v| format!("{v:.3}"))
        .y_label_style(("sans-serif", 14))
        .draw()
        .map_err(err)?;
    let steps = 60;
    scale
        .draw_series((0..steps).map(|k| {
            let a = vmin + span * k as f64 / steps as f64;
            let b = vmin + span * (k + 1) as f64 / steps as f64;
            Rectangle::new([(0.0, a), (1.0, b)], colour(0.5 * (a + b)).filled())
        }))
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}
