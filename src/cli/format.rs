//! Output formats shared by the table-printing commands.

use clap::ValueEnum;

/// How a table is printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TableFormat {
    /// Markdown table with notes.
    Md,
    /// CSV with unit-suffixed headers.
    Csv,
}

/// How a report with tables and figures is printed (`compare`, `fit`);
/// what each format holds is said at the command's `--format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReportFormat {
    /// Markdown tables with notes.
    Md,
    /// CSV with unit-suffixed headers: the command's main table.
    Csv,
    /// JSON: everything the report holds.
    Json,
}
