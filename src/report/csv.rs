//! The CSVs behind every table and plot of a report. Headers carry units as
//! suffixes; empty cells mean "not available".

use super::ReportItem;
use std::fmt::Write as _;

/// The comparison table.
pub const COMPARISON_CSV: &str = "comparison.csv";
/// The simulated path.
pub const SIMULATION_CSV: &str = "simulation.csv";
/// The experimental points.
pub const EXPERIMENT_CSV: &str = "experiment.csv";
/// The ensemble bands.
pub const BAND_CSV: &str = "band.csv";

/// A value with `digits` decimals, or an empty cell.
fn cell(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(v) if v.is_finite() => format!("{v:.digits$}"),
        _ => String::new(),
    }
}

/// The item's CSVs as (file name, contents).
pub fn item_csvs(item: &ReportItem) -> Vec<(&'static str, String)> {
    let mut out = vec![
        (COMPARISON_CSV, crate::compare::format::csv(item)),
        (SIMULATION_CSV, simulation_csv(item)),
        (EXPERIMENT_CSV, experiment_csv(item)),
    ];
    if let Some(b) = band_csv(item) {
        out.push((BAND_CSV, b));
    }
    out
}

fn simulation_csv(item: &ReportItem) -> String {
    let s = &item.simulated;
    let mut t = String::from(
        "time_s,x_m,y_m,z_m,radius_m,radial_location_m,vx_mps,vy_mps,vz_mps,speed_mps\n",
    );
    for (k, (time, p)) in s.times_s.iter().zip(&s.positions_m).enumerate() {
        let p = *p;
        let v = s
            .velocities_mps
            .get(k)
            .copied()
            .unwrap_or(crate::Vec3::repeat(f64::NAN));
        let _ = writeln!(
            t,
            "{time:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{},{},{},{}",
            p[0],
            p[1],
            p[2],
            p[0].hypot(p[1]),
            p.norm(),
            cell(Some(v[0]), 5),
            cell(Some(v[1]), 5),
            cell(Some(v[2]), 5),
            cell(Some(v.norm()), 5),
        );
    }
    t
}

/// The experiment's points; the sigma columns (standard uncertainties, m)
/// follow only when the experiment has them.
fn experiment_csv(item: &ReportItem) -> String {
    let e = &item.experiment;
    let mut t = String::from(
        "time_s,radial_location_m,x_m,y_m,z_m,radius_m,thesis_numerical_radial_location_m",
    );
    if e.sigma_radial_m.is_some() {
        t.push_str(",sigma_radial_location_m");
    }
    if e.sigma_xyz_m.is_some() {
        t.push_str(",sigma_x_m,sigma_y_m,sigma_z_m");
    }
    t.push('\n');
    for (k, (time, radial)) in e.times_s.iter().zip(&e.radial_m).enumerate() {
        let p = e.positions_m.as_ref().and_then(|p| p.get(k).copied());
        let th = e.thesis_m.as_ref().and_then(|v| v.get(k).copied());
        let _ = write!(
            t,
            "{time:.6},{},{},{},{},{},{}",
            cell(Some(*radial), 6),
            cell(p.map(|p| p[0]), 6),
            cell(p.map(|p| p[1]), 6),
            cell(p.map(|p| p[2]), 6),
            cell(p.map(|p| p[0].hypot(p[1])), 6),
            cell(th, 6),
        );
        if let Some(s) = &e.sigma_radial_m {
            let _ = write!(t, ",{}", cell(s.get(k).copied(), 7));
        }
        if let Some(s) = &e.sigma_xyz_m {
            let s = s.get(k).copied();
            for axis in 0..3 {
                let _ = write!(t, ",{}", cell(s.map(|s| s[axis]), 7));
            }
        }
        t.push('\n');
    }
    t
}

/// The experiment's first time, where its ensemble's clock starts.
fn band_t0(item: &ReportItem) -> f64 {
    item.experiment.times_s.first().copied().unwrap_or(0.0)
}

/// Band times on the experiment's clock (the ensemble runs from zero).
pub fn band_times(item: &ReportItem) -> Vec<f64> {
    let t0 = band_t0(item);
    item.band
        .as_ref()
        .map(|b| b.times.iter().map(|t| t + t0).collect())
        .unwrap_or_default()
}

fn band_csv(item: &ReportItem) -> Option<String> {
    Some(crate::sim::band_csv::band_csv(
        item.band.as_ref()?,
        band_t0(item),
        crate::sim::band_csv::BandRows::All,
    ))
}

/// One row per experiment: the results table across a batch.
pub fn summary_csv(items: &[ReportItem]) -> String {
    super::summary::summary_csv(&super::summary::summary_rows(items))
}
