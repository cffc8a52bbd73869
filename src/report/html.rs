//! The self-contained HTML page: inline CSS, inline SVG plots, and a tiny
//! inline script that records the plots' on-screen boxes and any page error
//! as attributes of `<body>` (so a headless browser's DOM dump can prove the
//! page rendered cleanly). Nothing is fetched from anywhere.

use super::plots::Figure;
use super::{ReportItem, MARKDOWN_FILE, SUMMARY_FILE};
use crate::compare::format::{agreement_mark, describe_agreement, format_with_sigma, SIGMA_NOTE};
use crate::compare::format::{opt, opt_pct};
use crate::compare::{FinalFigure, AGREEMENT_SIGMAS};
use std::fmt::Write as _;

const STYLE: &str = "
:root { --ink: #1a1a1a; --muted: #5b5b5b; --rule: #d8d8d8; --accent: #1f77b4; }
* { box-sizing: border-box; }
body { font-family: sans-serif; color: var(--ink); margin: 0 auto; padding: 0 20px 40px;
       max-width: 1240px; line-height: 1.4; background: #fff; }
h1 { font-size: 1.6em; margin: 0.8em 0 0.2em; }
h2 { font-size: 1.3em; margin: 1.6em 0 0.4em; border-bottom: 2px solid var(--accent); padding-bottom: 0.15em; }
h3 { font-size: 1.08em; margin: 1.2em 0 0.4em; }
p.meta, .note, figcaption { color: var(--muted); font-size: 0.9em; }
table { border-collapse: collapse; margin: 0.4em 0 0.8em; font-size: 0.9em; }
th, td { border: 1px solid var(--rule); padding: 3px 8px; }
th { background: #f3f6f9; text-align: center; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.final td { font-weight: bold; }
.cards { display: flex; flex-wrap: wrap; gap: 10px; margin: 0.6em 0; }
.card { border: 1px solid var(--rule); border-radius: 6px; padding: 6px 12px; min-width: 150px; }
.card b { display: block; font-size: 1.25em; }
.card span { color: var(--muted); font-size: 0.85em; }
.cols { display: grid; grid-template-columns: repeat(2, minmax(0, 1fr)); gap: 20px; }
.cols ul { margin: 0.2em 0; padding-left: 1.2em; font-size: 0.9em; }
.plots { display: grid; grid-template-columns: repeat(2, minmax(0, 1fr)); gap: 18px; }
figure { margin: 0; border: 1px solid var(--rule); border-radius: 6px; padding: 8px; }
figure h4 { margin: 0 0 4px; font-size: 1em; }
figure svg { display: block; width: 100%; height: auto; }
@media (max-width: 900px) { .plots, .cols { grid-template-columns: minmax(0, 1fr); } }
";

/// Registered first, so errors of later scripts are recorded too.
const ERROR_HOOK: &str = "window.__reportErrors = [];
window.addEventListener('error', function (e) {
  window.__reportErrors.push(String((e && e.message) || 'error'));
  if (document.body) { document.body.setAttribute('data-errors', String(window.__reportErrors.length)); }
}, true);";

/// Runs at the end of the body and again on load.
const MEASURE: &str = "(function () {
  function measure() {
    var b = document.body, out = [], svgs = document.querySelectorAll('svg');
    for (var i = 0; i < svgs.length; i++) {
      var r = svgs[i].getBoundingClientRect();
      out.push([r.left, r.top, r.right, r.bottom].map(function (v) { return v.toFixed(1); }).join(','));
    }
    b.setAttribute('data-svg-count', String(svgs.length));
    b.setAttribute('data-svg-rects', out.join(';'));
    b.setAttribute('data-viewport-width', String(document.documentElement.clientWidth));
    b.setAttribute('data-errors', String(window.__reportErrors.length));
    b.setAttribute('data-error-messages', window.__reportErrors.join(' | '));
  }
  measure();
  window.addEventListener('load', measure);
})();";

/// Escape text for HTML content and attribute values.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            c => o.push(c),
        }
    }
    o
}

fn num(v: f64, digits: usize) -> String {
    format!("<td class=\"num\">{}</td>", opt(Some(v), digits))
}

fn pct_cell(v: Option<f64>) -> String {
    format!("<td class=\"num\">{}</td>", opt_pct(v))
}

/// The summary table across experiments.
fn summary(items: &[ReportItem], slugs: &[String]) -> String {
    super::summary::summary_html(&super::summary::summary_rows(items), slugs, escape)
}

fn cards(it: &ReportItem) -> String {
    let c = &it.comparison;
    let mut v: Vec<(String, String)> = it
        .fit_role
        .iter()
        .map(|r| (r.label().to_string(), "figures of this flight".to_string()))
        .collect();
    v.extend([
        (
            format!("{:.1} %", c.mean_abs_percent),
            "mean |% diff|".to_string(),
        ),
        (
            format!("{:.1} %", c.max_abs_percent),
            "max |% diff|".to_string(),
        ),
        (format!("{:.4} m", c.rms_m), "RMS error".to_string()),
    ]);
    if let Some(t) = c.thesis_mean_abs_percent {
        v.push((
            format!("{t:.1} %"),
            "the study's mean |% diff|, same rows".into(),
        ));
    }
    if let Some(a) = c.sigma_agreement {
        v.push((
            format!("{} / {}", a.within, a.rows),
            format!("rows with the simulation within {AGREEMENT_SIGMAS}σ of the measurement"),
        ));
    }
    if let Some(b) = c.band_coverage {
        v.push((
            format!("{:.0} %", b * 100.0),
            "experiment inside the 5-95 % band".into(),
        ));
    }
    if let (Some(b), Some(p)) = (c.predictive_coverage, &it.predictive) {
        v.push((
            format!("{:.0} %", b * 100.0),
            format!(
                "experiment inside the posterior predictive 5-95 % band ({} draws)",
                p.draws
            ),
        ));
    }
    v.push((
        format!("{:+.1} %", c.final_time.percent),
        "final time % diff".into(),
    ));
    let mut s = String::from("<div class=\"cards\">");
    for (value, label) in v {
        let _ = write!(
            s,
            "<div class=\"card\"><b>{}</b><span>{}</span></div>",
            escape(&value),
            escape(&label)
        );
    }
    s.push_str("</div>\n");
    s
}

fn list(title: &str, lines: &[String]) -> String {
    let mut s = format!("<div><h4>{}</h4><ul>", escape(title));
    for l in lines {
        let _ = write!(s, "<li>{}</li>", escape(l));
    }
    s.push_str("</ul></div>");
    s
}

fn final_row(label: &str, f: &FinalFigure) -> String {
    format!(
        "<tr class=\"final\"><td>{}</td>{}{}{}</tr>\n",
        escape(label),
        num(f.experimental, 3),
        num(f.numerical, 3),
        pct_cell(Some(f.percent))
    )
}

/// The comparison table (rows, then final time and velocity).
fn comparison(it: &ReportItem, slug: &str) -> String {
    let c = &it.comparison;
    let thesis = c.rows.iter().any(|r| r.thesis_m.is_some());
    let band = c.rows.iter().any(|r| r.band_m.is_some());
    let sigma = c.sigma_agreement.is_some();
    let mut s = format!(
        "<table class=\"comparison\" id=\"{}-table\"><thead><tr><th>time (s)</th><th>{}</th>",
        escape(slug),
        if sigma {
            "experimental ± 1σ (m)"
        } else {
            "experimental (m)"
        }
    );
    if thesis {
        s.push_str("<th>study's numerical (m)</th><th>study's % diff</th>");
    }
    s.push_str("<th>debristrack (m)</th><th>% diff</th>");
    if sigma {
        let _ = write!(s, "<th>within {AGREEMENT_SIGMAS}σ</th>");
    }
    if band {
        s.push_str(
            "<th>ensemble 5 % (m)</th><th>25 %</th><th>median</th><th>75 %</th><th>95 %</th>",
        );
    }
    s.push_str("</tr></thead><tbody>\n");
    for r in &c.rows {
        let _ = write!(
            s,
            "<tr class=\"cmp-row\" data-time=\"{:.3}\">{}{}",
            r.time_s,
            num(r.time_s, 3),
            match r.sigma_m {
                Some(_) => format!(
                    "<td class=\"num\">{}</td>",
                    escape(&format_with_sigma(r.experimental_m, r.sigma_m))
                ),
                None => num(r.experimental_m, 3),
            }
        );
        if thesis {
            let _ = write!(
                s,
                "<td class=\"num\">{}</td>{}",
                opt(r.thesis_m, 3),
                pct_cell(r.thesis_percent)
            );
        }
        if r.simulated_landed {
            let _ = write!(
                s,
                "<td class=\"num landed\" title=\"simulation landed: impact point\">{:.3} (landed)</td>{}",
                r.numerical_m,
                pct_cell(Some(r.percent))
            );
        } else {
            let _ = write!(s, "{}{}", num(r.numerical_m, 3), pct_cell(Some(r.percent)));
        }
        if sigma {
            let _ = write!(s, "<td>{}</td>", agreement_mark(r.within_sigmas));
        }
        if band {
            for j in 0..5 {
                let _ = write!(
                    s,
                    "<td class=\"num\">{}</td>",
                    opt(r.band_m.map(|b| b[j]), 3)
                );
            }
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</tbody></table>\n<table class=\"finals\"><thead><tr><th></th><th>experimental</th><th>debristrack</th><th>% diff</th></tr></thead><tbody>\n");
    use crate::compare::format::{final_label, velocity_label};
    s.push_str(&final_row(
        &final_label("final time (s)", &c.final_time),
        &c.final_time,
    ));
    if let Some(v) = &c.final_velocity {
        s.push_str(&final_row(&velocity_label("final velocity (m/s)", v), v));
    }
    s.push_str("</tbody></table>\n");
    if c.rows_after_landing > 0 {
        let _ = writeln!(
            s,
            "<p class=\"note\">{} row(s) come after the simulated landing: the simulation is held at its impact point there.</p>",
            c.rows_after_landing
        );
    }
    if c.rows_beyond_simulation > 0 {
        let _ = writeln!(
            s,
            "<p class=\"note\">{} experimental point(s) come after the simulation's time limit and are not compared.</p>",
            c.rows_beyond_simulation
        );
    }
    if let Some(a) = describe_agreement(c) {
        let _ = writeln!(
            s,
            "<p class=\"note sigma\">{} {} The plots' error bars span the same ±{AGREEMENT_SIGMAS}σ.</p>",
            escape(&a),
            escape(SIGMA_NOTE)
        );
    }
    s
}

fn figure(f: &Figure) -> String {
    let svg = f.svg.trim_start();
    let svg = match svg.strip_prefix("<?xml") {
        Some(rest) => rest.split_once("?>").map_or(rest, |(_, r)| r).trim_start(),
        None => svg,
    };
    let links: Vec<String> = f
        .data
        .iter()
        .map(|d| format!("<a href=\"{0}\">{0}</a>", escape(d)))
        .collect();
    format!(
        "<figure id=\"{}\"><h4>{}</h4>{}<figcaption>{} Data: {}.</figcaption></figure>\n",
        escape(&f.id),
        escape(&f.title),
        svg,
        escape(&f.caption),
        links.join(", ")
    )
}

/// The whole page; `figures[i]` are item `i`'s plots, `slugs[i]` its id.
pub fn page(
    title: &str,
    items: &[ReportItem],
    slugs: &[String],
    figures: &[Vec<Figure>],
) -> String {
    let mut s = format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{t}</title>\n<style>{STYLE}</style>\n<script>{ERROR_HOOK}</script>\n</head>\n<body>\n<header><h1>{t}</h1>\n<p class=\"meta\">Written by debristrack {v}: experiment against simulation after Crawford (2012), section 4.1. {n} experiment(s). Self-contained page; the tables are also in <a href=\"{MARKDOWN_FILE}\">{MARKDOWN_FILE}</a> and <a href=\"{SUMMARY_FILE}\">{SUMMARY_FILE}</a>.</p></header>\n",
        t = escape(title),
        v = env!("CARGO_PKG_VERSION"),
        n = items.len()
    );
    s.push_str("<section id=\"summary\"><h2>Summary</h2>\n");
    s.push_str(&summary(items, slugs));
    s.push_str("</section>\n");
    for ((it, slug), figs) in items.iter().zip(slugs).zip(figures) {
        let _ = writeln!(
            s,
            "<section class=\"experiment\" id=\"{}\"><h2>{}</h2>",
            escape(slug),
            escape(&it.name)
        );
        for l in it.headlines() {
            let _ = writeln!(s, "<p class=\"meta headline\">{}.</p>", escape(&l));
        }
        s.push_str(&cards(it));
        s.push_str("<h3>Inputs and model choices</h3>\n<div class=\"cols\">");
        s.push_str(&list("Inputs", &it.inputs));
        s.push_str(&list("Models", &it.models));
        s.push_str("</div>\n<h3>Plots</h3>\n<div class=\"plots\">\n");
        for f in figs {
            s.push_str(&figure(f));
        }
        s.push_str("</div>\n<h3>Comparison</h3>\n");
        s.push_str(&comparison(it, slug));
        s.push_str("</section>\n");
    }
    let _ = writeln!(s, "<footer><p class=\"note\">% diff = 100 (numerical &minus; experimental) / experimental. Radial location = distance from the vortex origin on the floor. The simulation starts at rest and is interpolated at the experimental times. {} The ensemble band is the per-time spread of seeded turbulent runs (docs/design.md §11); the posterior predictive band, of flights through draws of the vortex's [posterior].</p></footer>", escape(crate::compare::format::FINALS_NOTE));
    let _ = write!(s, "<script>{MEASURE}</script>\n</body></html>\n");
    s
}
