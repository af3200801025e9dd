//! The runner's handle on a live worker process: its group, its stdin, and its replies read
//! on a thread of their own.

use crate::measure::Status;
use crate::run::process::child::{status_from_exit, worker_command};
use crate::run::process::Group;
use crate::run::protocol::{Reply, Request};
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::Path;
use std::process::ChildStdin;
use std::sync::mpsc::{self, Receiver};
use std::time::Duration;

/// A line from a worker, or the end of its output.
#[expect(
    clippy::large_enum_variant,
    reason = "one per line of a worker's output, moved once through a channel"
)]
pub(super) enum Line {
    Reply(Reply),
    Garbled(String),
    Closed,
}

/// A live worker process.
pub(super) struct Worker {
    pub(super) group: Group,
    pub(super) stdin: BufWriter<ChildStdin>,
    pub(super) replies: Receiver<Line>,
}

impl Worker {
    pub(super) fn spawn(
        plugin: &Path,
        stderr_log: &Path,
        policy: Option<&crate::run::sandbox::Policy>,
        temp: Option<&Path>,
    ) -> std::io::Result<Worker> {
        let mut cmd = worker_command(stderr_log, policy, temp)?;
        cmd.arg("--plugin-file").arg(plugin);
        let spawned = Group::spawn(&mut cmd)?;
        let stdout = spawned.stdout.expect("piped stdout");
        let stdin = BufWriter::new(spawned.stdin.expect("piped stdin"));
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines() {
                let Ok(line) = line else { break };
                let msg = match serde_json::from_str::<Reply>(&line) {
                    Ok(r) => Line::Reply(r),
                    Err(_) => Line::Garbled(line),
                };
                if tx.send(msg).is_err() {
                    return;
                }
            }
            let _ = tx.send(Line::Closed);
        });
        Ok(Worker {
            group: spawned.group,
            stdin,
            replies: rx,
        })
    }

    pub(super) fn send(&mut self, request: &Request) -> std::io::Result<()> {
        serde_json::to_writer(&mut self.stdin, request)?;
        self.stdin.write_all(b"\n")?;
        self.stdin.flush()
    }

    /// Kills the worker's whole group and reaps it.
    pub(super) fn kill(mut self) {
        self.group.kill();
    }

    /// The status of a worker whose channel closed or that exited, giving it a moment to exit;
    /// everything it started is killed.
    pub(super) fn reap(mut self) -> Status {
        let status = self.group.wait_exit(Duration::from_secs(5));
        self.group.kill();
        match status {
            Some(status) => status_from_exit(status),
            None => Status::Error("worker closed its channel but did not exit".into()),
        }
    }
}
