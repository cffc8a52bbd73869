//! The grid calibration summary as text: per camera the dots, cells and
//! spacing, the local leave-one-out and global residuals, and the fitted
//! lens model, as Markdown with its notes ([`calibration_markdown`]) or CSV
//! ([`calibration_csv`]), written by `calibrate`.
//!
//! No thesis equation; the figures are [`super::CalibrationReport`]'s.

use super::{CalibrationReport, LensFit, LENS_TRUST_FLOOR_MM, UNTRUSTED_LENS_RATIO};
use std::fmt::Write as _;
use std::path::PathBuf;

/// One camera's grid and its calibration figures.
#[derive(Debug, Clone)]
pub struct CameraReport {
    /// The camera, from 1.
    pub camera: usize,
    /// Its grid-dot file.
    pub path: PathBuf,
    /// The figures.
    pub report: CalibrationReport,
    /// Whether its lens model is trusted outside the grid.
    pub lens_trusted: bool,
    /// The resected centre's distance from the rig file's and the limit it
    /// is held to, mm (`track::rig_check`); `None` when not checked or the
    /// check cannot tell.
    pub resection_mm: Option<[f64; 2]>,
}

/// The CSV header of the calibration summary.
pub const CSV_HEADER: &str = "camera,file,dots,cells,skipped_cells,spacing_m,loo_dots,local_loo_rms_mm,local_loo_max_mm,global_rms_mm,global_max_mm,f_px,cx_px,cy_px,k1,k2,p1,p2,lens_rms_px,lens_dot_rms_mm,lens_trusted,resection_mm,resection_limit_mm";

/// The lens columns of the CSV (empty without a lens model).
fn lens_csv(l: Option<&LensFit>, trusted: bool) -> String {
    match l {
        Some(l) => {
            let m = &l.model;
            format!(
                "{:.3},{:.3},{:.3},{:.6},{:.6},{:.6},{:.6},{:.4},{:.4},{}",
                m.f_px, m.cx_px, m.cy_px, m.k1, m.k2, m.p1, m.p2, l.rms_px, l.dot_rms_mm, trusted
            )
        }
        None => ",,,,,,,,,".to_string(),
    }
}

/// The lens-model table.
fn lens_table(rows: &[CameraReport]) -> String {
    let mut s = String::from(
        "| camera | f (px) | cx (px) | cy (px) | k1 | k2 | p1 | p2 | reprojection RMS (px) | lens at dots RMS (mm) | local LOO RMS (mm) | trusted |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for c in rows {
        let (i, r, t) = (c.camera, &c.report, c.lens_trusted);
        match &r.lens {
            Ok(l) => {
                let m = &l.model;
                let _ = writeln!(
                    s,
                    "| {i} | {:.2} | {:.2} | {:.2} | {:.5} | {:.5} | {:.5} | {:.5} | {:.4} | {:.4} | {:.3} | {} |",
                    m.f_px, m.cx_px, m.cy_px, m.k1, m.k2, m.p1, m.p2, l.rms_px, l.dot_rms_mm, r.loo_rms_mm,
                    if t { "yes" } else { "no" }
                );
            }
            Err(e) => {
                let _ = writeln!(
                    s,
                    "| {i} | {e} | | | | | | | | | {:.3} | no |",
                    r.loo_rms_mm
                );
            }
        }
    }
    s
}

fn md_table(rows: &[CameraReport]) -> String {
    let mut s = String::from(
        "| camera | file | dots | cells | spacing (m) | local LOO RMS (mm) | local LOO max (mm) | global RMS (mm) | global max (mm) |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for c in rows {
        let (i, p, r) = (c.camera, &c.path, &c.report);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.4} | {:.3} | {:.3} | {:.3} | {:.3} |",
            i,
            p.display(),
            r.dot_count,
            r.cell_count,
            r.spacing_m,
            r.loo_rms_mm,
            r.loo_max_mm,
            r.global_rms_mm,
            r.global_max_mm
        );
    }
    s
}

/// The CSV summary: a header and one row per camera.
pub fn calibration_csv(rows: &[CameraReport]) -> String {
    let mut s = format!("{CSV_HEADER}\n");
    for c in rows {
        let r = &c.report;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{:.6},{},{:.4},{:.4},{:.4},{:.4},{},{}",
            c.camera,
            c.path.display(),
            r.dot_count,
            r.cell_count,
            r.skipped_cells,
            r.spacing_m,
            r.loo_count,
            r.loo_rms_mm,
            r.loo_max_mm,
            r.global_rms_mm,
            r.global_max_mm,
            lens_csv(r.lens.as_ref().ok(), c.lens_trusted),
            c.resection_mm
                .map_or(",".to_string(), |[d, l]| format!("{d:.2},{l:.2}"))
        );
    }
    s
}

/// The Markdown summary: the residual and lens tables with what they mean,
/// the cameras' caveats, and `rig_line` (the rig given, described) when
/// there is one.
pub fn calibration_markdown(rows: &[CameraReport], rig_line: Option<&str>) -> String {
    let mut s = md_table(rows);
    s.push('\n');
    s.push_str("Local LOO: each dot predicted by a homography of its 8 neighbours without it (twice the cell size, so an upper bound on the local map's error).\n");
    s.push_str("Global: one normalised-DLT homography fitted to all dots; its excess over the local figure is lens distortion.\n\n");
    s.push_str(&lens_table(rows));
    s.push('\n');
    let _ = writeln!(
        s,
        "Lens model: pinhole at the rig's camera centre{} with radial (k1, k2) and tangential (p1, p2) distortion, fitted to the dots; it maps pixels outside the grid cells. It is not trusted when its residual at the dots exceeds {} times the local LOO figure (and {} mm).",
        if rig_line.is_some() { "" } else { " (the study's rig: no --rig given)" },
        UNTRUSTED_LENS_RATIO,
        LENS_TRUST_FLOOR_MM
    );
    for c in rows {
        let (i, r) = (c.camera, &c.report);
        if r.skipped_cells > 0 {
            let _ = writeln!(s, "camera {i}: {} folded or non-convex cells skipped (their pixels use the global map and are flagged outside_grid)", r.skipped_cells);
        }
        if r.loo_count < r.dot_count {
            let _ = writeln!(
                s,
                "camera {i}: {} of {} dots had enough neighbours for the leave-one-out figure",
                r.loo_count, r.dot_count
            );
        }
    }
    if let Some(line) = rig_line {
        let _ = writeln!(s, "rig: {line}");
    }
    s
}
