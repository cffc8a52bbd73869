//! A 3D view of both trajectories in the vortex frame, like the study's
//! Figures 4.1-4.6: the paths, their shadows on the floor, the core circle
//! on the floor and the vortex axis.

use super::plan::circle;
use super::{
    dense_path, list_path_data_and_note, plot_err, span, svg, tick, Figure, CORE_COLOUR,
    EXPERIMENT_COLOUR, FONT, GUIDE_COLOUR, LEGEND_FONT, LINE_WIDTH, MARGIN, PLOT_SIZE, POINT_SIZE,
    SHADOW_COLOUR, SIMULATION_COLOUR, START_COLOUR, TICK_FONT,
};
use crate::report::{ReportError, ReportItem};
use crate::Vec3;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

const WHAT: &str = "3D view";
/// Viewing direction: rotation about the vertical, rad.
pub const VIEW_YAW: f64 = 0.6;
/// Viewing direction: elevation, rad.
pub const VIEW_PITCH: f64 = 0.35;
/// Zoom of the projected cube (1 fills the area).
pub const VIEW_SCALE: f64 = 0.85;
/// How far beyond a floor edge an axis title sits, share of the span.
pub const AXIS_TITLE_OFFSET: f64 = 0.32;
/// Tick labels per 3D axis.
pub const TICKS_3D: usize = 5;
/// Opacity of the floor shadows.
const SHADOW_ALPHA: f64 = 0.7;

/// Our (x, y, z) to plotters' 3D (x, vertical, depth) = (y, z, x): this
/// swap keeps the picture right-handed (plotters' own axes would show the
/// vortex's anticlockwise swirl mirrored).
fn to_chart(p: Vec3) -> (f64, f64, f64) {
    (p[1], p[2], p[0])
}

fn finite3(points: impl IntoIterator<Item = Vec3>) -> Vec<(f64, f64, f64)> {
    points
        .into_iter()
        .filter(|p| p.iter().all(|v| v.is_finite()))
        .map(to_chart)
        .collect()
}

/// Height of one row of the key above the 3D chart, px.
pub const LEGEND_ROW_PX: u32 = 22;
/// Space around the key, px.
pub const LEGEND_PAD_PX: u32 = 12;
/// Width of one key column, px.
pub const LEGEND_COLUMN_PX: i32 = 290;

/// A key symbol.
enum Key {
    Line(RGBColor),
    Dot(RGBColor),
    Triangle(RGBColor),
}

/// The key above the 3D chart, two entries a row (a 3D chart's own legend
/// would sit over the cube).
fn draw_key(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    entries: &[(String, Key)],
) -> Result<(), ReportError> {
    let style = TextStyle::from((FONT, LEGEND_FONT).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (i, (label, key)) in entries.iter().enumerate() {
        let x = MARGIN as i32 + LEGEND_COLUMN_PX * (i % 2) as i32;
        let y = (LEGEND_PAD_PX / 2 + LEGEND_ROW_PX * (i / 2) as u32 + LEGEND_ROW_PX / 2) as i32;
        match key {
            Key::Line(c) => area.draw(&PathElement::new(
                vec![(x, y), (x + 22, y)],
                c.stroke_width(LINE_WIDTH),
            )),
            Key::Dot(c) => area.draw(&Circle::new((x + 11, y), POINT_SIZE, c.filled())),
            Key::Triangle(c) => area.draw(&TriangleMarker::new((x + 11, y), 6, c.filled())),
        }
        .map_err(plot_err(WHAT))?;
        area.draw(&Text::new(label.clone(), (x + 30, y), style.clone()))
            .map_err(plot_err(WHAT))?;
    }
    Ok(())
}

/// The 3D view.
pub fn figure(item: &ReportItem, slug: &str) -> Result<Figure, ReportError> {
    let sim = finite3(dense_path(item).into_iter().map(|(_, p)| p));
    let exp = item
        .experiment
        .positions_m
        .as_ref()
        .map(|p| finite3(p.iter().copied()))
        .unwrap_or_default();
    let rc = item.core_radius_m;
    let core: Vec<(f64, f64)> = if rc.is_finite() && rc > 0.0 {
        circle(rc)
    } else {
        Vec::new()
    };
    let start = to_chart(item.start.position_m().into());
    let pts = || sim.iter().chain(&exp).copied().chain([start]);
    // Equal horizontal scales: one square span for x and y.
    let x = span(pts().map(|p| p.0).chain(core.iter().map(|c| c.1)), None);
    let z = span(pts().map(|p| p.2).chain(core.iter().map(|c| c.0)), None);
    let half = (x.1 - x.0).max(z.1 - z.0) / 2.0;
    let (cx, cz) = ((x.0 + x.1) / 2.0, (z.0 + z.1) / 2.0);
    let (x, z) = ((cx - half, cx + half), (cz - half, cz + half));
    let (_, top) = span(pts().map(|p| p.1), Some(0.0));
    let y = (0.0, top);
    let mut entries = Vec::new();
    if !core.is_empty() {
        entries.push((
            format!("core radius rc = {rc:.2} m, on the floor"),
            Key::Line(CORE_COLOUR),
        ));
    }
    entries.push((
        "debristrack simulation".to_string(),
        Key::Line(SIMULATION_COLOUR),
    ));
    if !exp.is_empty() {
        entries.push(("experiment".to_string(), Key::Dot(EXPERIMENT_COLOUR)));
    }
    entries.push(("start (at rest)".to_string(), Key::Triangle(START_COLOUR)));
    let rows = entries.len().div_ceil(2) as u32;
    let svg = svg(WHAT, PLOT_SIZE, |root| {
        let (strip, body) = root.split_vertically(LEGEND_ROW_PX * rows + LEGEND_PAD_PX);
        draw_key(&strip, &entries)?;
        let mut chart = ChartBuilder::on(&body)
            .margin(MARGIN)
            .build_cartesian_3d(x.0..x.1, y.0..y.1, z.0..z.1)
            .map_err(plot_err(WHAT))?;
        chart.with_projection(|mut p| {
            p.yaw = VIEW_YAW;
            p.pitch = VIEW_PITCH;
            p.scale = VIEW_SCALE;
            p.into_matrix()
        });
        chart
            .configure_axes()
            .light_grid_style(RGBColor(230, 230, 230))
            .max_light_lines(2)
            .x_labels(TICKS_3D)
            .y_labels(TICKS_3D)
            .z_labels(TICKS_3D)
            .label_style((FONT, TICK_FONT * 0.85))
            .x_formatter(&|v| tick(*v, 1))
            .y_formatter(&|v| tick(*v, 2))
            .z_formatter(&|v| tick(*v, 1))
            .draw()
            .map_err(plot_err(WHAT))?;
        let title = TextStyle::from((FONT, LEGEND_FONT).into_font()).color(&BLACK);
        // With this view plotters puts its x ticks (our y) on the
        // front-left floor edge (depth z.1) and its depth ticks (our x) on
        // the front-right one (x.1): the titles go beyond the middle of each.
        let (mx, mz) = ((x.0 + x.1) / 2.0, (z.0 + z.1) / 2.0);
        let off = AXIS_TITLE_OFFSET * (x.1 - x.0);
        chart
            .draw_series([
                Text::new("y (m)", (mx, 0.0, z.1 + off), title.clone()),
                Text::new("x (m)", (x.1 + off, 0.0, mz), title.clone()),
                Text::new("z (m)", (x.0, y.1 * 1.08, z.1), title),
            ])
            .map_err(plot_err(WHAT))?;
        if !core.is_empty() {
            chart
                .draw_series(LineSeries::new(
                    core.iter().map(|c| (c.1, 0.0, c.0)),
                    CORE_COLOUR.stroke_width(2),
                ))
                .map_err(plot_err(WHAT))?;
        }
        chart
            .draw_series(LineSeries::new(
                vec![(0.0, 0.0, 0.0), (0.0, y.1, 0.0)],
                GUIDE_COLOUR.stroke_width(1),
            ))
            .map_err(plot_err(WHAT))?;
        let shadow =
            |p: &Vec<(f64, f64, f64)>| p.iter().map(|q| (q.0, 0.0, q.2)).collect::<Vec<_>>();
        let shadow_style = SHADOW_COLOUR.mix(SHADOW_ALPHA).stroke_width(1);
        chart
            .draw_series(LineSeries::new(shadow(&sim), shadow_style))
            .map_err(plot_err(WHAT))?;
        // Drop lines from the start and the simulation's end to the floor.
        for p in [Some(start), sim.last().copied()].into_iter().flatten() {
            chart
                .draw_series(DashedLineSeries::new(
                    [p, (p.0, 0.0, p.2)],
                    4,
                    3,
                    SHADOW_COLOUR.mix(SHADOW_ALPHA).stroke_width(1),
                ))
                .map_err(plot_err(WHAT))?;
        }
        chart
            .draw_series(LineSeries::new(
                sim.clone(),
                SIMULATION_COLOUR.stroke_width(LINE_WIDTH),
            ))
            .map_err(plot_err(WHAT))?;
        if !exp.is_empty() {
            chart
                .draw_series(LineSeries::new(shadow(&exp), shadow_style))
                .map_err(plot_err(WHAT))?;
            chart
                .draw_series(LineSeries::new(
                    exp.clone(),
                    EXPERIMENT_COLOUR.stroke_width(1),
                ))
                .map_err(plot_err(WHAT))?;
            chart
                .draw_series(
                    exp.iter()
                        .map(|p| Circle::new(*p, POINT_SIZE - 1, EXPERIMENT_COLOUR.filled())),
                )
                .map_err(plot_err(WHAT))?;
        }
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                start,
                7,
                START_COLOUR.filled(),
            )))
            .map_err(plot_err(WHAT))?;
        Ok(())
    })?;
    let (data, note) = list_path_data_and_note(slug, !exp.is_empty());
    Ok(Figure {
        id: format!("{slug}-3d"),
        title: "3D view (vortex frame)".into(),
        svg,
        caption: format!(
            "Both trajectories in the vortex frame (x, y horizontal, z up; equal horizontal scales), their shadows on the floor in grey (dashed: drop lines from the start and the simulated end), the vortex axis and the core circle on the floor.{note}"
        ),
        data,
    })
}
