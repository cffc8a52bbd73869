//! The summary table across a report's experiments, said once (docs/design.md §8).
//!
//! One row struct, [`SummaryRow`], holds an experiment's results (the
//! study's section 4.1 figures: mean and largest |% difference| of the
//! radial location, final time and final velocity with their % difference,
//! and the share of points inside the ensemble band). One column list,
//! [`SUMMARY_COLUMNS`], says for every column its CSV/JSON key, header
//! text, unit, header group and formatting. The Markdown
//! ([`summary_markdown`]), HTML ([`summary_html`]), CSV ([`summary_csv`],
//! through `csv::Writer` and `Serialize`) and JSON ([`summary_json`], the
//! row struct's derived `Serialize`) tables are all written from these two
//! (in `write.rs`).
//!
//! Conventions: a value that is absent or not finite is an empty CSV cell,
//! `-` in Markdown and HTML, and `null` in JSON. In Markdown a header's
//! `|x|` is written `abs x` (a bare `|` would split the cell). Escaping of
//! the experiment names is the writers' job here; the caller gives the
//! HTML anchors (slugs).

use super::ReportItem;

mod write;
pub use write::{summary_csv, summary_html, summary_json, summary_markdown};

/// One experiment's line of the summary table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SummaryRow {
    /// The experiment's name.
    pub name: String,
    /// Whether its figures are in-sample or predicted for the vortex's fit
    /// ([`crate::compare::FitRole::label`]; `-` when not known).
    pub fit_role: String,
    /// Compared rows (every experimental time within the simulation).
    pub rows: usize,
    /// Rows after the simulated landing (compared with the impact point).
    pub rows_after_landing: usize,
    /// Mean |% difference| of the radial location.
    pub mean_abs_percent_difference: f64,
    /// Largest |% difference| of the radial location.
    pub max_abs_percent_difference: f64,
    /// RMS error of the radial location, m.
    pub rms_error_m: f64,
    /// The study's own mean |% difference| over the same rows.
    pub thesis_mean_abs_percent_difference: Option<f64>,
    /// The experiment's final time, s.
    pub final_time_experimental_s: f64,
    /// The simulation's final time, s.
    pub final_time_numerical_s: f64,
    /// % difference of the final time.
    pub final_time_percent_difference: f64,
    /// The experiment's final speed, m/s.
    pub final_velocity_experimental_mps: Option<f64>,
    /// The simulation's final speed, m/s.
    pub final_velocity_numerical_mps: Option<f64>,
    /// % difference of the final speed.
    pub final_velocity_percent_difference: Option<f64>,
    /// Share of experimental points inside the 5-95 % band (0..1).
    pub band_coverage: Option<f64>,
    /// Members of the ensemble behind the band.
    pub ensemble_members: Option<usize>,
    /// Share of experimental points inside the posterior predictive
    /// 5-95 % band (0..1).
    pub predictive_coverage: Option<f64>,
    /// Posterior draws behind that band.
    pub predictive_draws: Option<usize>,
}

impl From<&ReportItem> for SummaryRow {
    fn from(it: &ReportItem) -> Self {
        let c = &it.comparison;
        let v = c.final_velocity.as_ref();
        SummaryRow {
            name: it.name.clone(),
            fit_role: it.fit_role.map_or("-", |r| r.label()).to_string(),
            rows: c.rows.len(),
            rows_after_landing: c.rows_after_landing,
            mean_abs_percent_difference: c.mean_abs_percent,
            max_abs_percent_difference: c.max_abs_percent,
            rms_error_m: c.rms_m,
            thesis_mean_abs_percent_difference: c.thesis_mean_abs_percent,
            final_time_experimental_s: c.final_time.experimental,
            final_time_numerical_s: c.final_time.numerical,
            final_time_percent_difference: c.final_time.percent,
            final_velocity_experimental_mps: v.map(|v| v.experimental),
            final_velocity_numerical_mps: v.map(|v| v.numerical),
            final_velocity_percent_difference: v.map(|v| v.percent),
            band_coverage: c.band_coverage,
            ensemble_members: it.band.as_ref().map(|b| b.members),
            predictive_coverage: c.predictive_coverage,
            predictive_draws: it.predictive.as_ref().map(|p| p.draws),
        }
    }
}

/// The rows of `items`, in order.
pub fn summary_rows(items: &[ReportItem]) -> Vec<SummaryRow> {
    items.iter().map(SummaryRow::from).collect()
}

/// One cell's value, before formatting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<'a> {
    /// Text (the experiment's name).
    Text(&'a str),
    /// A count, or absent.
    Count(Option<usize>),
    /// A real number, or absent.
    Real(Option<f64>),
}

/// How a cell is written. Texts and counts are written as they are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// As given (texts and counts).
    Plain,
    /// Fixed decimals.
    Fixed(usize),
    /// Fixed decimals with a sign.
    Signed(usize),
    /// A share (0..1) as a percentage with these decimals and ` %`.
    Percent(usize),
}

/// A spanning header over neighbouring columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Group {
    /// What the columns measure.
    pub label: &'static str,
    /// Their unit, shown after the label.
    pub unit: Option<&'static str>,
    /// Markdown writes the group's first two columns (experiment, simulation)
    /// as one `a / b` cell headed `label exp / sim (unit)`.
    pub joins_pair: bool,
}

/// One column of the summary.
#[derive(Debug, Clone, Copy)]
pub struct Column {
    /// CSV header and JSON key (the [`SummaryRow`] field).
    pub key: &'static str,
    /// Header text of the human tables.
    pub header: &'static str,
    /// Unit, shown after the header.
    pub unit: Option<&'static str>,
    /// The spanning header the column sits under, if any.
    pub group: Option<Group>,
    /// Formatting in the CSV.
    pub csv: Format,
    /// Formatting in Markdown and HTML; `None`: the column is CSV/JSON only.
    pub shown: Option<Format>,
    /// The column's value in a row.
    pub value: fn(&SummaryRow) -> Cell<'_>,
}

const RADIAL: Group = Group {
    label: "radial location",
    unit: None,
    joins_pair: false,
};
const FINAL_TIME: Group = Group {
    label: "final time",
    unit: Some("s"),
    joins_pair: true,
};
const FINAL_VELOCITY: Group = Group {
    label: "final velocity",
    unit: Some("m/s"),
    joins_pair: true,
};

/// The summary's columns, in order.
pub const SUMMARY_COLUMNS: &[Column] = &[
    Column {
        key: "name",
        header: "experiment",
        unit: None,
        group: None,
        csv: Format::Plain,
        shown: Some(Format::Plain),
        value: |r| Cell::Text(&r.name),
    },
    Column {
        key: "fit_role",
        header: "figures",
        unit: None,
        group: None,
        csv: Format::Plain,
        shown: Some(Format::Plain),
        value: |r| Cell::Text(&r.fit_role),
    },
    Column {
        key: "rows",
        header: "rows",
        unit: None,
        group: None,
        csv: Format::Plain,
        shown: Some(Format::Plain),
        value: |r| Cell::Count(Some(r.rows)),
    },
    Column {
        key: "rows_after_landing",
        header: "rows after landing",
        unit: None,
        group: None,
        csv: Format::Plain,
        shown: None,
        value: |r| Cell::Count(Some(r.rows_after_landing)),
    },
    Column {
        key: "mean_abs_percent_difference",
        header: "mean |% diff|",
        unit: None,
        group: Some(RADIAL),
        csv: Format::Fixed(4),
        shown: Some(Format::Fixed(1)),
        value: |r| Cell::Real(Some(r.mean_abs_percent_difference)),
    },
    Column {
        key: "max_abs_percent_difference",
        header: "max |% diff|",
        unit: None,
        group: Some(RADIAL),
        csv: Format::Fixed(4),
        shown: Some(Format::Fixed(1)),
        value: |r| Cell::Real(Some(r.max_abs_percent_difference)),
    },
    Column {
        key: "rms_error_m",
        header: "RMS error",
        unit: Some("m"),
        group: Some(RADIAL),
        csv: Format::Fixed(6),
        shown: Some(Format::Fixed(4)),
        value: |r| Cell::Real(Some(r.rms_error_m)),
    },
    Column {
        key: "thesis_mean_abs_percent_difference",
        header: "study's mean |% diff|",
        unit: None,
        group: None,
        csv: Format::Fixed(4),
        shown: Some(Format::Fixed(1)),
        value: |r| Cell::Real(r.thesis_mean_abs_percent_difference),
    },
    Column {
        key: "final_time_experimental_s",
        header: "exp.",
        unit: None,
        group: Some(FINAL_TIME),
        csv: Format::Fixed(6),
        shown: Some(Format::Fixed(3)),
        value: |r| Cell::Real(Some(r.final_time_experimental_s)),
    },
    Column {
        key: "final_time_numerical_s",
        header: "sim.",
        unit: None,
        group: Some(FINAL_TIME),
        csv: Format::Fixed(6),
        shown: Some(Format::Fixed(3)),
        value: |r| Cell::Real(Some(r.final_time_numerical_s)),
    },
    Column {
        key: "final_time_percent_difference",
        header: "% diff",
        unit: None,
        group: Some(FINAL_TIME),
        csv: Format::Fixed(4),
        shown: Some(Format::Signed(1)),
        value: |r| Cell::Real(Some(r.final_time_percent_difference)),
    },
    Column {
        key: "final_velocity_experimental_mps",
        header: "exp.",
        unit: None,
        group: Some(FINAL_VELOCITY),
        csv: Format::Fixed(6),
        shown: Some(Format::Fixed(3)),
        value: |r| Cell::Real(r.final_velocity_experimental_mps),
    },
    Column {
        key: "final_velocity_numerical_mps",
        header: "sim.",
        unit: None,
        group: Some(FINAL_VELOCITY),
        csv: Format::Fixed(6),
        shown: Some(Format::Fixed(3)),
        value: |r| Cell::Real(r.final_velocity_numerical_mps),
    },
    Column {
        key: "final_velocity_percent_difference",
        header: "% diff",
        unit: None,
        group: Some(FINAL_VELOCITY),
        csv: Format::Fixed(4),
        shown: Some(Format::Signed(1)),
        value: |r| Cell::Real(r.final_velocity_percent_difference),
    },
    Column {
        key: "band_coverage",
        header: "inside 5-95 % band",
        unit: None,
        group: None,
        csv: Format::Fixed(4),
        shown: Some(Format::Percent(0)),
        value: |r| Cell::Real(r.band_coverage),
    },
    Column {
        key: "ensemble_members",
        header: "ensemble members",
        unit: None,
        group: None,
        csv: Format::Plain,
        shown: None,
        value: |r| Cell::Count(r.ensemble_members),
    },
    Column {
        key: "predictive_coverage",
        header: "inside posterior predictive 5-95 %",
        unit: None,
        group: None,
        csv: Format::Fixed(4),
        shown: Some(Format::Percent(0)),
        value: |r| Cell::Real(r.predictive_coverage),
    },
    Column {
        key: "predictive_draws",
        header: "posterior draws",
        unit: None,
        group: None,
        csv: Format::Plain,
        shown: None,
        value: |r| Cell::Count(r.predictive_draws),
    },
];

/// `text (unit)`, or `text`.
pub(crate) fn with_unit(text: &str, unit: Option<&str>) -> String {
    match unit {
        Some(u) => format!("{text} ({u})"),
        None => text.to_string(),
    }
}

/// A cell as text; `missing` stands for an absent or non-finite value.
fn format_cell(cell: Cell<'_>, format: Format, missing: &str) -> String {
    match cell {
        Cell::Text(t) => t.to_string(),
        Cell::Count(Some(n)) => n.to_string(),
        Cell::Real(Some(v)) if v.is_finite() => match format {
            Format::Plain => v.to_string(),
            Format::Fixed(d) => format!("{v:.d$}"),
            Format::Signed(d) => format!("{v:+.d$}"),
            Format::Percent(d) => format!("{:.d$} %", v * 100.0),
        },
        Cell::Count(None) | Cell::Real(_) => missing.to_string(),
    }
}

impl Column {
    /// The header with its unit.
    pub fn title(&self) -> String {
        with_unit(self.header, self.unit)
    }

    /// The cell of `row` as the CSV writes it.
    pub fn csv_cell(&self, row: &SummaryRow) -> String {
        format_cell((self.value)(row), self.csv, "")
    }

    /// The cell of `row` as Markdown and HTML show it (`-` when absent).
    pub fn shown_cell(&self, row: &SummaryRow) -> String {
        format_cell((self.value)(row), self.shown.unwrap_or(self.csv), "-")
    }
}

#[cfg(test)]
mod tests;
