//! The command's progress bars on stderr: the library reports finished
//! ensemble members through `debristrack::sim::Progress`, and a bar per
//! ensemble is drawn here, only when stderr is a terminal (and the command
//! is not `--quiet`).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;

/// Bars of ensemble members, one per ensemble, or none.
pub struct MemberBar {
    show: bool,
    bar: Mutex<Option<ProgressBar>>,
}

impl MemberBar {
    /// Bars drawn on stderr when `show` and stderr is a terminal.
    pub fn new(show: bool) -> Self {
        MemberBar {
            show: show && std::io::stderr().is_terminal(),
            bar: Mutex::new(None),
        }
    }

    /// Member `done` of `total` of the current ensemble has finished; its
    /// bar goes at the last, and the next ensemble starts a new one.
    pub fn advance(&self, done: usize, total: usize) {
        if !self.show {
            return;
        }
        let mut slot = self.bar.lock().unwrap_or_else(|e| e.into_inner());
        let bar = slot.get_or_insert_with(|| {
            let bar =
                ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "{bar:40} {pos}/{len} members  {elapsed_precise}  eta {eta}",
            ) {
                bar.set_style(style);
            }
            bar
        });
        bar.set_position(done as u64);
        if done >= total {
            bar.finish_and_clear();
            *slot = None;
        }
    }
}

/// Runs shorter than this many frames draw no bar.
const PROGRESS_MIN_FRAMES: usize = 30;

/// A bar of `len` frames named `prefix`, drawn on stderr when it is a
/// terminal and the run is long enough to watch.
pub fn frame_bar(len: usize, prefix: &'static str) -> ProgressBar {
    if !std::io::stderr().is_terminal() || len < PROGRESS_MIN_FRAMES {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} frames ({eta})")
    {
        bar.set_style(style);
    }
    bar.set_prefix(prefix);
    bar
}
