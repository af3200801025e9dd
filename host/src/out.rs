//! Standard output that survives a closed pipe: `host scenes | head` stops printing when the
//! reader goes away instead of panicking, and `host run | head` stops the run as Ctrl-C does
//! (the flags given to [`on_close`] are raised): its folder says `interrupted` and
//! `--resume` finishes it. Use [`outln!`](crate::outln),
//! [`out!`](crate::out!) and [`errln!`](crate::errln) instead of `println!`, `print!` and
//! `eprintln!`.

use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

static CLOSED: AtomicBool = AtomicBool::new(false);
static ERR_CLOSED: AtomicBool = AtomicBool::new(false);
static ON_CLOSE: std::sync::Mutex<Vec<Arc<AtomicBool>>> = std::sync::Mutex::new(Vec::new());

static VERBOSITY: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(1);

/// How much the host says while it works: `-q` 0 (no progress, no notes), 1 (progress: a bar
/// on a terminal, one line per finished job on stdout when it is not one), `-v` 2 (the job
/// lines on a terminal too).
pub fn set_verbosity(level: u8) {
    VERBOSITY.store(level, Ordering::Relaxed);
}

/// Whether `-q` was given.
pub fn quiet() -> bool {
    VERBOSITY.load(Ordering::Relaxed) == 0
}

/// Whether `-v` was given.
pub fn verbose() -> bool {
    VERBOSITY.load(Ordering::Relaxed) >= 2
}

/// Raises `flag` when standard output or error is found closed (at once if it already is).
pub fn on_close(flag: Arc<AtomicBool>) {
    if closed() || ERR_CLOSED.load(Ordering::Relaxed) {
        flag.store(true, Ordering::SeqCst);
    }
    ON_CLOSE
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(flag);
}

fn raise() {
    for f in ON_CLOSE.lock().unwrap_or_else(|e| e.into_inner()).iter() {
        f.store(true, Ordering::SeqCst);
    }
}

/// Writes `args` to standard output; after the first failed write (the reader closed the
/// pipe) nothing more is written.
pub fn write(args: std::fmt::Arguments<'_>) {
    if CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut out = std::io::stdout().lock();
    if out.write_fmt(args).and_then(|()| out.flush()).is_err() {
        CLOSED.store(true, Ordering::Relaxed);
        raise();
    }
}

/// Writes `args` to standard error, likewise (`host run 2>&1 | head`).
pub fn write_err(args: std::fmt::Arguments<'_>) {
    if ERR_CLOSED.load(Ordering::Relaxed) {
        return;
    }
    let mut err = std::io::stderr().lock();
    if err.write_fmt(args).is_err() {
        ERR_CLOSED.store(true, Ordering::Relaxed);
        raise();
    }
}

/// Whether a write to standard output failed (its reader is gone).
pub fn closed() -> bool {
    CLOSED.load(Ordering::Relaxed)
}

/// Whether a write to standard output or standard error failed.
pub fn any_closed() -> bool {
    closed() || ERR_CLOSED.load(Ordering::Relaxed)
}

/// `println!` that stops quietly when standard output is closed.
#[macro_export]
macro_rules! outln {
    () => {
        $crate::out::write(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::out::write(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `print!` that stops quietly when standard output is closed.
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::out::write(format_args!($($arg)*))
    };
}

/// A note on standard error (`host: sandbox: on ...`): what the host is doing, not an error;
/// `-q` silences it.
#[macro_export]
macro_rules! noteln {
    ($($arg:tt)*) => {
        if !$crate::out::quiet() {
            $crate::out::write_err(format_args!("{}\n", format_args!($($arg)*)))
        }
    };
}

/// `eprintln!` that stops quietly when standard error is closed.
#[macro_export]
macro_rules! errln {
    ($($arg:tt)*) => {
        $crate::out::write_err(format_args!("{}\n", format_args!($($arg)*)))
    };
}
