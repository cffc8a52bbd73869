//! Height above the floor against time: the simulation, the experiment
//! (tracks only; a bare radial-location series has no height) and the
//! ensemble's height bands; error bars z ± sigma_z when the track has
//! sigmas ([`super::bars`]).

use super::bars::{bar_ends, bar_note, draw_vertical_bars, position_bars};
use super::radial::{band_points, draw_bands, time_span};
use super::{
    chart2d, dense_path, draw_experiment, draw_simulation, emptiest_corner, finite, legend,
    list_path_data, plot_err, span, svg, Figure, GUIDE_COLOUR, PLOT_SIZE,
};
use crate::report::csv::BAND_CSV;
use crate::report::{ReportError, ReportItem};
use plotters::prelude::*;

const WHAT: &str = "height";
/// Quantity index of the height in an ensemble summary.
const HEIGHT: usize = 2;

/// The height plot.
pub fn figure(item: &ReportItem, slug: &str) -> Result<Figure, ReportError> {
    let sim: Vec<(f64, f64)> = dense_path(item)
        .into_iter()
        .map(|(t, p)| (t, p[2]))
        .collect();
    let exp: Vec<(f64, f64)> = match &item.experiment.positions_m {
        Some(p) => finite(
            item.experiment
                .times_s
                .iter()
                .copied()
                .zip(p.iter().map(|p| p[2])),
        ),
        None => Vec::new(),
    };
    let bars = position_bars(item, 2, |t, _| t);
    let mut all: Vec<(f64, f64)> = band_points(item, HEIGHT);
    all.extend(exp.iter().chain(&sim));
    all.extend(bar_ends(&bars));
    let y = span(all.iter().map(|p| p.1), Some(0.0));
    let x = time_span(item);
    let corner = emptiest_corner(&all, x, y);
    let svg = svg(WHAT, PLOT_SIZE, |root| {
        let mut chart = chart2d(root, WHAT, x, y, "time (s)", "height z (m)")?;
        chart
            .draw_series(LineSeries::new(
                vec![(x.0, 0.0), (x.1, 0.0)],
                GUIDE_COLOUR.stroke_width(1),
            ))
            .map_err(plot_err(WHAT))?;
        draw_bands(&mut chart, item, HEIGHT, WHAT)?;
        draw_simulation(&mut chart, sim, WHAT)?;
        draw_vertical_bars(&mut chart, &bars, true, WHAT)?;
        draw_experiment(&mut chart, &exp, WHAT)?;
        legend(&mut chart, WHAT, corner)
    })?;
    let mut data = list_path_data(slug, !exp.is_empty());
    if item.band.is_some() {
        data.push(format!("{slug}/{BAND_CSV}"));
    }
    let note = if exp.is_empty() {
        " The experiment file is a radial-location series without positions, so only the simulation is drawn."
    } else {
        ""
    };
    Ok(Figure {
        id: format!("{slug}-height"),
        title: "Height against time".into(),
        svg,
        caption: format!(
            "Height of the object's centre above the floor (grey line: the floor).{note}{}",
            bar_note(!bars.is_empty())
        ),
        data,
    })
}
