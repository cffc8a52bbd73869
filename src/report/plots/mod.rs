//! The report's plots, drawn with plotters into SVG strings.
//!
//! Text goes out as SVG `<text>` elements that the browser lays out with
//! its own fonts (plotters without its `ttf`/`ab_glyph` features only
//! estimates text extents), so no font file is read here. Plot titles and
//! captions are HTML around the SVG, not part of it.

mod bars;
mod height;
mod plan;
mod radial;
mod view3d;

use super::csv::{EXPERIMENT_CSV, SIMULATION_CSV};
use super::{ReportError, ReportItem};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Pixel size of every plot (width, height); the page scales them down on
/// narrow screens.
pub const PLOT_SIZE: (u32, u32) = (600, 440);
/// Blank margin around a chart, px.
pub const MARGIN: u32 = 12;
/// Height of the x-axis label area, px.
pub const X_LABEL_AREA: u32 = 46;
/// Width of the y-axis label area, px.
pub const Y_LABEL_AREA: u32 = 66;
/// Font family of all plot text (resolved by the browser).
pub const FONT: &str = "sans-serif";
/// Tick-label font size (plotters units; the SVG gets this / 1.24 px).
pub const TICK_FONT: f64 = 16.0;
/// Axis-title font size.
pub const AXIS_FONT: f64 = 18.0;
/// Legend font size.
pub const LEGEND_FONT: f64 = 16.0;
/// Experimental points.
pub const EXPERIMENT_COLOUR: RGBColor = RGBColor(0, 0, 0);
/// The simulation line.
pub const SIMULATION_COLOUR: RGBColor = RGBColor(31, 119, 180);
/// The study's numerical column.
pub const THESIS_COLOUR: RGBColor = RGBColor(230, 120, 0);
/// The vortex core circle.
pub const CORE_COLOUR: RGBColor = RGBColor(200, 30, 30);
/// The start marker.
pub const START_COLOUR: RGBColor = RGBColor(44, 160, 44);
/// The floor line and the vortex axis.
pub const GUIDE_COLOUR: RGBColor = RGBColor(150, 150, 150);
/// Floor shadows and drop lines of the 3D view.
pub const SHADOW_COLOUR: RGBColor = RGBColor(90, 90, 90);
/// The posterior predictive band.
pub const PREDICTIVE_COLOUR: RGBColor = RGBColor(148, 103, 189);
/// Opacity of the 5-95 % band.
pub const BAND_OUTER_ALPHA: f64 = 0.18;
/// Opacity of the 25-75 % band (drawn over the outer band).
pub const BAND_INNER_ALPHA: f64 = 0.35;
/// Radius of an experimental point marker, px.
pub const POINT_SIZE: u32 = 4;
/// Width of trajectory lines, px.
pub const LINE_WIDTH: u32 = 2;
/// Share of a data range added on each side.
pub const RANGE_PAD: f64 = 0.06;
/// Segments of a drawn circle.
pub const CIRCLE_SEGMENTS: usize = 180;
/// Points of a drawn simulated path (the integrator's steps joined by the
/// same cubic Hermite interpolation the comparison uses).
pub const PATH_SAMPLES: usize = 400;

/// One rendered plot.
#[derive(Debug, Clone)]
pub struct Figure {
    /// HTML id (unique in the page).
    pub id: String,
    /// Title shown above the plot.
    pub title: String,
    /// The SVG document.
    pub svg: String,
    /// Caption: what is drawn.
    pub caption: String,
    /// The CSVs (relative to the report folder) behind the plot.
    pub data: Vec<String>,
}

/// All four plots of one item.
pub fn render_all(item: &ReportItem, slug: &str) -> Result<Vec<Figure>, ReportError> {
    Ok(vec![
        radial::figure(item, slug)?,
        height::figure(item, slug)?,
        plan::figure(item, slug)?,
        view3d::figure(item, slug)?,
    ])
}

/// Data files behind a path figure: the simulation's, and the experiment's
/// when it has positions.
pub(crate) fn list_path_data(slug: &str, has_experiment: bool) -> Vec<String> {
    let mut data = vec![format!("{slug}/{SIMULATION_CSV}")];
    if has_experiment {
        data.push(format!("{slug}/{EXPERIMENT_CSV}"));
    }
    data
}

/// Caption note of the plan and 3D views when the experiment has no positions.
pub(crate) const NO_POSITIONS_NOTE: &str =
    " The experiment file has no positions (a radial-location series), so only the simulated path is drawn.";

/// [`list_path_data`] and the caption note of the plan and 3D views
/// ([`NO_POSITIONS_NOTE`] when the experiment has no positions).
pub(crate) fn list_path_data_and_note(
    slug: &str,
    has_experiment: bool,
) -> (Vec<String>, &'static str) {
    let note = if has_experiment {
        ""
    } else {
        NO_POSITIONS_NOTE
    };
    (list_path_data(slug, has_experiment), note)
}

/// The plotting error for `what`.
pub(crate) fn plot_err<E: std::fmt::Display>(what: &str) -> impl FnOnce(E) -> ReportError + '_ {
    move |e| ReportError::Plot {
        what: what.to_string(),
        message: e.to_string(),
    }
}

/// Finite bounds of `values` padded by [`RANGE_PAD`], never empty; `floor`
/// forces the lower bound to at most that value.
pub(crate) fn span(values: impl IntoIterator<Item = f64>, floor: Option<f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    if hi - lo < 1e-9 {
        (lo, hi) = (lo - 0.5, hi + 0.5);
    }
    let pad = (hi - lo) * RANGE_PAD;
    let (mut lo, hi) = (lo - pad, hi + pad);
    if let Some(f) = floor {
        lo = lo.min(f);
    }
    (lo, hi)
}

/// The simulated path as drawn: [`PATH_SAMPLES`] times from its start to
/// its end, positions by Hermite interpolation, non-finite points left out.
pub(crate) fn dense_path(item: &ReportItem) -> Vec<(f64, crate::Vec3)> {
    let s = &item.simulated;
    let (Some(&t0), Some(&t1)) = (s.times_s.first(), s.times_s.last()) else {
        return Vec::new();
    };
    let n = PATH_SAMPLES.max(2);
    (0..n)
        .filter_map(|k| {
            let t = if k + 1 == n {
                t1
            } else {
                t0 + (t1 - t0) * k as f64 / (n - 1) as f64
            };
            s.position_at(t).map(|p| (t, p))
        })
        .filter(|(t, p)| t.is_finite() && p.iter().all(|v| v.is_finite()))
        .collect()
}

/// A tick label with `digits` decimals, never "-0.00".
pub(crate) fn tick(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// Only the finite points.
pub(crate) fn finite(points: impl IntoIterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    points
        .into_iter()
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect()
}

/// A band polygon: `upper` forward, `lower` backward.
pub(crate) fn band_polygon(times: &[f64], lower: &[f64], upper: &[f64]) -> Vec<(f64, f64)> {
    let n = times.len().min(lower.len()).min(upper.len());
    let mut pts = finite((0..n).map(|k| (times[k], upper[k])));
    pts.extend(finite((0..n).rev().map(|k| (times[k], lower[k]))));
    pts
}

/// A 2D chart type used by the time and plan plots.
pub(crate) type Chart2d<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A 2D chart on `root` with a light mesh and axis titles.
pub(crate) fn chart2d<'a, 'b>(
    root: &'a DrawingArea<SVGBackend<'b>, Shift>,
    what: &str,
    x: (f64, f64),
    y: (f64, f64),
    x_desc: &str,
    y_desc: &str,
) -> Result<Chart2d<'a, 'b>, ReportError> {
    let mut chart = ChartBuilder::on(root)
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(plot_err(what))?;
    chart
        .configure_mesh()
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT, TICK_FONT))
        .axis_desc_style((FONT, AXIS_FONT))
        .x_label_formatter(&|v| tick(*v, 2))
        .y_label_formatter(&|v| tick(*v, 2))
        .draw()
        .map_err(plot_err(what))?;
    Ok(chart)
}

/// Share of the plot width a legend box is taken to cover.
pub const LEGEND_BOX_W: f64 = 0.45;
/// Share of the plot height a legend box is taken to cover.
pub const LEGEND_BOX_H: f64 = 0.42;

/// The corner of the plot `x` x `y` with the fewest of `points` under a
/// legend box (ties: upper right, upper left, lower right, lower left).
pub(crate) fn emptiest_corner(
    points: &[(f64, f64)],
    x: (f64, f64),
    y: (f64, f64),
) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let (w, h) = (x.1 - x.0, y.1 - y.0);
    let count = |right: bool, upper: bool| {
        points
            .iter()
            .filter(|(px, py)| {
                let fx = (px - x.0) / w;
                let fy = (py - y.0) / h;
                let in_x = if right {
                    fx >= 1.0 - LEGEND_BOX_W
                } else {
                    fx <= LEGEND_BOX_W
                };
                let in_y = if upper {
                    fy >= 1.0 - LEGEND_BOX_H
                } else {
                    fy <= LEGEND_BOX_H
                };
                in_x && in_y
            })
            .count()
    };
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (pos, right, upper) in corners {
        let n = count(right, upper);
        if n < best.0 {
            best = (n, pos);
        }
    }
    best.1
}

/// Draw the legend of `chart` at `pos`.
pub(crate) fn legend<'a, 'b: 'a>(
    chart: &mut Chart2d<'a, 'b>,
    what: &str,
    pos: SeriesLabelPosition,
) -> Result<(), ReportError> {
    chart
        .configure_series_labels()
        .position(pos)
        .label_font((FONT, LEGEND_FONT))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .draw()
        .map_err(plot_err(what))
}

/// Render into an SVG string with `draw` given the root area.
pub(crate) fn svg<F>(what: &str, size: (u32, u32), draw: F) -> Result<String, ReportError>
where
    F: FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), ReportError>,
{
    let mut s = String::new();
    {
        let root = SVGBackend::with_string(&mut s, size).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err(what))?;
        draw(&root)?;
        root.present().map_err(plot_err(what))?;
    }
    Ok(s)
}

/// The simulated path as a labelled line.
pub(crate) fn draw_simulation<'a, 'b: 'a>(
    chart: &mut Chart2d<'a, 'b>,
    points: Vec<(f64, f64)>,
    what: &str,
) -> Result<(), ReportError> {
    chart
        .draw_series(LineSeries::new(
            points,
            SIMULATION_COLOUR.stroke_width(LINE_WIDTH),
        ))
        .map_err(plot_err(what))?
        .label("debristrack simulation")
        .legend(|(x, y)| {
            PathElement::new(
                vec![(x, y), (x + 20, y)],
                SIMULATION_COLOUR.stroke_width(LINE_WIDTH),
            )
        });
    Ok(())
}

/// The experimental points as labelled dots (nothing when there are none).
pub(crate) fn draw_experiment<'a, 'b: 'a>(
    chart: &mut Chart2d<'a, 'b>,
    points: &[(f64, f64)],
    what: &str,
) -> Result<(), ReportError> {
    if points.is_empty() {
        return Ok(());
    }
    chart
        .draw_series(
            points
                .iter()
                .map(|p| Circle::new(*p, POINT_SIZE, EXPERIMENT_COLOUR.filled())),
        )
        .map_err(plot_err(what))?
        .label("experiment")
        .legend(|(x, y)| Circle::new((x + 10, y), POINT_SIZE, EXPERIMENT_COLOUR.filled()));
    Ok(())
}
