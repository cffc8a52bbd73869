//! The report page in a real browser: `debristrack demo` writes its report
//! (the study's Tests 1 and 2 with ensemble bands and a synthetic free
//! flight), then headless Chromium takes a DOM dump (the
//! page's inline script writes every `<svg>`'s box and any page error onto
//! `<body>`) and a screenshot, and the test checks: the comparison rows and
//! at least four plots are there, no page or console error, the plots lie
//! inside the 1280 px viewport, and the screenshot is not blank (and has
//! ink inside each plot's box).
//!
//! Needs Chromium (`/usr/bin/chromium` or `chromium` on PATH; Debian:
//! `apt-get install -y chromium`, which brings fonts-liberation). Without
//! it the test is skipped, except under CI (`CI` set), where it fails.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Viewport of the headless browser, px.
const VIEWPORT: (u32, u32) = (1280, 4000);
/// Longest a single Chromium run may take.
const BROWSER_TIMEOUT: Duration = Duration::from_secs(60);
/// Share of the screenshot's pixels that must be non-white.
const MIN_INK_SHARE: f64 = 0.02;
/// Distinct colours a rendered page with plots shows at least.
const MIN_COLOURS: usize = 64;
/// Non-white pixels each plot's box must hold at least.
const MIN_PLOT_INK_PX: usize = 2000;
/// Smallest plausible plot box, px.
const MIN_PLOT_SIDE_PX: f64 = 200.0;

fn find_chromium() -> Option<PathBuf> {
    let fixed = PathBuf::from("/usr/bin/chromium");
    if fixed.is_file() {
        return Some(fixed);
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| ["chromium", "chromium-browser"].map(|n| d.join(n)))
        .find(|p| p.is_file())
}

/// Run `cmd`, killing it after `limit`.
fn run_with_timeout(mut cmd: Command, limit: Duration) -> Output {
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start the browser");
    let mut out = child.stdout.take().expect("stdout");
    let mut err = child.stderr.take().expect("stderr");
    let t_out = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = out.read_to_end(&mut v);
        v
    });
    let t_err = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = err.read_to_end(&mut v);
        v
    });
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("the browser took longer than {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    Output {
        status,
        stdout: t_out.join().expect("stdout reader"),
        stderr: t_err.join().expect("stderr reader"),
    }
}

/// Headless Chromium on `page` with a fresh profile; `action` is
/// `--dump-dom` or `--screenshot=FILE`.
fn chromium(exe: &Path, page: &Path, action: &str) -> Output {
    let profile = tempfile::tempdir().expect("profile dir");
    let mut cmd = Command::new(exe);
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-dev-shm-usage",
        "--hide-scrollbars",
        "--force-device-scale-factor=1",
        "--run-all-compositor-stages-before-draw",
        "--virtual-time-budget=3000",
        "--enable-logging=stderr",
        "--v=0",
    ])
    .arg(format!("--user-data-dir={}", profile.path().display()))
    .arg(format!("--window-size={},{}", VIEWPORT.0, VIEWPORT.1))
    .arg(action)
    .arg(format!("file://{}", page.display()));
    let out = run_with_timeout(cmd, BROWSER_TIMEOUT);
    assert!(
        out.status.success(),
        "chromium {action} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Console messages and uncaught errors in Chromium's log (other log lines,
/// such as D-Bus or GPU noise, are not the page's).
fn console_lines(stderr: &[u8]) -> Vec<String> {
    String::from_utf8_lossy(stderr)
        .lines()
        .filter(|l| l.contains("CONSOLE") || l.contains("Uncaught"))
        .map(str::to_string)
        .collect()
}

/// The value of attribute `name` in the `<body ...>` tag of `dom`.
fn body_attr(dom: &str, name: &str) -> Option<String> {
    let start = dom.find("<body")?;
    let tag = &dom[start..start + dom[start..].find('>')?];
    let key = format!("{name}=\"");
    let at = tag.find(&key)? + key.len();
    let len = tag[at..].find('"')?;
    Some(
        tag[at..at + len]
            .replace("&quot;", "\"")
            .replace("&amp;", "&"),
    )
}

#[test]
fn report_page_renders_in_headless_chromium() {
    let Some(exe) = find_chromium() else {
        let how = "install it with `apt-get update && apt-get install -y chromium` (Debian; brings fonts-liberation)";
        if std::env::var_os("CI").is_some() {
            panic!("Chromium is not installed, and CI is set: {how}");
        }
        eprintln!("note: skipping the browser test: Chromium not found; {how}");
        return;
    };
    let dir = tempfile::tempdir().expect("tempdir");
    let out_dir = dir.path().join("demo");
    let run = Command::new(env!("CARGO_BIN_EXE_debristrack"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .arg("demo")
        .arg("--out")
        .arg(&out_dir)
        .output()
        .expect("run debristrack demo");
    assert!(
        run.status.success(),
        "demo failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let index = out_dir.join("report").join("index.html");
    assert!(
        String::from_utf8_lossy(&run.stdout).contains(&index.display().to_string()),
        "the demo does not say where its report is"
    );

    // The DOM as rendered.
    let dump = chromium(&exe, &index, "--dump-dom");
    let dom = String::from_utf8_lossy(&dump.stdout).into_owned();
    assert!(
        dom.contains("id=\"test-1-table\""),
        "no comparison table in the DOM"
    );
    let rows = dom.matches("class=\"cmp-row\"").count();
    assert!(rows >= 5, "{rows} comparison rows");
    assert!(
        dom.contains("data-time=\"0.035\""),
        "the Table 4.1 row at 0.035 s"
    );
    assert!(dom.contains("final velocity (m/s)"));
    assert!(dom.matches("<svg").count() >= 4, "fewer than 4 plots");
    let console = console_lines(&dump.stderr);
    assert!(console.is_empty(), "console messages: {console:#?}");
    assert_eq!(
        body_attr(&dom, "data-errors").as_deref(),
        Some("0"),
        "page errors: {:?}",
        body_attr(&dom, "data-error-messages")
    );
    let count: usize = body_attr(&dom, "data-svg-count")
        .and_then(|c| c.parse().ok())
        .expect("the page's script ran (data-svg-count)");
    assert!(count >= 4, "{count} svg elements");
    let viewport: f64 = body_attr(&dom, "data-viewport-width")
        .and_then(|c| c.parse().ok())
        .expect("data-viewport-width");
    assert!(viewport <= f64::from(VIEWPORT.0));
    let rects: Vec<[f64; 4]> = body_attr(&dom, "data-svg-rects")
        .expect("data-svg-rects")
        .split(';')
        .map(|r| {
            let v: Vec<f64> = r.split(',').map(|x| x.parse().expect("a number")).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect();
    assert_eq!(rects.len(), count);
    for [l, t, r, b] in &rects {
        assert!(
            *l >= 0.0 && *r <= viewport + 0.5,
            "plot box {l}..{r} outside the {viewport} px viewport"
        );
        assert!(
            r - l >= MIN_PLOT_SIDE_PX && b - t >= MIN_PLOT_SIDE_PX,
            "plot box {l},{t},{r},{b} too small"
        );
    }

    // The screenshot: not blank, and ink inside every plot box it shows.
    let png_path = dir.path().join("page.png");
    let shot = chromium(
        &exe,
        &index,
        &format!("--screenshot={}", png_path.display()),
    );
    let console = console_lines(&shot.stderr);
    assert!(console.is_empty(), "console messages: {console:#?}");
    let decoder = png::Decoder::new(std::fs::File::open(&png_path).expect("screenshot written"));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG frame");
    let (w, h) = (info.width as usize, info.height as usize);
    assert_eq!(w, VIEWPORT.0 as usize);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    let channels = info.color_type.samples();
    assert!(
        channels >= 3,
        "colour PNG expected, got {:?}",
        info.color_type
    );
    let px = |x: usize, y: usize| {
        let i = (y * w + x) * channels;
        [buf[i], buf[i + 1], buf[i + 2]]
    };
    let ink = |p: [u8; 3]| p.iter().any(|c| *c < 245);
    let mut colours = std::collections::HashSet::new();
    let mut inked = 0usize;
    for y in 0..h {
        for x in 0..w {
            let p = px(x, y);
            colours.insert(p);
            inked += usize::from(ink(p));
        }
    }
    let share = inked as f64 / (w * h) as f64;
    assert!(
        share > MIN_INK_SHARE,
        "blank screenshot: {:.3} % ink",
        share * 100.0
    );
    assert!(
        colours.len() >= MIN_COLOURS,
        "only {} colours",
        colours.len()
    );
    let mut checked = 0;
    for [l, t, r, b] in rects.iter().filter(|r| r[3] <= h as f64) {
        let (x0, y0, x1, y1) = (
            *l as usize,
            *t as usize,
            (*r as usize).min(w),
            (*b as usize).min(h),
        );
        let n = (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| ink(px(x, y)))
            .count();
        assert!(
            n >= MIN_PLOT_INK_PX,
            "plot box {l},{t},{r},{b} is blank ({n} inked px)"
        );
        checked += 1;
    }
    assert!(checked >= 2, "no plot inside the {} px screenshot", h);
}
