//! Paths that name an open descriptor of this process: `/dev/stdin`,
//! `/dev/stdout`, `/dev/stderr`, `/dev/fd/N`, `/proc/self/fd/N`,
//! `/proc/thread-self/fd/N` and `/proc/PID/fd/N` with this process's PID.
//!
//! Such a path is a stream, as `-` is: an output is written to the
//! descriptor itself, at its offset and with its flags (`>>` appends), and
//! never replaced by a new file; an input is read from it once. Following
//! the path instead (it is a link to whatever the descriptor has open) would
//! rename a new file over the shell's `>>` target, or fail on a pipe.
//! No thesis equation.

use std::path::Path;

/// The descriptor `path` names, when it names one (spelled as above; links
/// to these are found by [`super::output::resolve_target`], which tries
/// every hop).
pub fn descriptor_number(path: &Path) -> Option<i32> {
    let text = path.to_str()?;
    match text {
        "/dev/stdin" => return Some(0),
        "/dev/stdout" => return Some(1),
        "/dev/stderr" => return Some(2),
        _ => {}
    }
    let number = text
        .strip_prefix("/dev/fd/")
        .or_else(|| text.strip_prefix("/proc/self/fd/"))
        .or_else(|| text.strip_prefix("/proc/thread-self/fd/"))
        .or_else(|| {
            let rest = text.strip_prefix("/proc/")?;
            let (pid, fd) = rest.split_once("/fd/")?;
            (pid.parse::<u32>().ok()? == std::process::id()).then_some(fd)
        })?;
    if number.is_empty() || !number.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    number.parse().ok()
}

/// True when this process has descriptor `fd` open.
pub fn is_open(fd: i32) -> bool {
    std::fs::metadata(format!("/dev/fd/{fd}")).is_ok()
}

/// A new handle on open descriptor `fd` (a duplicate: same file, offset and
/// flags), or `None` when it is not open.
#[cfg(unix)]
pub fn duplicate(fd: i32) -> Option<std::io::Result<std::fs::File>> {
    use std::os::fd::BorrowedFd;
    if !is_open(fd) {
        return None;
    }
    // SAFETY: `fd` was just seen open, and nothing in this process closes
    // descriptors it did not open; the borrow lasts only for the duplicate.
    let borrowed = unsafe { BorrowedFd::borrow_raw(fd) };
    Some(borrowed.try_clone_to_owned().map(std::fs::File::from))
}

/// Without Unix descriptors there is nothing to duplicate.
#[cfg(not(unix))]
pub fn duplicate(_fd: i32) -> Option<std::io::Result<std::fs::File>> {
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn descriptor_spellings_are_recognised() {
        let pid = std::process::id();
        for (p, n) in [
            ("/dev/stdout".to_string(), Some(1)),
            ("/dev/stdin".into(), Some(0)),
            ("/dev/fd/7".into(), Some(7)),
            ("/proc/self/fd/12".into(), Some(12)),
            ("/proc/thread-self/fd/3".into(), Some(3)),
            (format!("/proc/{pid}/fd/4"), Some(4)),
            (format!("/proc/{}/fd/4", pid + 1), None),
            ("/dev/fd/".into(), None),
            ("/dev/fd/1x".into(), None),
            ("/dev/null".into(), None),
            ("out/dev/fd/1".into(), None),
        ] {
            assert_eq!(descriptor_number(Path::new(&p)), n, "{p}");
        }
    }
}
