//! Every parser gets random bytes and random CSV shapes: it must return an
//! error (or, for the rare valid input, a value), never panic.

use debristrack::gridmap::grid_csv::parse_grid_dots;
use debristrack::gridmap::{GridDot, GridMapper, MapMode};
use debristrack::pixel_log::PixelLogReader;
use debristrack::rig::file::parse_rig;
use debristrack::track::track_csv::parse_track_points_from;
use proptest::prelude::*;
use std::io::BufReader;
use std::path::Path;

fn drain_log(bytes: &[u8]) -> Result<usize, String> {
    let mut r = PixelLogReader::from_reader(Path::new("fuzz.csv"), BufReader::new(bytes))
        .map_err(|e| e.to_string())?;
    let mut n = 0;
    while r.next_obs().map_err(|e| e.to_string())?.is_some() {
        n += 1;
    }
    Ok(n)
}

fn field() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|v| v.to_string()),
        (-1000i64..1000).prop_map(|v| v.to_string()),
        Just("NaN".to_string()),
        Just("inf".to_string()),
        Just(String::new()),
        "[a-z0-9.+-]{0,6}",
    ]
}

fn csv_shape(header: &'static str) -> impl Strategy<Value = String> {
    (
        prop_oneof![Just(header.to_string()), "[a-z_,]{0,20}"],
        prop::collection::vec(prop::collection::vec(field(), 0..6), 0..12),
    )
        .prop_map(|(h, rows)| {
            let mut s = h + "\n";
            for r in rows {
                s.push_str(&r.join(","));
                s.push('\n');
            }
            s
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let p = Path::new("fuzz");
        let _ = parse_grid_dots(p, BufReader::new(&bytes[..]));
        let _ = drain_log(&bytes);
        let _ = parse_track_points_from(p, BufReader::new(&bytes[..]));
        let text = String::from_utf8_lossy(&bytes);
        prop_assert!(parse_rig(p, &text).is_err());
    }

    #[test]
    fn random_grid_csv_shapes_never_panic(s in csv_shape("d_m,h_m,u_px,v_px")) {
        if let Ok(dots) = parse_grid_dots(Path::new("g.csv"), BufReader::new(s.as_bytes())) {
            if let Ok(m) = GridMapper::build(&dots) {
                let _ = m.map(MapMode::Local, 1.0, 2.0);
            }
        }
    }

    #[test]
    fn random_log_shapes_never_panic(s in csv_shape("frame,u_px,v_px")) {
        let _ = drain_log(s.as_bytes());
    }

    #[test]
    fn random_track_shapes_never_panic(s in csv_shape("time_s,x_m,y_m,z_m")) {
        let _ = parse_track_points_from(Path::new("t.csv"), BufReader::new(s.as_bytes()));
    }

    #[test]
    fn broken_rows_are_errors(
        good in 1usize..5,
        bad in prop_oneof![Just("1,2"), Just("1,2,3,4"), Just("1,x,3"), Just("1,NaN,3"), Just("1.5,2,3")],
    ) {
        let mut s = String::from("frame,u_px,v_px\n");
        for f in 0..good {
            s.push_str(&format!("{f},1.0,2.0\n"));
        }
        s.push_str(bad);
        s.push('\n');
        prop_assert!(drain_log(s.as_bytes()).is_err());
    }

    #[test]
    fn random_rig_toml_is_rejected_or_valid(
        keys in prop::collection::vec(
            (prop_oneof![
                Just("frame_rate_hz"), Just("baseline_m"), Just("grid_distance_m"),
                Just("camera1_in_vortex_m"), Just("camera2_rig_m"), Just("lens")
            ], field()),
            0..7)
    ) {
        let text: String = keys.iter().map(|(k, v)| format!("{k} = {v}\n")).collect();
        if let Ok(rig) = parse_rig(Path::new("r.toml"), &text) {
            prop_assert!(rig.baseline_m > 0.0 && rig.frame_rate_hz > 0.0);
        }
    }

    #[test]
    fn random_dot_sets_never_panic(
        dots in prop::collection::vec((-5i32..5, -5i32..5, any::<f64>(), any::<f64>()), 0..30)
    ) {
        let dots: Vec<GridDot> = dots
            .into_iter()
            .map(|(i, j, u, v)| GridDot { d_m: f64::from(i) * 0.1, h_m: f64::from(j) * 0.1, u_px: u, v_px: v })
            .collect();
        if let Ok(m) = GridMapper::build(&dots) {
            let _ = m.map(MapMode::Local, 0.0, 0.0);
            let _ = m.report();
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn case_and_vortex_toml_never_panic(
        keys in prop::collection::vec(
            (prop_oneof![
                Just("kind"), Just("diameter"), Just("mass"), Just("length"), Just("r0"), Just("h0"),
                Just("model"), Just("core_radius_m"), Just("v_theta_max_mps"), Just("swirl_ratio")
            ], prop_oneof![field(), Just("\"sphere\"".to_string()), Just("\"25.4mm\"".to_string()), Just("\"thesis\"".to_string())]),
            0..8),
        sections in any::<bool>(),
    ) {
        let body: String = keys.iter().map(|(k, v)| format!("{k} = {v}\n")).collect();
        let text = if sections { format!("[object]\n{body}[start]\n{body}") } else { body };
        let _ = debristrack::object::case_toml::parse_case(Path::new("c.toml"), &text);
        if let Ok(v) = debristrack::wind::VortexConfig::parse(Path::new("v.toml"), &text) {
            let _ = v.build();
        }
    }

    #[test]
    fn hang_tables_never_panic(s in csv_shape("diameter_mm,mass_g,swirl_ratio,v_theta_max_mps,h_mm,string_length_mm")) {
        let _ = debristrack::equilibrium::table::parse_hang_table(Path::new("h.csv"), BufReader::new(s.as_bytes()));
    }
}
