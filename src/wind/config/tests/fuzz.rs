//! Fuzzing of the vortex TOML and Vz CSV readers: random input never panics.

use super::*;
use proptest::prelude::*;

fn value() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("0.4".to_string()),
        Just("-1".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("1e308".to_string()),
        Just("0".to_string()),
        Just("\"thesis\"".to_string()),
        Just("\"cubic\"".to_string()),
        Just("\"table\"".to_string()),
        Just("\"zero\"".to_string()),
        Just("[1, 2, 3, 4]".to_string()),
        Just("[0.0, 0.0]".to_string()),
        Just("[]".to_string()),
        Just("true".to_string()),
        any::<f64>().prop_map(|v| format!("{v:?}")),
        "[a-z\"\\[\\]0-9., -]{0,12}",
    ]
}

fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("model"),
        Just("core_radius_m"),
        Just("v_theta_max_mps"),
        Just("swirl_ratio"),
        Just("air_density_kgpm3"),
        Just("r_over_rc"),
        Just("c1"),
        Just("c2"),
        Just("n"),
        Just("source"),
        Just("table"),
        Just("cubic"),
        Just("cubic_clamp_m"),
        Just("inflow_per_s"),
        Just("height_m"),
        Just("swirl"),
        Just("velocity_mps"),
        Just("start_m"),
        Just("[radial]"),
        Just("[vertical]"),
        Just("[pressure]"),
        Just("[rankine]"),
        Just("[burgers_rott]"),
        Just("[baker_sterling]"),
        Just("[translation]"),
        Just("bogus"),
    ]
    .prop_map(str::to_string)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(text in "\\PC{0,300}") {
        let _ = parse(&text);
    }

    #[test]
    fn random_key_values_never_panic(pairs in prop::collection::vec((key(), value()), 0..14)) {
        let mut text = String::from(MINIMAL);
        for (k, v) in pairs {
            if k.starts_with('[') {
                text.push_str(&format!("{k}\n"));
            } else {
                text.push_str(&format!("{k} = {v}\n"));
            }
        }
        if let Ok(c) = parse(&text) {
            let _ = c.build().map(|w| w.velocity(crate::Vec3::new(0.3, 0.1, 0.2), 0.0));
        }
    }

    #[test]
    fn random_csv_never_panics(
        rows in prop::collection::vec(
            prop::collection::vec(
                prop_oneof![
                    Just("0".to_string()),
                    Just("1".to_string()),
                    Just("0.5".to_string()),
                    Just("-1".to_string()),
                    Just("nan".to_string()),
                    Just("".to_string()),
                    "[0-9.eE+-]{0,6}",
                    "\\PC{0,4}",
                ],
                0..5,
            ),
            0..12,
        ),
        header in prop::bool::ANY,
    ) {
        let mut text = if header { String::from("r_m,z_m,vz_mps\n") } else { String::new() };
        for r in rows {
            text.push_str(&r.join(","));
            text.push('\n');
        }
        if let Ok(t) = VzTable::parse(Path::new("vz.csv"), &text) {
            let _ = t.vz(0.3, 0.2);
            let _ = t.vz(-5.0, 1e9);
        }
    }
}
