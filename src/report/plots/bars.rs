//! Error bars on the experimental points: the measurement ±
//! [`AGREEMENT_SIGMAS`] standard uncertainties, the same span the
//! comparison's within-2σ test uses, so the simulation line crosses a bar
//! exactly where that row agrees. The sigmas are the experiment's own
//! (`track --pixel-sigma` propagates them to first order; see
//! [`crate::compare::experiment`]); no thesis equation. An experiment
//! without sigmas gets no bars and its plots are unchanged. Choosing which
//! coordinate a plot bars is the caller's.

use super::{plot_err, Chart2d};
use crate::compare::AGREEMENT_SIGMAS;
use crate::report::{ReportError, ReportItem};
use crate::Vec3;
use plotters::prelude::*;

/// Colour of the error bars (used by nothing else in a plot).
pub const ERROR_BAR_COLOUR: RGBColor = RGBColor(64, 64, 64);
/// Width of an error bar's end caps, px.
pub const ERROR_BAR_CAP_PX: u32 = 8;
/// Half the height of the bar drawn in the legend, px.
pub const LEGEND_BAR_HALF_PX: i32 = 7;

/// One error bar: its place on the other axis, then low end, value, high end.
pub(crate) type Bar = (f64, f64, f64, f64);

/// The legend text of the bars.
pub(crate) fn bar_label() -> String {
    format!("measurement ±{AGREEMENT_SIGMAS}σ")
}

/// The caption sentence about the bars (empty without bars).
pub(crate) fn bar_note(has_bars: bool) -> String {
    if !has_bars {
        return String::new();
    }
    format!(
        " Bars: the measurement ±{AGREEMENT_SIGMAS}σ, σ propagated from the pixel sigma by `track` (first order, measurement uncertainty only); a bar shorter than its dot is hidden by it."
    )
}

/// Bars of `value ± AGREEMENT_SIGMAS sigma` at `key` for each
/// (key, value, sigma), left out where any is not finite.
fn make_bars(points: impl IntoIterator<Item = (f64, f64, f64)>) -> Vec<Bar> {
    points
        .into_iter()
        .filter(|(k, v, s)| k.is_finite() && v.is_finite() && s.is_finite())
        .map(|(k, v, s)| {
            let h = AGREEMENT_SIGMAS * s;
            (k, v - h, v, v + h)
        })
        .collect()
}

/// Bars on the radial locations against time.
pub(crate) fn radial_bars(item: &ReportItem) -> Vec<Bar> {
    let e = &item.experiment;
    let Some(s) = &e.sigma_radial_m else {
        return Vec::new();
    };
    make_bars(
        e.times_s
            .iter()
            .zip(&e.radial_m)
            .zip(s)
            .map(|((t, r), s)| (*t, *r, *s)),
    )
}

/// Bars on coordinate `axis` (0 x, 1 y, 2 z) of the tracked positions,
/// placed at `key(time, position)`.
pub(crate) fn position_bars(
    item: &ReportItem,
    axis: usize,
    key: impl Fn(f64, Vec3) -> f64,
) -> Vec<Bar> {
    let e = &item.experiment;
    let (Some(p), Some(s)) = (&e.positions_m, &e.sigma_xyz_m) else {
        return Vec::new();
    };
    make_bars(
        e.times_s
            .iter()
            .zip(p)
            .zip(s)
            .map(|((t, p), s)| (key(*t, *p), p[axis], s[axis])),
    )
}

/// Both ends of every bar as (key, end) points, for the axis ranges.
pub(crate) fn bar_ends(bars: &[Bar]) -> Vec<(f64, f64)> {
    bars.iter().flat_map(|b| [(b.0, b.1), (b.0, b.3)]).collect()
}

/// Draw `bars` upright (value on the y axis), with the legend entry when
/// `labelled`.
pub(crate) fn draw_vertical_bars(
    chart: &mut Chart2d<'_, '_>,
    bars: &[Bar],
    labelled: bool,
    what: &str,
) -> Result<(), ReportError> {
    if bars.is_empty() {
        return Ok(());
    }
    let style = ERROR_BAR_COLOUR.stroke_width(1);
    let series = chart
        .draw_series(
            bars.iter()
                .map(|b| ErrorBar::new_vertical(b.0, b.1, b.2, b.3, style, ERROR_BAR_CAP_PX)),
        )
        .map_err(plot_err(what))?;
    if labelled {
        series.label(bar_label()).legend(move |(x, y)| {
            PathElement::new(
                vec![
                    (x + 10, y - LEGEND_BAR_HALF_PX),
                    (x + 10, y + LEGEND_BAR_HALF_PX),
                ],
                style,
            )
        });
    }
    Ok(())
}

/// Draw `bars` lying (value on the x axis, key on the y axis), unlabelled.
pub(crate) fn draw_horizontal_bars(
    chart: &mut Chart2d<'_, '_>,
    bars: &[Bar],
    what: &str,
) -> Result<(), ReportError> {
    if bars.is_empty() {
        return Ok(());
    }
    let style = ERROR_BAR_COLOUR.stroke_width(1);
    chart
        .draw_series(
            bars.iter()
                .map(|b| ErrorBar::new_horizontal(b.0, b.1, b.2, b.3, style, ERROR_BAR_CAP_PX)),
        )
        .map_err(plot_err(what))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn bars_span_the_agreement_sigmas_and_skip_unknown_sigmas() {
        let b = make_bars([(0.0, 1.0, 0.01), (0.1, 1.1, f64::NAN), (0.2, 1.2, 0.0)]);
        assert_eq!(b.len(), 2);
        assert_relative_eq!(b[0].1, 1.0 - AGREEMENT_SIGMAS * 0.01);
        assert_relative_eq!(b[0].3, 1.0 + AGREEMENT_SIGMAS * 0.01);
        assert_eq!((b[1].0, b[1].1, b[1].2, b[1].3), (0.2, 1.2, 1.2, 1.2));
        assert_eq!(bar_ends(&b)[1], (0.0, b[0].3));
        assert!(bar_note(false).is_empty());
        assert!(bar_note(true).contains("±2σ"), "{}", bar_note(true));
    }
}
