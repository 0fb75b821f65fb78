//! The terminal side of a long ray-traced render: a progress bar with an estimate of the time
//! left (on stderr, only when it is a terminal, and not with `-q`), and Ctrl-C, which asks the
//! render to stop after the batch in flight so that the samples so far are written.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// The flag Ctrl-C (SIGINT) sets, with the handler installed on first use. A second Ctrl-C
/// while the first waits for its batch ends the process at once, with the same status 130.
pub fn interrupt_flag() -> &'static AtomicBool {
    static INSTALLED: std::sync::Once = std::sync::Once::new();
    INSTALLED.call_once(|| {
        let handler = || {
            if INTERRUPTED.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
        };
        // A process that cannot take the handler still renders; Ctrl-C then kills it as usual.
        if let Err(e) = ctrlc::set_handler(handler) {
            crate::verbose!("no Ctrl-C handler ({e}): an interrupt ends the render without writing it");
        }
    });
    &INTERRUPTED
}

/// A bar over the samples per pixel: done / asked, elapsed, time left. Hidden with `quiet`, and
/// by indicatif itself when stderr is not a terminal (a pipe, a file, a test).
pub fn bar(spp: u32, quiet: bool, time_limit: Option<Duration>) -> ProgressBar {
    let target = if quiet { ProgressDrawTarget::hidden() } else { ProgressDrawTarget::stderr() };
    let bar = ProgressBar::with_draw_target(Some(spp as u64), target);
    let template = "{elapsed_precise} [{wide_bar}] {pos}/{len} spp, about {eta} left{msg}";
    bar.set_style(ProgressStyle::with_template(template).expect("a valid template").progress_chars("=> "));
    if let Some(limit) = time_limit {
        bar.set_message(format!(" (time limit {})", seconds(limit)));
    }
    bar
}

/// `12 s`, `1.5 s`: a duration as the user wrote it.
pub fn seconds(d: Duration) -> String {
    format!("{} s", d.as_secs_f64())
}
