//! Spawning a child: the `host worker` command line (sandbox, temp folder, address-space
//! layout), what its exit and its stderr say about its death, and its resident memory.

use crate::measure::Status;
use std::fs::File;
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::{Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
/// Resident set size of a process in bytes, from `/proc/<pid>/statm`.
pub fn resident_bytes(pid: u32) -> Option<u64> {
    let text = std::fs::read_to_string(format!("/proc/{pid}/statm")).ok()?;
    let pages: u64 = text.split_whitespace().nth(1)?.parse().ok()?;
    // SAFETY: sysconf has no preconditions.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    Some(pages * page.max(1) as u64)
}

/// What a dead worker's stderr says about its death: a panic message (Rust's, or a C++
/// exception's `what()`), or a failed allocation. `how` says how it died, for the message.
pub fn death_note(stderr: &str, how: &str) -> Option<Status> {
    if stderr.contains("memory allocation of") {
        return Some(Status::OutOfMemory);
    }
    let panicked = |msg: String| {
        let msg = if msg.is_empty() {
            "no message".to_string()
        } else {
            msg
        };
        Some(Status::Panicked(format!(
            "{msg} (uncaught: the worker {how})"
        )))
    };
    let mut lines = stderr.lines();
    while let Some(line) = lines.next() {
        // Rust before 1.73 wrote the message on the same line: panicked at 'msg', file:l:c.
        if let Some(rest) = line.split("panicked at '").nth(1) {
            let msg = rest.rsplit_once("', ").map_or(rest, |(m, _)| m);
            return panicked(msg.to_string());
        }
        if line.contains("panicked at") {
            let msg: Vec<&str> = lines
                .by_ref()
                .take_while(|l| {
                    !l.starts_with("note:")
                        && !l.starts_with("stack backtrace")
                        && !l.contains("panicked at")
                })
                .collect();
            return panicked(msg.join(" ").trim().to_string());
        }
        // libstdc++: "terminate called after throwing an instance of 'T'" then "  what():  m".
        if let Some(rest) = line.strip_prefix("terminate called after throwing an instance of ") {
            let ty = rest.trim().trim_matches('\'');
            let what = lines
                .next()
                .and_then(|l| l.trim().strip_prefix("what():"))
                .map(|w| w.trim().to_string());
            return panicked(match what {
                Some(w) => format!("C++ exception {ty}: {w}"),
                None => format!("C++ exception {ty}"),
            });
        }
    }
    None
}

/// The status of a worker that ended on its own.
pub fn status_from_exit(status: ExitStatus) -> Status {
    match (status.signal(), status.code()) {
        (Some(libc::SIGABRT), _) => Status::Aborted,
        (Some(sig), _) => Status::Crashed(crate::run::process::signal_name(sig)),
        (None, Some(code)) => Status::Exited(code),
        (None, None) => Status::Crashed("unknown".into()),
    }
}

/// A `host worker` command: stdin and stdout piped, stderr appended to `stderr_log`, and
/// with `policy` the sandbox it must enter first. Spawn it with
/// [`Group::spawn`](crate::run::process::Group::spawn): a process group of its own that dies with
/// the host.
pub fn worker_command(
    stderr_log: &Path,
    policy: Option<&crate::run::sandbox::Policy>,
    temp: Option<&Path>,
) -> std::io::Result<Command> {
    let log = File::options().create(true).append(true).open(stderr_log)?;
    let mut cmd = Command::new(std::env::current_exe()?);
    cmd.arg("worker")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::from(log));
    if let Some(p) = policy {
        cmd.arg("--sandbox").arg(serde_json::to_string(p)?);
    }
    if let Some(t) = temp {
        cmd.env("TMPDIR", t);
    }
    if !randomize_layout() {
        use std::os::unix::process::CommandExt;
        // SAFETY: personality is async-signal-safe; it only sets the flag the exec reads.
        unsafe {
            cmd.pre_exec(|| {
                let current = libc::personality(0xffff_ffff);
                if current != -1 {
                    libc::personality((current | libc::ADDR_NO_RANDOMIZE) as libc::c_ulong);
                }
                Ok(())
            });
        }
    }
    Ok(cmd)
}

static RANDOMIZE_LAYOUT: AtomicBool = AtomicBool::new(false);

/// Keeps address-space randomization on in workers (`--randomize-layout`). Off by default:
/// where the heap and libraries land changes a plugin's speed by up to 1.5x from one worker
/// process to the next (lyon tessellating the tiger: 1.93 to 3.01 ms over four identical
/// runs with it, 1.94 to 1.98 ms without), which no confidence interval of one run can see.
pub fn set_randomize_layout(on: bool) {
    RANDOMIZE_LAYOUT.store(on, Ordering::SeqCst);
}

fn randomize_layout() -> bool {
    RANDOMIZE_LAYOUT.load(Ordering::SeqCst)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn death_notes_read_rust_panics_and_cpp_exceptions() {
        let rust = "warning: x\nthread 'main' panicked at src/lib.rs:3:5:\nboom in prepare\nnote: run with `RUST_BACKTRACE=1`\n";
        assert_eq!(
            death_note(rust, "exited 1"),
            Some(Status::Panicked(
                "boom in prepare (uncaught: the worker exited 1)".into()
            ))
        );
        let cpp = "terminate called after throwing an instance of 'std::runtime_error'\n  what():  no canvas\n";
        assert_eq!(
            death_note(cpp, "aborted"),
            Some(Status::Panicked(
                "C++ exception std::runtime_error: no canvas (uncaught: the worker aborted)".into()
            ))
        );
        let old_rust = "thread '<unnamed>' panicked at 'assertion failed: width > 0', src/a.rs:216:9\nstack backtrace:\n";
        assert_eq!(
            death_note(old_rust, "exited 1"),
            Some(Status::Panicked(
                "assertion failed: width > 0 (uncaught: the worker exited 1)".into()
            ))
        );
        assert_eq!(death_note("all quiet\n", "aborted"), None);
    }
}
