//! The summary writers against the hand-kept tables they replaced, on
//! names that need quoting and escaping, with and without bands.

use super::*;
use crate::report::html::escape;
use crate::report::tests::item;

/// The CSV as it was kept by hand.
fn reference_csv(items: &[ReportItem]) -> String {
    let cell = |v: Option<f64>, d: usize| v.map_or(String::new(), |v| format!("{v:.d$}"));
    let text = |s: &str| {
        if s.contains([',', '"', '\n', '\r']) {
            format!("\"{}\"", s.replace('"', "\"\""))
        } else {
            s.to_string()
        }
    };
    let mut t = String::from("name,fit_role,rows,rows_after_landing,mean_abs_percent_difference,max_abs_percent_difference,rms_error_m,thesis_mean_abs_percent_difference,final_time_experimental_s,final_time_numerical_s,final_time_percent_difference,final_velocity_experimental_mps,final_velocity_numerical_mps,final_velocity_percent_difference,band_coverage,ensemble_members,predictive_coverage,predictive_draws\n");
    for it in items {
        let c = &it.comparison;
        let v = c.final_velocity.as_ref();
        t += &format!(
            "{},-,{},{},{:.4},{:.4},{:.6},{},{:.6},{:.6},{:.4},{},{},{},{},{},,\n",
            text(&it.name),
            c.rows.len(),
            c.rows_after_landing,
            c.mean_abs_percent,
            c.max_abs_percent,
            c.rms_m,
            cell(c.thesis_mean_abs_percent, 4),
            c.final_time.experimental,
            c.final_time.numerical,
            c.final_time.percent,
            cell(v.map(|v| v.experimental), 6),
            cell(v.map(|v| v.numerical), 6),
            cell(v.map(|v| v.percent), 4),
            cell(c.band_coverage, 4),
            it.band
                .as_ref()
                .map_or(String::new(), |b| b.members.to_string()),
        );
    }
    t
}

/// The Markdown table as it was kept by hand.
fn reference_markdown(items: &[ReportItem]) -> String {
    let opt = |v: Option<f64>, d: usize| v.map_or("-".into(), |v| format!("{v:.d$}"));
    let pct = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:+.1}"));
    let mut s = String::from("| experiment | figures | rows | mean abs % diff | max abs % diff | RMS error (m) | study's mean abs % diff | final time exp / sim (s) | % diff | final velocity exp / sim (m/s) | % diff | inside 5-95 % band | inside posterior predictive 5-95 % |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for it in items {
        let c = &it.comparison;
        let v = c.final_velocity.as_ref();
        s += &format!(
            "| {} | - | {} | {:.1} | {:.1} | {:.4} | {} | {:.3} / {:.3} | {:+.1} | {} / {} | {} | {} | - |\n",
            it.name.replace('|', "\\|").replace(['\n', '\r'], " "),
            c.rows.len(),
            c.mean_abs_percent,
            c.max_abs_percent,
            c.rms_m,
            opt(c.thesis_mean_abs_percent, 1),
            c.final_time.experimental,
            c.final_time.numerical,
            c.final_time.percent,
            opt(v.map(|v| v.experimental), 3),
            opt(v.map(|v| v.numerical), 3),
            pct(v.map(|v| v.percent)),
            c.band_coverage.map_or("-".into(), |b| format!("{:.0} %", b * 100.0)),
        );
    }
    s
}

/// The HTML table's head as it was kept by hand.
const REFERENCE_HTML_HEAD: &str = "<table id=\"summary-table\"><thead><tr><th rowspan=\"2\">experiment</th><th rowspan=\"2\">figures</th><th rowspan=\"2\">rows</th><th colspan=\"3\">radial location</th><th rowspan=\"2\">study's mean |% diff|</th><th colspan=\"3\">final time (s)</th><th colspan=\"3\">final velocity (m/s)</th><th rowspan=\"2\">inside 5-95 % band</th><th rowspan=\"2\">inside posterior predictive 5-95 %</th></tr><tr><th>mean |% diff|</th><th>max |% diff|</th><th>RMS error (m)</th><th>exp.</th><th>sim.</th><th>% diff</th><th>exp.</th><th>sim.</th><th>% diff</th></tr></thead><tbody>\n";

fn items() -> Vec<ReportItem> {
    let mut b = item("Test \"1\", the <first> | & co", true);
    b.comparison.final_velocity = None;
    vec![item("Test 1", true), item("plain", false), b]
}

#[test]
fn csv_and_markdown_match_the_hand_kept_tables() {
    let items = items();
    let rows = summary_rows(&items);
    assert_eq!(summary_csv(&rows), reference_csv(&items));
    assert_eq!(summary_markdown(&rows), reference_markdown(&items));
    assert_eq!(summary_csv(&[]), reference_csv(&[]));
}

#[test]
fn html_has_the_grouped_head_and_escaped_linked_names() {
    let items = items();
    let rows = summary_rows(&items);
    let slugs = vec!["test-1".to_string(), "plain".into(), "x".into()];
    let html = summary_html(&rows, &slugs, escape);
    assert!(html.starts_with(REFERENCE_HTML_HEAD), "{html}");
    assert!(html.contains(
        "<tr><td><a href=\"#x\">Test &quot;1&quot;, the &lt;first&gt; | &amp; co</a></td><td>-</td>"
    ));
    let body: Vec<&str> = html.lines().filter(|l| l.starts_with("<tr><td>")).collect();
    assert_eq!(body.len(), 3);
    for l in body {
        assert_eq!(l.matches("<td class=\"num\">").count(), 13, "{l}");
    }
}

#[test]
fn json_keys_follow_the_column_list() {
    let rows = summary_rows(&items());
    let v: serde_json::Value = serde_json::from_str(&summary_json(&rows)).expect("json");
    let first = v[0].as_object().expect("object");
    let mut keys: Vec<&str> = first.keys().map(String::as_str).collect();
    let mut want: Vec<&str> = SUMMARY_COLUMNS.iter().map(|c| c.key).collect();
    keys.sort_unstable();
    want.sort_unstable();
    assert_eq!(keys, want);
    assert!(v[2]["final_velocity_numerical_mps"].is_null());
    // The derived field order is the column order (the CSV header).
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(&rows[0]).expect("serialize");
    let derived = String::from_utf8(w.into_inner().expect("flush")).expect("utf8");
    assert_eq!(derived.lines().next(), summary_csv(&rows).lines().next());
    approx::assert_relative_eq!(
        v[0]["rms_error_m"].as_f64().expect("number"),
        rows[0].rms_error_m
    );
}
