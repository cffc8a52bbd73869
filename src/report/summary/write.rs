//! The summary's four writers (Markdown, HTML, CSV, JSON), all driven by
//! [`super::SUMMARY_COLUMNS`] and [`super::SummaryRow`]; see the parent
//! module for the conventions.

use super::{with_unit, Cell, Column, SummaryRow, SUMMARY_COLUMNS};
use serde::ser::{Serialize, SerializeStruct, Serializer};
use std::fmt::Write as _;

/// The columns that Markdown and HTML show.
fn shown_columns() -> impl Iterator<Item = &'static Column> {
    SUMMARY_COLUMNS.iter().filter(|c| c.shown.is_some())
}

/// Markdown spells a header's `|x|` as `abs x`.
fn markdown_header(text: &str) -> String {
    text.split('|')
        .enumerate()
        .map(|(k, part)| {
            if k % 2 == 1 {
                format!("abs {part}")
            } else {
                part.to_string()
            }
        })
        .collect()
}

/// Text safe inside a Markdown table cell.
fn markdown_text(s: &str) -> String {
    s.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// The shown columns as Markdown cells: (header, cell of each row), with a
/// joined pair as one cell.
fn markdown_cells(rows: &[SummaryRow]) -> Vec<(String, Vec<String>)> {
    let cols: Vec<&Column> = shown_columns().collect();
    let mut out = Vec::with_capacity(cols.len());
    let mut k = 0;
    while k < cols.len() {
        let c = cols[k];
        let pair = c.group.filter(|g| g.joins_pair).and_then(|g| {
            let first = k == 0 || cols[k - 1].group != Some(g);
            let next = cols.get(k + 1).filter(|n| n.group == Some(g))?;
            first.then_some((g, *next))
        });
        let cells = |col: &Column| -> Vec<String> {
            rows.iter()
                .map(|r| match (col.value)(r) {
                    Cell::Text(t) => markdown_text(t),
                    _ => col.shown_cell(r),
                })
                .collect()
        };
        match pair {
            Some((g, next)) => {
                let (a, b) = (c.header.trim_end_matches('.'), next.header);
                let header = with_unit(
                    &format!("{} {a} / {}", g.label, b.trim_end_matches('.')),
                    g.unit,
                );
                let joined = cells(c)
                    .into_iter()
                    .zip(cells(next))
                    .map(|(x, y)| format!("{x} / {y}"))
                    .collect();
                out.push((header, joined));
                k += 2;
            }
            None => {
                out.push((markdown_header(&c.title()), cells(c)));
                k += 1;
            }
        }
    }
    out
}

/// The summary as a Markdown table, one row per experiment.
pub fn summary_markdown(rows: &[SummaryRow]) -> String {
    let cols = markdown_cells(rows);
    let mut s = String::from("|");
    for (h, _) in &cols {
        let _ = write!(s, " {h} |");
    }
    s.push('\n');
    s.push_str(&"|---".repeat(cols.len()));
    s.push_str("|\n");
    for k in 0..rows.len() {
        s.push('|');
        for (_, cells) in &cols {
            let _ = write!(s, " {} |", cells[k]);
        }
        s.push('\n');
    }
    s
}

/// The summary as an HTML table (`id="summary-table"`), grouped headers
/// spanning their columns; `slugs[i]` is row `i`'s section anchor, which
/// its name links to. `escape` makes text safe for HTML.
pub fn summary_html(rows: &[SummaryRow], slugs: &[String], escape: fn(&str) -> String) -> String {
    let cols: Vec<&Column> = shown_columns().collect();
    let mut top = String::new();
    let mut sub = String::new();
    for (k, c) in cols.iter().enumerate() {
        match c.group {
            None => {
                let _ = write!(top, "<th rowspan=\"2\">{}</th>", c.title());
            }
            Some(g) => {
                if k == 0 || cols[k - 1].group != Some(g) {
                    let span = cols[k..].iter().take_while(|n| n.group == Some(g)).count();
                    let _ = write!(
                        top,
                        "<th colspan=\"{span}\">{}</th>",
                        with_unit(g.label, g.unit)
                    );
                }
                let _ = write!(sub, "<th>{}</th>", c.title());
            }
        }
    }
    let mut s =
        format!("<table id=\"summary-table\"><thead><tr>{top}</tr><tr>{sub}</tr></thead><tbody>\n");
    for (r, slug) in rows.iter().zip(slugs) {
        s.push_str("<tr>");
        for c in &cols {
            match (c.value)(r) {
                Cell::Text(t) if c.key != "name" => {
                    let _ = write!(s, "<td>{}</td>", escape(t));
                }
                Cell::Text(t) => {
                    let _ = write!(
                        s,
                        "<td><a href=\"#{}\">{}</a></td>",
                        escape(slug),
                        escape(t)
                    );
                }
                _ => {
                    let _ = write!(s, "<td class=\"num\">{}</td>", c.shown_cell(r));
                }
            }
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</tbody></table>\n");
    s
}

/// A row as the CSV writes it: every column's key and formatted cell.
struct CsvRecord<'a>(&'a SummaryRow);

impl Serialize for CsvRecord<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut st = serializer.serialize_struct("SummaryRow", SUMMARY_COLUMNS.len())?;
        for c in SUMMARY_COLUMNS {
            st.serialize_field(c.key, &c.csv_cell(self.0))?;
        }
        st.end()
    }
}

/// The summary as CSV: a header of the column keys, one row per experiment.
pub fn summary_csv(rows: &[SummaryRow]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let written = if rows.is_empty() {
        w.write_record(SUMMARY_COLUMNS.iter().map(|c| c.key))
    } else {
        rows.iter().try_for_each(|r| w.serialize(CsvRecord(r)))
    };
    // Writing into memory fails only on a serializer bug; the text so far
    // is then returned, as with the other in-memory writers.
    let _ = written;
    let bytes = w
        .into_inner()
        .unwrap_or_else(|e| e.into_inner().get_ref().clone());
    String::from_utf8_lossy(&bytes).into_owned()
}

/// The summary as pretty JSON: an array of rows keyed as the CSV's header
/// (absent and non-finite values are `null`).
pub fn summary_json(rows: &[SummaryRow]) -> String {
    serde_json::to_string_pretty(rows).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}")) + "\n"
}
