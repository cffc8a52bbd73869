//! The report as Markdown: the summary table across experiments, then each
//! experiment's comparison table as `compare --format md` prints it.

use super::csv::{BAND_CSV, COMPARISON_CSV, EXPERIMENT_CSV, SIMULATION_CSV};
use super::{ReportItem, INDEX_FILE, SUMMARY_FILE};
use std::fmt::Write as _;

/// The results table across experiments, one row each (Markdown).
pub fn summary_table(items: &[ReportItem]) -> String {
    super::summary::summary_markdown(&super::summary::summary_rows(items))
}

/// The whole `report.md`: title, summary, and per experiment its tables,
/// inputs, models and data files (`slugs[i]` is item `i`'s data folder).
pub fn markdown_report(title: &str, items: &[ReportItem], slugs: &[String]) -> String {
    let mut s = format!(
        "# {}\n\nWritten by debristrack {}. The plots are in [{INDEX_FILE}]({INDEX_FILE}); this file holds the same tables.\n\n## Summary\n\n",
        title.replace(['\n', '\r'], " "),
        env!("CARGO_PKG_VERSION")
    );
    s.push_str(&summary_table(items));
    let _ = writeln!(s, "\nAs CSV: [{SUMMARY_FILE}]({SUMMARY_FILE}).\n");
    for (it, slug) in items.iter().zip(slugs) {
        s.push_str(&crate::compare::format::markdown(it));
        let _ = write!(
            s,
            "\nData: [{slug}/{COMPARISON_CSV}]({slug}/{COMPARISON_CSV}), [{slug}/{SIMULATION_CSV}]({slug}/{SIMULATION_CSV}), [{slug}/{EXPERIMENT_CSV}]({slug}/{EXPERIMENT_CSV})"
        );
        if it.band.is_some() {
            let _ = write!(s, ", [{slug}/{BAND_CSV}]({slug}/{BAND_CSV})");
        }
        s.push_str(".\n\n");
    }
    s
}
