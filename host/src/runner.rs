//! The runner: hands jobs to one worker process per plugin, enforces the per-job time limit,
//! turns deaths into statuses, restarts workers, and reports every row as it is final.

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::io::{Read, Seek, SeekFrom};
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::Arc;
use std::time::{Duration, Instant};

use vgpu_plugin_api::InitOptions;

use crate::event::{Event, Reporter};
use crate::load::LoadedPlugin;
use crate::measure::{Row, Status};
use crate::plan::{Job, JobKind, SceneEntry};
use crate::protocol::{RenderJob, Reply, Request, SampleCounts, Samples, Stage, TessJob};

/// Options of a run's execution.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Sample counts.
    pub samples: SampleCounts,
    /// Wall-clock limit of one job, worker start included.
    pub timeout: Duration,
    /// Options passed to each renderer's `init`.
    pub init: InitOptions,
    /// The results folder.
    pub run_dir: PathBuf,
    /// Whether the last frame of each job is written to `images/`.
    pub save_images: bool,
    /// Timed calls per tessellation job.
    pub tess_samples: usize,
    /// Discarded calls before them.
    pub tess_warmup: usize,
    /// Time after which a tessellation job stops taking samples (it takes at least 3).
    pub tess_budget_ms: u64,
    /// Whether render rows are compared with a reference image.
    pub accuracy: bool,
    /// Options the scenes were loaded with (the references load the same way).
    pub scene_options: crate::scene::SceneOptions,
    /// Monitors sampled during every job.
    pub monitors: Vec<crate::monitor::MonitorSpec>,
    /// Resident memory a worker may use before it is killed (`out of memory`).
    pub memory_limit: Option<u64>,
    /// Set (by a Ctrl-C handler) to stop the run: the current job is killed and not recorded.
    pub interrupt: Arc<AtomicBool>,
}

/// How often a running job's worker is checked (memory, interrupt).
const POLL: Duration = Duration::from_millis(10);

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

/// A line from a worker, or the end of its output.
#[allow(
    clippy::large_enum_variant,
    reason = "one per line of a worker's output, moved once through a channel"
)]
enum Line {
    Reply(Reply),
    Garbled(String),
    Closed,
}

/// A live worker process.
struct Worker {
    child: Child,
    stdin: BufWriter<ChildStdin>,
    replies: Receiver<Line>,
}

/// Signal number to name.
pub fn signal_name(sig: i32) -> String {
    let name = match sig {
        libc::SIGSEGV => "SIGSEGV",
        libc::SIGBUS => "SIGBUS",
        libc::SIGILL => "SIGILL",
        libc::SIGFPE => "SIGFPE",
        libc::SIGABRT => "SIGABRT",
        libc::SIGKILL => "SIGKILL",
        libc::SIGTERM => "SIGTERM",
        libc::SIGINT => "SIGINT",
        libc::SIGPIPE => "SIGPIPE",
        libc::SIGTRAP => "SIGTRAP",
        libc::SIGSYS => "SIGSYS",
        _ => return format!("signal {sig}"),
    };
    name.to_string()
}

/// The status of a worker that ended on its own.
pub fn status_from_exit(status: ExitStatus) -> Status {
    match (status.signal(), status.code()) {
        (Some(libc::SIGABRT), _) => Status::Aborted,
        (Some(sig), _) => Status::Crashed(signal_name(sig)),
        (None, Some(code)) => Status::Exited(code),
        (None, None) => Status::Crashed("unknown".into()),
    }
}

/// A `host worker` command: stdin and stdout piped, stderr appended to `stderr_log`, in a
/// process group of its own, and killed when the host dies.
pub fn worker_command(stderr_log: &Path) -> std::io::Result<Command> {
    let log = File::options().create(true).append(true).open(stderr_log)?;
    let mut cmd = Command::new(std::env::current_exe()?);
    cmd.arg("worker")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::from(log));
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        cmd.pre_exec(|| {
            // Own process group: a terminal's Ctrl-C reaches the host, which then stops the
            // worker itself; and the worker dies with the host, even on SIGKILL.
            libc::setpgid(0, 0);
            libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
            Ok(())
        });
    }
    Ok(cmd)
}

impl Worker {
    fn spawn(plugin: &Path, stderr_log: &Path) -> std::io::Result<Worker> {
        let mut cmd = worker_command(stderr_log)?;
        cmd.arg("--plugin-file").arg(plugin);
        let mut child = cmd.spawn()?;
        let stdout = child.stdout.take().expect("piped stdout");
        let stdin = BufWriter::new(child.stdin.take().expect("piped stdin"));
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
            child,
            stdin,
            replies: rx,
        })
    }

    fn send(&mut self, request: &Request) -> std::io::Result<()> {
        serde_json::to_writer(&mut self.stdin, request)?;
        self.stdin.write_all(b"\n")?;
        self.stdin.flush()
    }

    /// Kills the process (if still alive) and reaps it.
    fn kill(mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// Reaps a worker whose output closed, giving it a moment to exit.
    fn reap(mut self) -> Status {
        let deadline = Instant::now() + Duration::from_secs(5);
        loop {
            match self.child.try_wait() {
                Ok(Some(status)) => return status_from_exit(status),
                Ok(None) if Instant::now() < deadline => {
                    std::thread::sleep(Duration::from_millis(10))
                }
                _ => {
                    self.kill();
                    return Status::Error("worker closed its channel but did not exit".into());
                }
            }
        }
    }
}

/// Why a job produced no samples, seen from the runner.
enum Lost {
    /// The worker is gone; the status says how.
    Died(Status, Option<Stage>),
    /// The worker is alive but the job failed inside it.
    Failed(Status, Stage),
    /// The run was interrupted during the job; it is not recorded.
    Interrupted,
}

/// Runs jobs in order and reports each row as soon as it is final.
pub struct Runner<'a> {
    plugins: &'a [LoadedPlugin],
    scenes: &'a [SceneEntry],
    options: RunOptions,
    scene_dir: tempfile::TempDir,
    scene_files: HashMap<usize, PathBuf>,
    workers: HashMap<usize, Worker>,
    references: crate::reference::References,
    /// The run's monitors, between jobs.
    monitors: Option<crate::monitor::MonitorSet>,
    /// What the monitors saw during the last job: samples, missed deadlines, failures.
    last_monitor: Option<(Vec<crate::monitor::MonitorSample>, usize, Vec<String>)>,
}

impl<'a> Runner<'a> {
    /// A runner over the run's renderers and scenes.
    pub fn new(
        plugins: &'a [LoadedPlugin],
        scenes: &'a [SceneEntry],
        options: RunOptions,
    ) -> std::io::Result<Self> {
        std::fs::create_dir_all(options.run_dir.join("workers"))?;
        let monitors = (!options.monitors.is_empty()).then(|| {
            let (set, notes) = crate::monitor::MonitorSet::open(
                &options.monitors,
                &options.run_dir.join("workers"),
            );
            for note in notes {
                eprintln!("host: {note}");
            }
            set
        });
        if options.save_images {
            std::fs::create_dir_all(options.run_dir.join("images"))?;
        }
        Ok(Runner {
            plugins,
            scenes,
            scene_dir: tempfile::Builder::new().prefix("vgpu-scenes-").tempdir()?,
            scene_files: HashMap::new(),
            workers: HashMap::new(),
            references: crate::reference::References::new(
                &options.scene_options,
                Some(options.run_dir.join("references")),
            ),
            monitors: monitors.filter(|m| !m.is_empty()),
            last_monitor: None,
            options,
        })
    }

    /// The lowered scene as a file for workers (written once per scene).
    fn scene_file(&mut self, index: usize) -> Result<PathBuf, String> {
        if let Some(p) = self.scene_files.get(&index) {
            return Ok(p.clone());
        }
        let loaded = self.scenes[index]
            .loaded
            .as_ref()
            .map_err(|e| e.to_string())?;
        let path = self.scene_dir.path().join(format!("{index}.bin"));
        let write = || -> std::io::Result<()> {
            let mut w = BufWriter::new(File::create(&path)?);
            bincode::serialize_into(&mut w, &loaded.scene).map_err(std::io::Error::other)?;
            w.flush()
        };
        write().map_err(|e| format!("cannot write scene for worker: {e}"))?;
        self.scene_files.insert(index, path.clone());
        Ok(path)
    }

    fn stderr_log(&self, plugin: usize) -> PathBuf {
        let name = self.plugins[plugin]
            .renderer
            .as_ref()
            .map(|r| r.name.to_string())
            .unwrap_or_else(|| "plugin".into());
        let safe: String = name
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        self.options
            .run_dir
            .join("workers")
            .join(format!("{safe}-{plugin}.stderr.log"))
    }

    /// A ready worker for `plugin`, started if needed.
    fn worker(&mut self, plugin: usize) -> Result<&mut Worker, Lost> {
        if !self.workers.contains_key(&plugin) {
            let log = self.stderr_log(plugin);
            let w = Worker::spawn(&self.plugins[plugin].path, &log).map_err(|e| {
                Lost::Died(
                    Status::Error(format!("cannot start worker: {e}")),
                    Some(Stage::Load),
                )
            })?;
            match w.replies.recv_timeout(self.options.timeout) {
                Ok(Line::Reply(Reply::Ready)) => {}
                Ok(Line::Reply(Reply::LoadFailed { message })) => {
                    w.kill();
                    return Err(Lost::Died(Status::Error(message), Some(Stage::Load)));
                }
                Ok(Line::Closed) => return Err(Lost::Died(w.reap(), Some(Stage::Load))),
                Ok(_) => {
                    w.kill();
                    return Err(Lost::Died(
                        Status::Error("worker protocol error at start".into()),
                        Some(Stage::Load),
                    ));
                }
                Err(_) => {
                    w.kill();
                    return Err(Lost::Died(
                        Status::TimedOut(self.options.timeout.as_secs()),
                        Some(Stage::Load),
                    ));
                }
            }
            self.workers.insert(plugin, w);
        }
        Ok(self.workers.get_mut(&plugin).expect("just inserted"))
    }

    fn execute(&mut self, job: &Job) -> Result<Samples, Lost> {
        let scene_file = self
            .scene_file(job.scene)
            .map_err(|m| Lost::Failed(Status::Error(m), Stage::Load))?;
        let request = match job.kind {
            JobKind::Render => {
                let image_out = self.options.save_images.then(|| self.image_path(job));
                if let Some(parent) = image_out.as_ref().and_then(|p| p.parent()) {
                    let _ = std::fs::create_dir_all(parent);
                }
                Request::Render(RenderJob {
                    plugin: job.label.plugin.clone(),
                    job: job.label.job,
                    scene_file,
                    width: job.label.width,
                    height: job.label.height,
                    knobs: job.knobs.clone(),
                    samples: job.samples.unwrap_or(self.options.samples),
                    init: self.options.init.clone(),
                    image_out,
                })
            }
            JobKind::Tessellate { measure_error } => Request::Tessellate(TessJob {
                plugin: job.label.plugin.clone(),
                job: job.label.job,
                scene_file,
                knobs: job.knobs.clone(),
                warmup: self.options.tess_warmup,
                samples: self.options.tess_samples.max(1),
                budget_ms: self.options.tess_budget_ms,
                return_meshes: measure_error,
            }),
        };
        let timeout = self.options.timeout;
        let started = Instant::now();
        let log = self.stderr_log(job.plugin);
        let log_start = std::fs::metadata(&log).map(|m| m.len()).unwrap_or(0);
        let worker = self.worker(job.plugin)?;
        let pid = worker.child.id();
        // Monitors start together with the job (a barrier inside `start`).
        let monitors = self.monitors.take().map(|m| m.start(pid));
        let worker = self.workers.get_mut(&job.plugin).expect("worker present");
        if worker.send(&request).is_err() {
            if let Some(m) = monitors {
                self.stop_monitors(m);
            }
            let w = self.workers.remove(&job.plugin).expect("worker present");
            return Err(self.died(w.reap(), Some(Stage::Load), &log, log_start));
        }
        let mut stage = None;
        let result = loop {
            if self.options.interrupt.load(Ordering::SeqCst) {
                let w = self.workers.remove(&job.plugin).expect("worker present");
                w.kill();
                break Err(Lost::Interrupted);
            }
            let worker = self.workers.get_mut(&job.plugin).expect("worker present");
            if let (Some(limit), Some(rss)) =
                (self.options.memory_limit, resident_bytes(worker.child.id()))
            {
                if rss > limit {
                    let w = self.workers.remove(&job.plugin).expect("worker present");
                    w.kill();
                    break Err(Lost::Died(Status::OutOfMemory, stage));
                }
            }
            if started.elapsed() >= timeout {
                let w = self.workers.remove(&job.plugin).expect("worker present");
                w.kill();
                break Err(Lost::Died(Status::TimedOut(timeout.as_secs()), stage));
            }
            match worker.replies.recv_timeout(POLL) {
                Ok(Line::Reply(Reply::StageStarted { stage: s, .. })) => stage = Some(s),
                Ok(Line::Reply(Reply::Finished { result, .. })) => {
                    break result.map_err(|f| Lost::Failed(Status::from_failure(&f), f.stage));
                }
                Ok(Line::Reply(_)) | Err(RecvTimeoutError::Timeout) => {}
                Ok(Line::Garbled(line)) => {
                    let w = self.workers.remove(&job.plugin).expect("worker present");
                    w.kill();
                    let shown: String = line.chars().take(80).collect();
                    break Err(Lost::Died(
                        Status::Error(format!("worker protocol corrupted: `{shown}`")),
                        stage,
                    ));
                }
                Ok(Line::Closed) | Err(RecvTimeoutError::Disconnected) => {
                    let w = self.workers.remove(&job.plugin).expect("worker present");
                    break Err(self.died(w.reap(), stage, &log, log_start));
                }
            }
        };
        if let Some(m) = monitors {
            self.stop_monitors(m);
        }
        result
    }

    /// Stops the job's monitors, keeps them for the next job and their samples for the row.
    fn stop_monitors(&mut self, running: crate::monitor::Running) {
        let stopped = running.stop();
        self.monitors = Some(stopped.set).filter(|m| !m.is_empty());
        self.last_monitor = Some((stopped.samples, stopped.missed, stopped.failures));
    }

    /// A dead worker's status, refined by what it printed on stderr during the job.
    fn died(&self, status: Status, stage: Option<Stage>, log: &Path, from: u64) -> Lost {
        let mut text = String::new();
        if let Ok(mut f) = File::open(log) {
            if f.seek(SeekFrom::Start(from)).is_ok() {
                let _ = f.take(1 << 20).read_to_string(&mut text);
            }
        }
        let how = match &status {
            Status::Aborted => "aborted".to_string(),
            Status::Crashed(sig) => format!("died of {sig}"),
            Status::Exited(code) => format!("exited {code}"),
            _ => String::new(),
        };
        let refined = match (&status, death_note(&text, &how)) {
            (Status::Aborted | Status::Crashed(_) | Status::Exited(_), Some(note)) => note,
            _ => status,
        };
        Lost::Died(refined, stage)
    }

    /// The last frame of a finished render job against the reference.
    fn accuracy(&mut self, job: &Job, row: &Row) -> Option<crate::analyze::image::ImageDiff> {
        let out = crate::imagefile::read(&self.options.run_dir.join(row.image.as_ref()?)).ok()?;
        let entry = &self.scenes[job.scene];
        let reference = self
            .references
            .get(&entry.path, &entry.name, out.width, out.height)?;
        crate::analyze::image::compare(&reference, &out, 1).ok()
    }

    fn image_path(&self, job: &Job) -> PathBuf {
        let scene = job.label.scene.replace(['/', '\\'], "__");
        let stem = scene.trim_end_matches(".svgz").trim_end_matches(".svg");
        self.options
            .run_dir
            .join("images")
            .join(&job.label.plugin)
            .join(format!("{stem}.png"))
    }

    /// Runs every job not already in `done` (rows recorded by an interrupted run being
    /// resumed); returns every finished row in job order, and whether the run was interrupted.
    pub fn run(
        &mut self,
        jobs: &[Job],
        done: Vec<Row>,
        reporter: &mut dyn Reporter,
    ) -> (Vec<Row>, bool) {
        let run_dir = self.options.run_dir.clone();
        let finished: std::collections::HashSet<_> = done.iter().map(|r| r.label.job).collect();
        let todo: Vec<&Job> = jobs
            .iter()
            .filter(|j| !finished.contains(&j.label.job))
            .collect();
        reporter.event(&Event::RunStarted {
            run_dir: &run_dir,
            jobs: todo.len(),
        });
        let mut rows = done;
        let mut interrupted = false;
        for job in todo {
            if self.options.interrupt.load(Ordering::SeqCst) {
                interrupted = true;
                break;
            }
            reporter.event(&Event::JobStarted {
                job: job.label.job,
                title: format!("{} / {}", job.label.plugin, job.label.scene),
            });
            let mut row = match &job.settled {
                Some(status) => Row::failed(job.label.clone(), status, None),
                None => match self.execute(job) {
                    Ok(Samples::Render(mut samples)) => {
                        let image = samples.image.take().map(|p| {
                            p.strip_prefix(&run_dir)
                                .unwrap_or(&p)
                                .to_string_lossy()
                                .into_owned()
                        });
                        let mut row = Row::measured(job.label.clone(), samples, image);
                        if self.options.accuracy {
                            row.accuracy = self.accuracy(job, &row);
                        }
                        row
                    }
                    Ok(Samples::Tessellate(samples)) => {
                        let scene = match job.kind {
                            JobKind::Tessellate {
                                measure_error: true,
                            } => self.scenes[job.scene]
                                .loaded
                                .as_ref()
                                .ok()
                                .map(|l| &l.scene),
                            _ => None,
                        };
                        Row::tessellated(job.label.clone(), samples, scene)
                    }
                    Err(Lost::Failed(status, stage)) => {
                        Row::failed(job.label.clone(), &status, Some(stage))
                    }
                    Err(Lost::Interrupted) => {
                        interrupted = true;
                        break;
                    }
                    Err(Lost::Died(status, stage)) => {
                        reporter.event(&Event::WorkerLost {
                            plugin: &job.label.plugin,
                            reason: format!(
                                "{status} (job {}, {})",
                                job.label.job, job.label.scene
                            ),
                        });
                        Row::failed(job.label.clone(), &status, stage)
                    }
                },
            };
            if let Ok(s) = &self.scenes[job.scene].loaded {
                row.parse_ns = Some(s.parse_ns);
                row.lower_ns = Some(s.lower_ns);
            }
            if let Some((samples, missed, failures)) = self.last_monitor.take() {
                for f in &failures {
                    reporter.event(&Event::MonitorStopped { message: f });
                }
                row.monitor = Some(crate::monitor::summarize(&samples, missed, &failures));
                reporter.event(&Event::Monitored {
                    row: &row,
                    samples: &samples,
                });
            }
            reporter.event(&Event::JobFinished { row: &row });
            rows.push(row);
        }
        for (_, mut w) in self.workers.drain() {
            let _ = w.send(&Request::Exit);
            let deadline = Instant::now() + Duration::from_secs(2);
            while Instant::now() < deadline {
                if let Ok(Some(_)) = w.child.try_wait() {
                    break;
                }
                std::thread::sleep(Duration::from_millis(5));
            }
            w.kill();
        }
        rows.sort_by_key(|r| r.label.job);
        reporter.event(&Event::RunFinished {
            rows: &rows,
            interrupted,
        });
        (rows, interrupted)
    }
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
