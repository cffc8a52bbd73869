//! Radial location (distance from the vortex origin) against time: the
//! experimental points, the simulation line, the study's numerical column
//! and the ensemble's 5-95 % and 25-75 % bands with its median; error bars
//! on the experimental points when the experiment has sigmas ([`super::bars`]).

use super::bars::{bar_ends, bar_note, draw_vertical_bars, radial_bars};
use super::{
    band_polygon, chart2d, dense_path, draw_experiment, draw_simulation, emptiest_corner, finite,
    legend, plot_err, span, svg, Chart2d, Figure, BAND_INNER_ALPHA, BAND_OUTER_ALPHA, PLOT_SIZE,
    POINT_SIZE, PREDICTIVE_COLOUR, SIMULATION_COLOUR, THESIS_COLOUR,
};
use crate::report::csv::{band_times, BAND_CSV, COMPARISON_CSV, EXPERIMENT_CSV, SIMULATION_CSV};
use crate::report::{ReportError, ReportItem};
use plotters::prelude::*;

const WHAT: &str = "radial location";

/// Quantity index of the radial location in an ensemble summary.
pub(crate) const RADIAL: usize = 0;

/// Draw the ensemble bands of quantity `q` (outer, inner, median) on `chart`.
pub(crate) fn draw_bands(
    chart: &mut Chart2d<'_, '_>,
    item: &ReportItem,
    q: usize,
    what: &str,
) -> Result<(), ReportError> {
    let Some(b) = &item.band else { return Ok(()) };
    let times = band_times(item);
    let level = |j: usize| -> Vec<f64> { b.quantiles.iter().map(|k| k[q][j]).collect() };
    let (p05, p25, p50, p75, p95) = (level(0), level(1), level(2), level(3), level(4));
    let outer = SIMULATION_COLOUR.mix(BAND_OUTER_ALPHA);
    let inner = SIMULATION_COLOUR.mix(BAND_INNER_ALPHA);
    chart
        .draw_series(std::iter::once(Polygon::new(
            band_polygon(&times, &p05, &p95),
            outer.filled(),
        )))
        .map_err(plot_err(what))?
        .label(format!("ensemble 5-95 % ({} members)", b.members))
        .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], outer.filled()));
    chart
        .draw_series(std::iter::once(Polygon::new(
            band_polygon(&times, &p25, &p75),
            inner.filled(),
        )))
        .map_err(plot_err(what))?
        .label("ensemble 25-75 %")
        .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], inner.filled()));
    let median = finite(times.iter().copied().zip(p50));
    chart
        .draw_series(DashedLineSeries::new(
            median,
            6,
            4,
            SIMULATION_COLOUR.stroke_width(1),
        ))
        .map_err(plot_err(what))?
        .label("ensemble median")
        .legend(|(x, y)| {
            PathElement::new(vec![(x, y), (x + 20, y)], SIMULATION_COLOUR.stroke_width(1))
        });
    Ok(())
}

/// Draw the posterior predictive 5-95 % band of the radial location.
fn draw_predictive(chart: &mut Chart2d<'_, '_>, item: &ReportItem) -> Result<(), ReportError> {
    let Some(p) = &item.predictive else {
        return Ok(());
    };
    let t0 = item.experiment.times_s.first().copied().unwrap_or(0.0);
    let times: Vec<f64> = p.summary.times.iter().map(|t| t + t0).collect();
    let level =
        |j: usize| -> Vec<f64> { p.summary.quantiles.iter().map(|k| k[RADIAL][j]).collect() };
    let fill = PREDICTIVE_COLOUR.mix(BAND_OUTER_ALPHA);
    chart
        .draw_series(std::iter::once(Polygon::new(
            band_polygon(&times, &level(0), &level(4)),
            fill.filled(),
        )))
        .map_err(plot_err(WHAT))?
        .label(PREDICTIVE_LEGEND)
        .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], fill.filled()));
    Ok(())
}

/// The legend of the posterior predictive band.
pub const PREDICTIVE_LEGEND: &str = "posterior predictive 5-95 %";

/// The predictive band's points (for the plot's range).
fn predictive_points(item: &ReportItem) -> Vec<(f64, f64)> {
    let Some(p) = &item.predictive else {
        return Vec::new();
    };
    let t0 = item.experiment.times_s.first().copied().unwrap_or(0.0);
    finite(
        p.summary
            .times
            .iter()
            .zip(&p.summary.quantiles)
            .flat_map(|(t, q)| [(t + t0, q[RADIAL][0]), (t + t0, q[RADIAL][4])]),
    )
}

/// Every band level of quantity `q` as (time, value) points.
pub(crate) fn band_points(item: &ReportItem, q: usize) -> Vec<(f64, f64)> {
    let Some(b) = &item.band else {
        return Vec::new();
    };
    let times = band_times(item);
    finite(
        times
            .iter()
            .zip(&b.quantiles)
            .flat_map(|(t, levels)| levels[q].iter().map(move |v| (*t, *v))),
    )
}

/// The time axis range: experiment and simulation.
pub(crate) fn time_span(item: &ReportItem) -> (f64, f64) {
    let e = &item.experiment.times_s;
    let s = &item.simulated.times_s;
    let (lo, hi) = span(e.iter().chain(s.iter()).copied(), None);
    (lo.max(e.first().copied().unwrap_or(0.0).min(0.0)), hi)
}

/// The caption's sentence on the posterior predictive band.
fn predictive_note(item: &ReportItem) -> String {
    item.predictive.as_ref().map_or(String::new(), |p| {
        format!(
            " Shaded ({PREDICTIVE_LEGEND}): flights through {} draws of the vortex's [posterior]{}.",
            p.draws,
            if p.converged { "" } else { " (NOT converged)" }
        )
    })
}

/// The radial-location plot.
pub fn figure(item: &ReportItem, slug: &str) -> Result<Figure, ReportError> {
    let exp = finite(
        item.experiment
            .times_s
            .iter()
            .copied()
            .zip(item.experiment.radial_m.iter().copied()),
    );
    let sim: Vec<(f64, f64)> = dense_path(item)
        .into_iter()
        .map(|(t, p)| (t, p.norm()))
        .collect();
    let thesis: Vec<(f64, f64)> = match &item.experiment.thesis_m {
        Some(v) => finite(
            item.experiment
                .times_s
                .iter()
                .copied()
                .zip(v.iter().copied()),
        ),
        None => Vec::new(),
    };
    let bars = radial_bars(item);
    let mut all: Vec<(f64, f64)> = band_points(item, RADIAL);
    all.extend(exp.iter().chain(&sim).chain(&thesis));
    all.extend(bar_ends(&bars));
    all.extend(predictive_points(item));
    let y = span(all.iter().map(|p| p.1), Some(0.0));
    let x = time_span(item);
    let corner = emptiest_corner(&all, x, y);
    let svg = svg(WHAT, PLOT_SIZE, |root| {
        let mut chart = chart2d(root, WHAT, x, y, "time (s)", "radial location (m)")?;
        draw_predictive(&mut chart, item)?;
        draw_bands(&mut chart, item, RADIAL, WHAT)?;
        draw_simulation(&mut chart, sim, WHAT)?;
        if !thesis.is_empty() {
            chart
                .draw_series(
                    thesis
                        .iter()
                        .map(|p| Cross::new(*p, POINT_SIZE + 1, THESIS_COLOUR.stroke_width(2))),
                )
                .map_err(plot_err(WHAT))?
                .label("study's numerical")
                .legend(|(x, y)| {
                    Cross::new((x + 10, y), POINT_SIZE + 1, THESIS_COLOUR.stroke_width(2))
                });
        }
        draw_vertical_bars(&mut chart, &bars, true, WHAT)?;
        draw_experiment(&mut chart, &exp, WHAT)?;
        legend(&mut chart, WHAT, corner)
    })?;
    let mut data = vec![
        format!("{slug}/{COMPARISON_CSV}"),
        format!("{slug}/{EXPERIMENT_CSV}"),
        format!("{slug}/{SIMULATION_CSV}"),
    ];
    if item.band.is_some() {
        data.push(format!("{slug}/{BAND_CSV}"));
    }
    Ok(Figure {
        id: format!("{slug}-radial"),
        title: "Radial location against time".into(),
        svg,
        caption: format!("Distance from the vortex origin on the floor, sqrt(r² + z²), the quantity of the study's Tables 4.1-4.6. Points: experiment; line: simulation (interpolated between integrator steps); shaded: the turbulent ensemble's 5-95 % (light) and 25-75 % (dark) bands.{}{}", predictive_note(item), bar_note(!bars.is_empty())),
        data,
    })
}
