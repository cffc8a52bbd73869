//! Plan view (x-y, seen from above) with equal axis scales: the simulated
//! path, the experimental path (tracks only), the start, the vortex axis
//! and the core radius as a circle; error bars x ± sigma_x and y ± sigma_y
//! when the track has sigmas ([`super::bars`]).

use super::bars::{bar_note, draw_horizontal_bars, draw_vertical_bars, position_bars, Bar};
use super::{
    chart2d, dense_path, draw_experiment, draw_simulation, emptiest_corner, finite, legend,
    list_path_data_and_note, plot_err, span, svg, Figure, CIRCLE_SEGMENTS, CORE_COLOUR,
    GUIDE_COLOUR, MARGIN, PLOT_SIZE, START_COLOUR, X_LABEL_AREA, Y_LABEL_AREA,
};
use crate::report::{ReportError, ReportItem};
use plotters::prelude::*;

const WHAT: &str = "plan view";

/// Points of the circle of radius `r` about the origin.
pub(crate) fn circle(r: f64) -> Vec<(f64, f64)> {
    (0..=CIRCLE_SEGMENTS)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / CIRCLE_SEGMENTS as f64;
            (r * a.cos(), r * a.sin())
        })
        .collect()
}

/// Widen the shorter of two ranges so one metre spans as many pixels on
/// both axes of a plotting area `w` x `h` px.
pub(crate) fn equal_aspect(
    x: (f64, f64),
    y: (f64, f64),
    w: f64,
    h: f64,
) -> ((f64, f64), (f64, f64)) {
    let (dx, dy) = (x.1 - x.0, y.1 - y.0);
    let per_px = (dx / w).max(dy / h);
    let (cx, cy) = ((x.0 + x.1) / 2.0, (y.0 + y.1) / 2.0);
    let (hx, hy) = (per_px * w / 2.0, per_px * h / 2.0);
    ((cx - hx, cx + hx), (cy - hy, cy + hy))
}

/// The plan view.
pub fn figure(item: &ReportItem, slug: &str) -> Result<Figure, ReportError> {
    let sim: Vec<(f64, f64)> = dense_path(item)
        .into_iter()
        .map(|(_, p)| (p[0], p[1]))
        .collect();
    let exp: Vec<(f64, f64)> = match &item.experiment.positions_m {
        Some(p) => finite(p.iter().map(|p| (p[0], p[1]))),
        None => Vec::new(),
    };
    let rc = if item.core_radius_m.is_finite() && item.core_radius_m > 0.0 {
        Some(item.core_radius_m)
    } else {
        None
    };
    let core = rc.map(circle).unwrap_or_default();
    // Upright bars on y at x, lying bars on x at y.
    let y_bars = position_bars(item, 1, |_, p| p[0]);
    let x_bars = position_bars(item, 0, |_, p| p[1]);
    let ends: Vec<(f64, f64)> = y_bars
        .iter()
        .flat_map(|b: &Bar| [(b.0, b.1), (b.0, b.3)])
        .chain(x_bars.iter().flat_map(|b| [(b.1, b.0), (b.3, b.0)]))
        .collect();
    let start = item.start.position_m();
    let all = || {
        exp.iter()
            .chain(&sim)
            .chain(&core)
            .chain(&ends)
            .copied()
            .chain([(0.0, 0.0), (start[0], start[1])])
    };
    let x = span(all().map(|p| p.0), None);
    let y = span(all().map(|p| p.1), None);
    let w = f64::from(PLOT_SIZE.0 - 2 * MARGIN - Y_LABEL_AREA);
    let h = f64::from(PLOT_SIZE.1 - 2 * MARGIN - X_LABEL_AREA);
    let (x, y) = equal_aspect(x, y, w, h);
    let all: Vec<(f64, f64)> = all().collect();
    let corner = emptiest_corner(&all, x, y);
    let svg = svg(WHAT, PLOT_SIZE, |root| {
        let mut chart = chart2d(root, WHAT, x, y, "x (m)", "y (m)")?;
        if let Some(rc) = rc {
            chart
                .draw_series(DashedLineSeries::new(
                    core,
                    8,
                    5,
                    CORE_COLOUR.stroke_width(2),
                ))
                .map_err(plot_err(WHAT))?
                .label(format!("core radius rc = {rc:.2} m"))
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], CORE_COLOUR.stroke_width(2))
                });
        }
        chart
            .draw_series(std::iter::once(Cross::new(
                (0.0, 0.0),
                6,
                GUIDE_COLOUR.stroke_width(2),
            )))
            .map_err(plot_err(WHAT))?
            .label("vortex axis")
            .legend(|(x, y)| Cross::new((x + 10, y), 5, GUIDE_COLOUR.stroke_width(2)));
        draw_simulation(&mut chart, sim, WHAT)?;
        draw_vertical_bars(&mut chart, &y_bars, true, WHAT)?;
        draw_horizontal_bars(&mut chart, &x_bars, WHAT)?;
        draw_experiment(&mut chart, &exp, WHAT)?;
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (start[0], start[1]),
                7,
                START_COLOUR.filled(),
            )))
            .map_err(plot_err(WHAT))?
            .label("start (at rest)")
            .legend(|(x, y)| TriangleMarker::new((x + 10, y), 6, START_COLOUR.filled()));
        legend(&mut chart, WHAT, corner)
    })?;
    let (data, note) = list_path_data_and_note(slug, !exp.is_empty());
    Ok(Figure {
        id: format!("{slug}-plan"),
        title: "Plan view (x-y, from above)".into(),
        svg,
        caption: format!(
            "Vortex frame seen from above, equal scales; the dashed circle is the core radius (radius of peak tangential wind).{note}{}",
            bar_note(!y_bars.is_empty())
        ),
        data,
    })
}
