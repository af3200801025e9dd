//! Monitor plugins: each runs in its own monitor worker and is polled over its protocol.

use crate::run::protocol::MonitorReply;
use std::io::{BufRead, BufReader, Write};
use std::os::fd::AsRawFd;
use std::path::Path;
use std::process::{ChildStdin, ChildStdout};
use std::time::Duration;

use crate::run::monitor::sources::{Source, Values};

/// How long a monitor plugin may take to answer one poll before it is stopped.
pub(crate) const PLUGIN_POLL_LIMIT: Duration = Duration::from_secs(1);

/// A monitor plugin, polled in a process of its own (`host worker --monitor`), so that a
/// plugin that crashes or hangs costs its samples and nothing else.
pub(crate) struct Plugin {
    group: crate::run::process::Group,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
    channels: Vec<String>,
    /// Why the worker was stopped, once it was.
    dead: Option<String>,
}

impl Plugin {
    pub(crate) fn spawn(
        file: &Path,
        stderr_log: &Path,
        sandbox: Option<(&crate::run::sandbox::Policy, &Path)>,
    ) -> Result<Plugin, String> {
        let fail = |e: std::io::Error| format!("cannot start its worker: {e}");
        let policy = sandbox.map(|(p, temp)| p.with(file, &[temp]));
        let mut cmd = crate::run::process::child::worker_command(
            stderr_log,
            policy.as_ref(),
            sandbox.map(|s| s.1),
        )
        .map_err(fail)?;
        cmd.arg("--monitor").arg("--plugin-file").arg(file);
        let spawned = crate::run::process::Group::spawn(&mut cmd).map_err(fail)?;
        let stdin = spawned.stdin.expect("piped stdin");
        let stdout = BufReader::new(spawned.stdout.expect("piped stdout"));
        let mut plugin = Plugin {
            group: spawned.group,
            stdin,
            stdout,
            channels: Vec::new(),
            dead: None,
        };
        // Loading may take longer than a poll: allow 10 s.
        match plugin.read(Duration::from_secs(10))? {
            MonitorReply::Ready { channels } => plugin.channels = channels,
            MonitorReply::Failed { message } => return Err(message),
            other => return Err(format!("unexpected first answer: {other:?}")),
        }
        Ok(plugin)
    }

    /// Reads one answer, waiting at most `limit`; the worker is stopped on failure.
    fn read(&mut self, limit: Duration) -> Result<MonitorReply, String> {
        let mut pfd = libc::pollfd {
            fd: self.stdout.get_ref().as_raw_fd(),
            events: libc::POLLIN,
            revents: 0,
        };
        // Answers are single lines, so nothing is left in the buffer between them.
        if self.stdout.buffer().is_empty() {
            // SAFETY: one valid pollfd for the duration of the call.
            let n = unsafe { libc::poll(&mut pfd, 1, limit.as_millis() as libc::c_int) };
            if n == 0 {
                return Err(self.stop(&format!("did not answer within {} ms", limit.as_millis())));
            }
        }
        let mut line = String::new();
        match self.stdout.read_line(&mut line) {
            Ok(0) | Err(_) => Err(self.stop("its worker died")),
            Ok(_) => serde_json::from_str(&line)
                .map_err(|_| self.stop(&format!("garbled answer: {}", line.trim()))),
        }
    }

    /// Kills the worker; returns `why` with how it ended.
    fn stop(&mut self, why: &str) -> String {
        std::thread::sleep(Duration::from_millis(20));
        let ended = match self.group.state() {
            crate::run::process::State::Exited(status) => {
                Some(crate::run::process::child::status_from_exit(status))
            }
            crate::run::process::State::Stopped(sig) => Some(crate::measure::Status::Stopped(
                crate::run::process::signal_name(sig),
            )),
            crate::run::process::State::Running => None,
        };
        self.group.kill();
        let why = match ended {
            Some(status) => format!("{why} ({status})"),
            None => why.to_string(),
        };
        self.dead = Some(why.clone());
        why
    }

    fn poll(&mut self) -> Result<Values, String> {
        if let Some(why) = &self.dead {
            return Err(why.clone());
        }
        if self.stdin.write_all(b"poll\n").is_err() || self.stdin.flush().is_err() {
            return Err(self.stop("its worker died"));
        }
        match self.read(PLUGIN_POLL_LIMIT)? {
            MonitorReply::Samples { values } => {
                // Channel order as declared, so the CSV columns line up.
                let mut ordered: Values = Vec::with_capacity(values.len());
                for c in &self.channels {
                    ordered.extend(values.iter().filter(|v| &v.0 == c).cloned());
                }
                ordered.extend(values.into_iter().filter(|v| !self.channels.contains(&v.0)));
                Ok(ordered)
            }
            MonitorReply::Error { message } => Err(self.stop(&format!("poll failed: {message}"))),
            other => Err(self.stop(&format!("unexpected answer: {other:?}"))),
        }
    }
}

impl Source for Plugin {
    fn begin(&mut self) {
        // Rates are measured from the previous poll: take one now, so the first sample of a
        // job does not span the gap since the last job. Its failure shows in the next poll.
        let _ = self.poll();
    }

    fn sample(&mut self, _pid: u32) -> Result<Values, String> {
        self.poll()
    }
}
