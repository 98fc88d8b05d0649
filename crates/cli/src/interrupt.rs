//! Ctrl-C (SIGINT) and SIGTERM for the long commands: the first signal sets a flag
//! that the trim grid checks between rows and the SQP between iterations, so the run
//! stops cleanly, its temporary files are removed and no output appears; a second
//! signal exits at once (status 130).
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;

static CANCEL: AtomicBool = AtomicBool::new(false);
static INSTALLED: OnceLock<bool> = OnceLock::new();

/// Installs the handler (once) and returns the flag it sets. If no handler can be
/// installed the flag is still returned and signals keep their default action.
pub fn install() -> &'static AtomicBool {
    INSTALLED.get_or_init(|| {
        ctrlc::set_handler(|| {
            if CANCEL.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
            eprintln!("\ntailsit: interrupted; stopping (press Ctrl-C again to exit at once)");
        })
        .is_ok()
    });
    &CANCEL
}

/// Peak resident memory of this process, bytes (Linux `VmHWM`; `None` elsewhere).
pub fn peak_rss_bytes() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}
