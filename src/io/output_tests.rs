//! Tests of [`super`]: atomic files, special files, links and modes.

use super::*;

#[test]
fn unfinished_output_leaves_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out.csv");
    {
        let mut out = Output::create(Some(&target)).unwrap();
        writeln!(out.writer(), "partial").unwrap();
    }
    assert!(!target.exists());
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    let mut out = Output::create(Some(&target)).unwrap();
    writeln!(out.writer(), "whole").unwrap();
    out.finish().unwrap();
    assert_eq!(fs::read_to_string(&target).unwrap(), "whole\n");
}

#[cfg(unix)]
#[test]
fn a_replaced_file_keeps_its_mode_and_a_new_one_is_0644() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let old = dir.path().join("secret.csv");
    fs::write(&old, "old").unwrap();
    fs::set_permissions(&old, fs::Permissions::from_mode(0o600)).unwrap();
    let mut out = Output::create(Some(&old)).unwrap();
    write!(out.writer(), "new").unwrap();
    out.finish().unwrap();
    assert_eq!(fs::read_to_string(&old).unwrap(), "new");
    assert_eq!(
        fs::metadata(&old).unwrap().permissions().mode() & 0o777,
        0o600
    );
    let fresh = dir.path().join("fresh.csv");
    let out = Output::create(Some(&fresh)).unwrap();
    out.finish().unwrap();
    assert_eq!(
        fs::metadata(&fresh).unwrap().permissions().mode() & 0o777,
        0o644
    );
}

#[cfg(unix)]
#[test]
fn a_symlink_is_followed_and_kept() {
    let dir = tempfile::tempdir().unwrap();
    let real = dir.path().join("real.csv");
    fs::write(&real, "old").unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink("real.csv", &link).unwrap();
    let mut out = Output::create(Some(&link)).unwrap();
    write!(out.writer(), "new").unwrap();
    out.finish().unwrap();
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(fs::read_to_string(&real).unwrap(), "new");
    // A dangling link gets its file made.
    let dangling = dir.path().join("dangling.csv");
    std::os::unix::fs::symlink("made.csv", &dangling).unwrap();
    Output::create(Some(&dangling)).unwrap().finish().unwrap();
    assert!(dir.path().join("made.csv").is_file());
    // A loop is refused.
    let a = dir.path().join("a");
    std::os::unix::fs::symlink("b", &a).unwrap();
    std::os::unix::fs::symlink("a", dir.path().join("b")).unwrap();
    assert!(matches!(
        Output::create(Some(&a)),
        Err(OutputError::SymlinkLoop { .. })
    ));
}

#[cfg(unix)]
#[test]
fn special_files_are_written_in_place() {
    let out = Output::create(Some(Path::new("/dev/null"))).unwrap();
    assert!(matches!(out, Output::Special { .. }));
    out.finish().unwrap();
    assert!(!fs::metadata("/dev/null").unwrap().is_file());
    if Path::new("/dev/full").exists() {
        let mut out = Output::create(Some(Path::new("/dev/full"))).unwrap();
        let wrote = out.writer().write_all(&[b'x'; 100]);
        assert!(wrote.is_ok(), "buffered");
        let e = out.finish().expect_err("a full device fails on flush");
        assert!(!e.is_usage(), "{e}");
    }
}

#[test]
fn a_directory_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let e = Output::create(Some(dir.path())).err().unwrap();
    assert!(matches!(e, OutputError::IsDirectory { .. }) && e.is_usage());
}
