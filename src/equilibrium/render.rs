//! The solved hanging-object rows as text: the study's Tables 3.2 and 3.3
//! layout in Markdown ([`markdown_table`]) and the rows as CSV
//! ([`csv_table`]), written by `hang` and the demo.
//!
//! No thesis equation; `% diff` is 100 (calculated - measured) / measured,
//! as in the tables.

use super::rows::Solved;
use std::fmt::Write as _;

/// The solved rows as a Markdown table in the layout of the study's
/// Tables 3.2 and 3.3, with the largest differences and the models.
pub fn markdown_table(rows: &[Solved], header: &[String]) -> String {
    let mut s = String::new();
    let cyl = rows.iter().any(|r| r.row.length_m.is_some());
    let thesis = rows.iter().any(|r| r.row.thesis_r_m.is_some());
    s.push_str("| D (mm) |");
    if cyl {
        s.push_str(" L (mm) |");
    }
    s.push_str(" m (g) | S | Vmax (m/s) | h (mm) | l (mm) | measured r (mm) | calculated r (mm) | % diff |");
    if thesis {
        s.push_str(" thesis r (mm) | thesis % diff |");
    }
    s.push('\n');
    let cols = 9 + usize::from(cyl) + if thesis { 2 } else { 0 };
    s.push_str(&"|---".repeat(cols));
    s.push_str("|\n");
    let (mut worst, mut worst_thesis): (f64, f64) = (0.0, 0.0);
    for r in rows {
        let w = &r.row;
        let pct = r.percent();
        worst = worst.max(pct.abs());
        let _ = write!(s, "| {:.1} |", w.diameter_m * 1e3);
        if cyl {
            let _ = write!(
                s,
                " {} |",
                w.length_m.map_or("-".into(), |l| format!("{:.1}", l * 1e3))
            );
        }
        let [m, sw, vm, h, l, mr, cr] = r.shown_values();
        let _ = write!(
            s,
            " {m:.2} | {sw} | {vm:.2} | {h:.0} | {l:.0} | {mr:.0} | {cr:.0} | {pct:+.2} |"
        );
        if thesis {
            match w.thesis_r_m.zip(r.thesis_percent()) {
                Some((t, tp)) => {
                    worst_thesis = worst_thesis.max(tp.abs());
                    let _ = write!(s, " {:.0} | {:+.2} |", t * 1e3, tp);
                }
                None => s.push_str(" - | - |"),
            }
        }
        s.push('\n');
    }
    let _ = writeln!(
        s,
        "\nLargest |% diff|: ours {worst:.2} %{}.",
        if thesis {
            format!(", the study's {worst_thesis:.2} % (recomputed from its printed r)")
        } else {
            String::new()
        }
    );
    s.push_str("% diff = 100 (calculated - measured) / measured; measured r = sqrt(l^2 - h^2) unless the table gives it.\n\nModels:\n");
    for l in header {
        let _ = writeln!(s, "- {l}");
    }
    s
}

/// The solved rows as CSV, one row per case (lengths mm, masses g).
pub fn csv_table(rows: &[Solved]) -> String {
    let mut s = String::from("line,diameter_mm,length_mm,mass_g,swirl_ratio,v_theta_max_mps,h_mm,string_length_mm,measured_r_mm,calculated_r_mm,percent_difference,thesis_calculated_r_mm,thesis_percent_difference,vortex\n");
    for r in rows {
        let w = &r.row;
        let pct = r.percent();
        let (tr, tp) = match w.thesis_r_m.zip(r.thesis_percent()) {
            Some((t, p)) => (format!("{:.1}", t * 1e3), format!("{p:.3}")),
            None => (String::new(), String::new()),
        };
        let [mass, swirl, vmax, drop, string, measured, calculated] = r.shown_values();
        let _ = writeln!(
            s,
            "{},{:.2},{},{:.3},{},{},{:.1},{:.1},{:.1},{:.2},{:.3},{},{},{}",
            w.line,
            w.diameter_m * 1e3,
            w.length_m
                .map_or(String::new(), |l| format!("{:.2}", l * 1e3)),
            mass,
            swirl,
            vmax,
            drop,
            string,
            measured,
            calculated,
            pct,
            tr,
            tp,
            r.vortex
        );
    }
    s
}
