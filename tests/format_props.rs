//! Property tests that each format's writer writes only what its reader
//! accepts: grid dots, pixel logs, rig files and DLTdv8's xypts, each
//! written from arbitrary values (some beyond the format's limits) and read
//! back. A writer either refuses the values (its format's validator says
//! why) or writes a file its reader takes, value for value.

use debristrack::gridmap::grid_csv::{
    check_grid_dots, read_grid_dots, write_grid_dots, MAX_PIXEL_COORD_PX,
};
use debristrack::gridmap::GridDot;
use debristrack::interchange::dltdv8::{read_xypts, write_xypts, xypts_rows, HeaderStyle};
use debristrack::interchange::DEFAULT_CAMERAS;
use debristrack::io::pixel_convention::PixelConvention;
use debristrack::io::Output;
use debristrack::pixel_log::{check_pixel_log, write_pixel_log, PixelLogReader, PixelObs};
use debristrack::rig::file::parse_rig;
use debristrack::rig::{Rig, RigToml};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

/// A coordinate: mostly ordinary, sometimes near or past `limit`.
fn coordinate(limit: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -1000.0..1000.0f64,
        1 => -1.2 * limit..1.2 * limit,
    ]
}

/// Write with `write` into `dir/name`; the path when the writer took it.
fn written(
    dir: &Path,
    name: &str,
    write: impl FnOnce(&mut Output) -> std::io::Result<()>,
) -> Option<PathBuf> {
    let path = dir.join(name);
    let mut out = Output::create(Some(&path)).ok()?;
    write(&mut out).ok()?;
    out.finish().ok()?;
    Some(path)
}

/// Pixel observations at strictly increasing frames.
fn observations() -> impl Strategy<Value = Vec<PixelObs>> {
    let px = || coordinate(MAX_PIXEL_COORD_PX);
    let sigma =
        prop_oneof![3 => Just(None), 2 => (0.0..5.0f64).prop_map(Some), 1 => Just(Some(-1.0))];
    proptest::collection::vec((1i64..50, px(), px(), sigma), 0..12).prop_map(|rows| {
        let mut frame = 0;
        rows.into_iter()
            .map(|(step, u_px, v_px, sigma_px)| {
                frame += step;
                PixelObs {
                    frame,
                    u_px,
                    v_px,
                    line: 0,
                    sigma_px,
                }
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn grid_dots_written_are_read(
        raw in proptest::collection::vec(
            (coordinate(2e3), coordinate(2e3), coordinate(MAX_PIXEL_COORD_PX), coordinate(MAX_PIXEL_COORD_PX)),
            0..10,
        )
    ) {
        let dots: Vec<GridDot> = raw
            .into_iter()
            .map(|(d_m, h_m, u_px, v_px)| GridDot { d_m, h_m, u_px, v_px })
            .collect();
        let dir = tempfile::tempdir().unwrap();
        let path = written(dir.path(), "g.csv", |o| write_grid_dots(o, &dots));
        prop_assert_eq!(path.is_some(), check_grid_dots(&dots).is_ok());
        if let Some(p) = path {
            let back = read_grid_dots(&p).map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(back.len(), dots.len());
            for (a, b) in back.iter().zip(&dots) {
                prop_assert!((a.u_px - b.u_px).abs() <= 1e-4 && (a.d_m - b.d_m).abs() <= 1e-6);
            }
        }
    }

    #[test]
    fn pixel_logs_written_are_read(obs in observations()) {
        let dir = tempfile::tempdir().unwrap();
        let path = written(dir.path(), "l.csv", |o| write_pixel_log(o, &obs));
        prop_assert_eq!(path.is_some(), check_pixel_log(&obs).is_ok());
        if let (Some(p), false) = (path, obs.is_empty()) {
            let mut r = PixelLogReader::open(&p).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let mut n = 0;
            while let Some(o) = r.next_obs().map_err(|e| TestCaseError::fail(e.to_string()))? {
                prop_assert_eq!(o.frame, obs[n].frame);
                prop_assert!((o.u_px - obs[n].u_px).abs() <= 1e-4);
                n += 1;
            }
            prop_assert_eq!(n, obs.len());
        }
    }

    #[test]
    fn rigs_written_are_read(
        rate in 1.0..1e6f64,
        d in 0.01..50.0f64,
        l in 0.01..50.0f64,
        c1 in proptest::array::uniform3(-90.0..90.0f64),
        moved in proptest::option::of(proptest::array::uniform3(-1.0..1.0f64)),
    ) {
        let t = RigToml {
            frame_rate_hz: rate,
            baseline_m: d,
            grid_distance_m: l,
            camera1_in_vortex_m: c1,
            camera1_rig_m: moved,
            camera2_rig_m: moved.map(|m| [m[0] + d, m[1], m[2]]),
        };
        if let Ok(rig) = Rig::from_toml(&t) {
            let back = parse_rig(Path::new("rig.toml"), &rig.to_toml_string())
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert_eq!(back, rig);
        }
    }

    #[test]
    fn dltdv8_xypts_written_are_read(a in observations(), b in observations()) {
        let dir = tempfile::tempdir().unwrap();
        let (pa, pb) = (Path::new("a.csv"), Path::new("b.csv"));
        let logs = [(pa, &a[..]), (pb, &b[..])];
        let Ok(rows) = xypts_rows(logs, PixelConvention::Corner, 1000) else {
            // Refused: a pixel beyond what the reader takes.
            let beyond = |o: &[PixelObs]| o.iter().any(|o| o.u_px.abs().max(o.v_px.abs()) > MAX_PIXEL_COORD_PX - 1.0);
            prop_assert!(beyond(&a) || beyond(&b));
            return Ok(());
        };
        let path = written(dir.path(), "xypts.csv", |o| {
            write_xypts(o.writer(), "pt1", HeaderStyle::Xy, &rows).map_err(std::io::Error::other)
        });
        let path = path.ok_or_else(|| TestCaseError::fail("not written"))?;
        if a.is_empty() && b.is_empty() {
            return Ok(());
        }
        let t = read_xypts(&path, None, DEFAULT_CAMERAS, PixelConvention::Corner)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(t.camera1.len(), a.len());
        prop_assert_eq!(t.camera2.len(), b.len());
        for ((f, p), o) in t.camera1.iter().zip(&a) {
            prop_assert_eq!(*f, o.frame);
            prop_assert!((p[0] - o.u_px).abs() <= 1e-5 && (p[1] - o.v_px).abs() <= 1e-5);
        }
    }
}
