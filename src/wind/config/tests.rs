//! Tests of [`super`]: the calibration files, error locations, setters and
//! fuzzing of the TOML and CSV readers.

use super::*;
use crate::wind::to_cylindrical;
use crate::wind::vz_table::VzTable;
use crate::Vec3;
use approx::assert_relative_eq;

fn calibration(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("calibration")
        .join(name)
}

const MINIMAL: &str = "model = \"thesis\"\ncore_radius_m = 0.4\nv_theta_max_mps = 9.7\n";

fn parse(text: &str) -> Result<VortexConfig, WindError> {
    VortexConfig::parse(Path::new("dir/v.toml"), text)
}

/// (line, message) of an error that must name `dir/v.toml`.
fn located(e: WindError) -> (usize, String) {
    let s = e.to_string();
    assert!(s.starts_with("dir/v.toml"), "{s}");
    let line = match e {
        WindError::Parse { line, .. }
        | WindError::Invalid { line, .. }
        | WindError::Table { line, .. } => line,
        WindError::Read { .. } | WindError::Implausible { .. } => 0,
    };
    (line, s)
}

#[test]
fn calibration_files_parse_and_build() {
    for (name, rc, pressure) in [
        ("vortex-vane5.toml", 0.40, PressureModel::Cubic),
        ("vortex-vane1.toml", 0.23, PressureModel::Cyclostrophic),
        ("vortex-vane3.toml", 0.30, PressureModel::Cyclostrophic),
    ] {
        let c = VortexConfig::read(&calibration(name)).unwrap();
        assert_eq!(c.model, ModelKind::Thesis);
        assert_eq!(c.core_radius_m, rc);
        assert_eq!(c.pressure.model, pressure);
        assert_eq!(c.vertical.source, VerticalSource::Continuity);
        let w = c.build().unwrap();
        assert_eq!(w.core_radius_m(), rc);
        let d = w.describe();
        assert!(d[0].contains(name), "{d:?}");
        let v = w.velocity(Vec3::new(rc, 0.0, 0.1), 0.0);
        assert_relative_eq!(
            to_cylindrical(Vec3::new(rc, 0.0, 0.1), v)[1],
            c.v_theta_max_mps,
            max_relative = 1e-12
        );
    }
}

#[test]
fn vane5_file_equals_the_built_in_default() {
    let mut file = VortexConfig::read(&calibration("vortex-vane5.toml")).unwrap();
    let built = VortexConfig::thesis_vane5();
    file.origin = built.origin.clone();
    assert_eq!(file, built);
    assert!(built
        .build()
        .unwrap()
        .describe()
        .iter()
        .any(|l| l.contains("Eq. 3.18")));
}

#[test]
fn unknown_key_names_file_and_line() {
    let (line, s) = located(parse(&format!("{MINIMAL}vmax = 3\n")).unwrap_err());
    assert_eq!(line, 4, "{s}");
    assert!(s.contains("vmax"), "{s}");
    let (line, s) =
        located(parse(&format!("{MINIMAL}[vertical]\nsorce = \"zero\"\n")).unwrap_err());
    assert_eq!(line, 5, "{s}");
}

#[test]
fn missing_key_names_file_and_key() {
    let (line, s) = located(parse("model = \"thesis\"\ncore_radius_m = 0.4\n").unwrap_err());
    assert!(line >= 1, "{s}");
    assert!(s.contains("v_theta_max_mps"), "{s}");
    let (_, s) = located(
        parse(&format!(
            "{MINIMAL}[radial]\nr_over_rc = [1]\nc1 = [1]\nc2 = [1]\n"
        ))
        .unwrap_err(),
    );
    assert!(s.contains("`n`"), "{s}");
}

#[test]
fn bad_values_name_file_line_key_and_value() {
    let (line, s) = located(parse(&MINIMAL.replace("0.4", "-0.4")).unwrap_err());
    assert_eq!(line, 2, "{s}");
    assert!(s.contains("core_radius_m = -0.4"), "{s}");
    let text =
        format!("{MINIMAL}[radial]\nr_over_rc = [1, 2]\nc1 = [1, 1]\nc2 = [1, -2]\nn = [1, 1]\n");
    let (line, s) = located(parse(&text).unwrap_err());
    assert_eq!(line, 7, "{s}");
    assert!(s.contains("radial.c2[1] = -2"), "{s}");
    let text =
        format!("{MINIMAL}[radial]\nr_over_rc = [1, 2]\nc1 = [1]\nc2 = [1, 2]\nn = [1, 1]\n");
    let (line, s) = located(parse(&text).unwrap_err());
    assert_eq!(line, 6, "{s}");
    let (line, s) = located(parse(&MINIMAL.replace("0.4", "\"big\"")).unwrap_err());
    assert_eq!(line, 2, "{s}");
    let (line, s) = located(parse(&MINIMAL.replace("\"thesis\"", "\"tornado\"")).unwrap_err());
    assert_eq!(line, 1, "{s}");
    let (line, s) = located(
        parse(&format!(
            "{MINIMAL}[pressure]\nmodel = \"cubic\"\ncubic = [0, 1, 1, 0]\n"
        ))
        .unwrap_err(),
    );
    assert_eq!(line, 6, "{s}");
    let (line, s) = located(parse(&format!("{MINIMAL}[rankine]\ninflow_per_s = 1\n")).unwrap_err());
    assert_eq!(line, 4, "{s}");
    assert!(s.contains("applies to model"), "{s}");
    let (line, s) =
        located(parse(&format!("{MINIMAL}[vertical]\nsource = \"table\"\n")).unwrap_err());
    assert_eq!(line, 5, "{s}");
    let (_, s) = located(parse(&format!("{MINIMAL}air_density_kgpm3 = nan\n")).unwrap_err());
    assert!(s.contains("air_density_kgpm3"), "{s}");
}

#[test]
fn bad_vz_tables_name_their_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let toml_path = dir.path().join("v.toml");
    let text = format!("{MINIMAL}[vertical]\nsource = \"table\"\ntable = \"vz.csv\"\n");
    let cases = [
        (
            "r_m,z_m,vz_mps\n0,0,0\n0,1,1\n1,0,0\n2,0,0\n2,1,0\n",
            5,
            "hole",
        ),
        (
            "r_m,z_m,vz_mps\n0,0,0\n0,1,1\n1,1,0\n1,0,0\n",
            4,
            "first height",
        ),
        (
            "r_m,z_m,vz_mps\n0,0,0\n0,1,nan\n1,0,0\n1,1,0\n",
            3,
            "finite",
        ),
    ];
    for (csv, want_line, word) in cases {
        std::fs::write(dir.path().join("vz.csv"), csv).unwrap();
        let c = VortexConfig::parse(&toml_path, &text).unwrap();
        let e = c.build().unwrap_err();
        let s = e.to_string();
        assert!(s.contains("vz.csv"), "{s}");
        assert!(
            matches!(e, WindError::Table { line, .. } if line == want_line),
            "{s}"
        );
        assert!(s.contains(word), "{s}");
    }
    std::fs::write(
        dir.path().join("vz.csv"),
        "r_m,z_m,vz_mps\n0,0,1\n0,1,1\n1,0,1\n1,1,1\n",
    )
    .unwrap();
    let w = VortexConfig::parse(&toml_path, &text)
        .unwrap()
        .build()
        .unwrap();
    assert_relative_eq!(w.velocity(Vec3::new(0.5, 0.0, 0.5), 0.0)[2], 1.0);
    assert!(w.describe().iter().any(|l| l.starts_with("Vz: table")));
}

#[test]
fn setters_override_and_are_reported() {
    let mut c = VortexConfig::read(&calibration("vortex-vane1.toml")).unwrap();
    c.set_v_theta_max(7.5);
    c.set_vertical_zero();
    c.set_pressure(PressureModel::Cubic);
    let w = c.build().unwrap();
    let v = w.velocity(Vec3::new(0.23, 0.0, 0.1), 0.0);
    assert_relative_eq!(v[1], 7.5, max_relative = 1e-12);
    assert_eq!(v[2], 0.0);
    assert_relative_eq!(
        w.pressure(Vec3::new(0.5, 0.0, 0.0), 0.0),
        -71.641,
        max_relative = 1e-12
    );
    let d = w.describe();
    assert!(
        d.iter().any(|l| l.starts_with("changed by the caller")),
        "{d:?}"
    );
    c.set_v_theta_max(-1.0);
    let s = c.build().unwrap_err().to_string();
    assert!(s.contains("set by the caller"), "{s}");
    c.set_v_theta_max(7.5);
    c.set_pressure(PressureModel::Cyclostrophic);
    c.set_vertical_continuity();
    assert!(c.build().is_ok());
}

#[test]
fn every_model_builds_from_toml() {
    let texts = [
        "model = \"rankine\"\ncore_radius_m = 0.4\nv_theta_max_mps = 9.7\n[rankine]\ninflow_per_s = 2.0\n",
        "model = \"burgers-rott\"\ncore_radius_m = 0.4\nv_theta_max_mps = 9.7\n[burgers_rott]\ninflow_per_s = 2.0\n",
        "model = \"baker-sterling\"\ncore_radius_m = 0.4\nv_theta_max_mps = 9.7\n[baker_sterling]\nheight_m = 0.15\nswirl = 1.5\n",
        "model = \"thesis\"\ncore_radius_m = 0.4\nv_theta_max_mps = 9.7\n[translation]\nvelocity_mps = [1.0, 0.0]\n",
    ];
    for t in texts {
        let w = parse(t).unwrap().build().unwrap();
        let v = w.velocity(Vec3::new(0.4, 0.0, 0.15), 0.0);
        assert!(v.iter().all(|c| c.is_finite()), "{t}: {v:?}");
    }
    let moving = parse(texts[3]).unwrap().build().unwrap();
    assert_eq!(moving.centre_m(2.0), Vec3::new(2.0, 0.0, 0.0));
    let e = parse("model = \"burgers-rott\"\ncore_radius_m = 0.4\nv_theta_max_mps = 9.7\n")
        .unwrap_err();
    assert!(e.to_string().contains("dir/v.toml:1:"), "{e}");
}

#[test]
fn relative_table_paths_follow_the_toml() {
    let text = format!("{MINIMAL}[vertical]\nsource = \"table\"\ntable = \"vz.csv\"\n");
    let c = parse(&text).unwrap();
    assert_eq!(c.vertical.table, Some(PathBuf::from("dir/vz.csv")));
}

#[test]
fn every_table_spelling_locates_a_bad_value_alike() {
    // The same bad `n` as a `[radial]` table, dotted keys and an inline
    // table, laid out so that the key `n` sits at line 5, column 9 in each.
    let rest = ["r_over_rc = [1, 2]", "c1 = [1, 1]", "c2 = [1, 1]"];
    let table = format!(
        "{MINIMAL}[radial]\n        n = [1, -1]\n{}\n",
        rest.join("\n")
    );
    let dotted = format!(
        "{MINIMAL}# radial\n radial.n = [1, -1]\n{}\n",
        rest.map(|r| format!("radial.{r}")).join("\n")
    );
    let inline = format!(
        "{MINIMAL}# radial\nradial={{n = [1, -1], {}}}\n",
        rest.join(", ")
    );
    for text in [table, dotted, inline] {
        let s = parse(&text).unwrap_err().to_string();
        assert_eq!(
            s, "dir/v.toml:5:9: radial.n[1] = -1: must be finite and >= 0",
            "{text}"
        );
    }
    // Keys keep their position in a table, whatever their indentation; a
    // defaulted key falls back to its table's header; a whole section
    // points at its header.
    let t = format!("{MINIMAL}[pressure]\n  cubic_clamp_m = -1\n");
    let s = parse(&t).unwrap_err().to_string();
    assert!(s.starts_with("dir/v.toml:4:1: pressure.model"), "{s}");
    let t = format!("{MINIMAL}[pressure]\nmodel = \"cubic\"\n  cubic_clamp_m = -1\n");
    let s = parse(&t).unwrap_err().to_string();
    assert!(
        s.starts_with("dir/v.toml:6:3: pressure.cubic_clamp_m"),
        "{s}"
    );
    let t = format!("{MINIMAL}\n[rankine]\ninflow_per_s = 1\n");
    let s = parse(&t).unwrap_err().to_string();
    assert!(s.starts_with("dir/v.toml:5:1: rankine = [rankine]"), "{s}");
    let t = format!("{MINIMAL}rankine.inflow_per_s = 1\n");
    let s = parse(&t).unwrap_err().to_string();
    assert!(s.starts_with("dir/v.toml:4:1: rankine = [rankine]"), "{s}");
}

mod fuzz;

#[test]
fn every_builtin_vortex_parses_and_matches_its_file() {
    use crate::io::builtin::BUILTIN_FILES;
    for f in BUILTIN_FILES
        .iter()
        .filter(|f| f.name.starts_with("vortex-"))
    {
        let built = VortexConfig::parse_builtin(f).unwrap();
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(f.shipped_path);
        let mut from_file = VortexConfig::read(&path).unwrap();
        from_file.origin = built.origin.clone();
        assert_eq!(built, from_file, "{}", f.name);
        assert_eq!(built.source_path(), None);
        assert_eq!(
            built.source().unwrap().to_string(),
            format!("built-in: {}", f.name)
        );
    }
}

#[test]
fn a_builtin_vortex_cannot_name_a_relative_table() {
    static F: crate::io::builtin::BuiltinFile = crate::io::builtin::BuiltinFile {
        name: "vortex-test",
        shipped_path: "calibration/vortex-test.toml",
        what: "test",
        text: "model = \"thesis\"\ncore_radius_m = 0.4\nv_theta_max_mps = 9.7\n[vertical]\nsource = \"table\"\ntable = \"vz.csv\"\n",
    };
    let e = VortexConfig::parse_builtin(&F).unwrap_err().to_string();
    assert!(e.contains("built-in:vortex-test:6:1"), "{e}");
    assert!(e.contains("calibration export"), "{e}");
}
