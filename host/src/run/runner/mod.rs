//! The runner: hands jobs to one worker process per plugin, enforces the per-job time limit,
//! turns deaths into statuses, restarts workers, and reports every row as it is final.

mod audit;
mod job;
mod remeasure;
use remeasure::rejudge;
mod handle;

pub use audit::frame_hash;
use audit::scaling_series;
use handle::{Line, Worker};

use crate::run::process::child::{death_note, resident_bytes};
use std::collections::HashMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::RecvTimeoutError;
use std::sync::Arc;
use std::time::{Duration, Instant};

use vgpu_plugin_api::InitOptions;

use crate::load::LoadedPlugin;
use crate::measure::{Row, Status};
use crate::run::event::{Event, Reporter};
use crate::run::plan::{Job, JobKind, SceneEntry};
use crate::run::process::{ForkWatch, State};
use crate::run::protocol::{RenderJob, Reply, Request, SampleCounts, Samples, Stage, TessJob};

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
    /// Time after which a tessellation job stops taking samples (it takes at least 5).
    pub tess_budget_ms: u64,
    /// Adaptive tessellation sampling's target CI width (0: fixed counts).
    pub tess_target_ci: f64,
    /// A scaling series stops climbing after the first count whose median call took longer
    /// than this many milliseconds; its larger counts are recorded `skipped` (0: no cap).
    pub scaling_call_ms: f64,
    /// Whether each job flagged `noisy` is measured once more at the end of the run.
    pub remeasure_noisy: bool,
    /// Sittings of each timed job (1: measured once), merged into one row.
    pub sittings: u32,
    /// Sittings of each short render or tessellation job (its samples under
    /// 10 ms, `remeasure::SHORT_MS`) and each longer render job off a software adapter (at
    /// half the budget after the first), at least, and one more of a tiny job (under 1 ms,
    /// `remeasure::TINY_MS`) where this is 2 or more; 1: as every other job.
    pub short_sittings: u32,
    /// Whether render rows are compared with a reference image.
    pub accuracy: bool,
    /// Options the scenes were loaded with (the references load the same way).
    pub scene_options: crate::scene::SceneOptions,
    /// Monitors sampled during every job.
    pub monitors: Vec<crate::run::monitor::MonitorSpec>,
    /// Resident memory a worker may use before it is killed (`out of memory`).
    pub memory_limit: Option<u64>,
    /// Set (by a Ctrl-C handler) to stop the run: the current job is killed and not recorded.
    pub interrupt: Arc<AtomicBool>,
    /// Whether workers are sandboxed, and how.
    pub sandbox: crate::run::sandbox::Setting,
    /// Whether the jobs' timings matter: the machine's speed is then probed around each job
    /// (see [`crate::run::noise::speed`]); suites that time nothing skip the 2 ms.
    pub timed: bool,
}

/// How often a running job's worker is checked (memory, interrupt).
const POLL: Duration = Duration::from_millis(10);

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
    scene_files: HashMap<(usize, bool), PathBuf>,
    workers: HashMap<usize, Worker>,
    references: crate::run::reference::References,
    /// The run's monitors, between jobs.
    monitors: Option<crate::run::monitor::MonitorSet>,
    /// What the monitors saw during the last job: samples, missed deadlines, failures.
    last_monitor: Option<(Vec<crate::run::monitor::MonitorSample>, usize, Vec<String>)>,
    /// Workers' temp dirs (sandboxed workers write nowhere else).
    work_dir: tempfile::TempDir,
    /// Whether the last job's worker answered (it is then checked for busy threads).
    finished: bool,
    /// What each plugin's sandboxed worker said it enforces.
    sandboxes: HashMap<usize, String>,
    /// The machine before and after the last job that finished in its worker.
    noise: Option<(crate::run::noise::Probe, crate::run::noise::Probe)>,
    /// When the last judged job ended with other processes busy.
    busy_at: Option<Instant>,
    /// When this runner's first run began (make-ups take a share of the time since).
    started: Option<Instant>,
}

impl RunOptions {
    /// Options with these samples and results folder; nothing else on (no images, accuracy,
    /// monitors, memory limit or sandbox), tessellation sampled once, a 30 s job limit.
    /// Callers set the rest with struct update syntax.
    pub fn new(run_dir: PathBuf, samples: SampleCounts) -> RunOptions {
        RunOptions {
            samples,
            timeout: Duration::from_secs(30),
            init: InitOptions::default(),
            run_dir,
            save_images: false,
            tess_samples: 1,
            tess_warmup: 0,
            tess_budget_ms: 0,
            tess_target_ci: 0.0,
            scaling_call_ms: 0.0,
            remeasure_noisy: false,
            sittings: 1,
            short_sittings: 1,
            accuracy: false,
            scene_options: crate::scene::SceneOptions::default(),
            monitors: vec![],
            memory_limit: None,
            interrupt: Arc::default(),
            sandbox: crate::run::sandbox::Setting::Off,
            timed: true,
        }
    }
}

impl<'a> Runner<'a> {
    /// A runner over the run's renderers and scenes.
    pub fn new(
        plugins: &'a [LoadedPlugin],
        scenes: &'a [SceneEntry],
        options: RunOptions,
    ) -> std::io::Result<Self> {
        std::fs::create_dir_all(options.run_dir.join("workers"))?;
        crate::run::process::adopt_orphans();
        let work_dir = tempfile::Builder::new().prefix("vgpu-work-").tempdir()?;
        let monitors = (!options.monitors.is_empty()).then(|| {
            let policy = options.sandbox.policy().map(|p| p.for_monitor());
            let (set, notes) = crate::run::monitor::MonitorSet::open(
                &options.monitors,
                &options.run_dir.join("workers"),
                policy.as_ref().map(|p| (p, work_dir.path())),
            );
            for note in notes {
                crate::errln!("host: {note}");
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
            references: crate::run::reference::References::new(
                &options.scene_options,
                Some(options.run_dir.join("references")),
            ),
            monitors: monitors.filter(|m| !m.is_empty()),
            last_monitor: None,
            work_dir,
            finished: false,
            sandboxes: HashMap::new(),
            noise: None,
            busy_at: None,
            started: None,
            options,
        })
    }

    /// The lowered scene as a file for workers (written once per scene and kind). A
    /// tessellator works from the display list alone, so its file leaves the SVG source out:
    /// the scaling suite's scenes are megabytes of SVG each.
    fn scene_file(&mut self, index: usize, with_svg: bool) -> Result<PathBuf, String> {
        if let Some(p) = self.scene_files.get(&(index, with_svg)) {
            return Ok(p.clone());
        }
        let loaded = self.scenes[index]
            .loaded
            .as_ref()
            .map_err(|e| e.to_string())?;
        let suffix = if with_svg { "" } else { "-display-list" };
        let path = self.scene_dir.path().join(format!("{index}{suffix}.bin"));
        let write = || -> std::io::Result<()> {
            let mut w = BufWriter::new(File::create(&path)?);
            let written = if with_svg {
                bincode::serialize_into(&mut w, &loaded.scene)
            } else {
                bincode::serialize_into(&mut w, &loaded.scene.without_svg())
            };
            written.map_err(std::io::Error::other)?;
            w.flush()
        };
        write().map_err(|e| format!("cannot write scene for worker: {e}"))?;
        self.scene_files.insert((index, with_svg), path.clone());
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

    /// The sandbox policy of `plugin`'s worker, and its temp dir, when the sandbox is on.
    fn worker_policy(
        &self,
        plugin: usize,
    ) -> std::io::Result<Option<(crate::run::sandbox::Policy, PathBuf)>> {
        let Some(base) = self.options.sandbox.policy() else {
            return Ok(None);
        };
        let temp = self.work_dir.path().join(format!("worker-{plugin}"));
        std::fs::create_dir_all(&temp)?;
        let mut write = vec![temp.as_path()];
        let images = self.plugins[plugin]
            .renderer
            .as_ref()
            .map(|r| self.options.run_dir.join("images").join(r.name.as_str()));
        if let (true, Some(dir)) = (self.options.save_images, &images) {
            std::fs::create_dir_all(dir)?;
            write.push(dir);
        }
        let mut policy = base.with(&self.plugins[plugin].path, &write);
        policy.read.push(self.scene_dir.path().to_path_buf());
        Ok(Some((policy, temp)))
    }

    /// Asks every worker to exit (and kills those that do not within 2 s): the next job of a
    /// plugin starts a fresh one.
    fn retire_workers(&mut self) {
        for (_, mut w) in self.workers.drain() {
            let _ = w.send(&Request::Exit);
            let _ = w.group.wait_exit(Duration::from_secs(2));
            w.kill();
        }
    }

    /// A ready worker for `plugin`, started if needed.
    fn worker(&mut self, plugin: usize) -> Result<&mut Worker, Lost> {
        if !self.workers.contains_key(&plugin) {
            let log = self.stderr_log(plugin);
            let from = std::fs::metadata(&log).map(|m| m.len()).unwrap_or(0);
            let cannot = |e: std::io::Error| {
                Lost::Died(
                    Status::Error(format!("cannot start worker: {e}")),
                    Some(Stage::Load),
                )
            };
            let policy = self.worker_policy(plugin).map_err(cannot)?;
            let mut w = Worker::spawn(
                &self.plugins[plugin].path,
                &log,
                policy.as_ref().map(|p| &p.0),
                policy.as_ref().map(|p| p.1.as_path()),
            )
            .map_err(cannot)?;
            let deadline = Instant::now() + self.options.timeout;
            let first = loop {
                match w.replies.recv_timeout(POLL) {
                    Ok(line) => break Some(line),
                    Err(RecvTimeoutError::Disconnected) => break Some(Line::Closed),
                    Err(RecvTimeoutError::Timeout) => {}
                }
                match w.group.state() {
                    // Gone without a word (a child may hold its pipe open).
                    State::Exited(_) => break w.replies.try_recv().ok().or(Some(Line::Closed)),
                    State::Stopped(sig) => {
                        w.kill();
                        return Err(Lost::Died(
                            Status::Stopped(crate::run::process::signal_name(sig)),
                            Some(Stage::Load),
                        ));
                    }
                    State::Running if Instant::now() >= deadline => break None,
                    State::Running => {}
                }
            };
            match first {
                Some(Line::Reply(Reply::Ready { sandbox })) => {
                    if let Some(s) = sandbox {
                        self.sandboxes.insert(plugin, s);
                    }
                }
                Some(Line::Reply(Reply::LoadFailed { message })) => {
                    w.kill();
                    return Err(Lost::Died(Status::Error(message), Some(Stage::Load)));
                }
                Some(Line::Closed) => {
                    let status = w.reap();
                    return Err(self.died(status, Some(Stage::Load), &log, from));
                }
                Some(_) => {
                    w.kill();
                    return Err(Lost::Died(
                        Status::Error("worker protocol error at start".into()),
                        Some(Stage::Load),
                    ));
                }
                None => {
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
            .scene_file(job.scene, matches!(job.kind, JobKind::Render))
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
            JobKind::Tessellate { measure_error } => {
                let (samples, budget_ms, target_ci) = audit::tess_sampling(&self.options, job);
                Request::Tessellate(TessJob {
                    plugin: job.label.plugin.clone(),
                    job: job.label.job,
                    scene_file,
                    knobs: job.knobs.clone(),
                    warmup: self.options.tess_warmup,
                    samples,
                    budget_ms,
                    target_ci,
                    return_meshes: measure_error,
                })
            }
        };
        let timeout = self.options.timeout;
        let started = Instant::now();
        let log = self.stderr_log(job.plugin);
        let log_start = std::fs::metadata(&log).map(|m| m.len()).unwrap_or(0);
        let worker = self.worker(job.plugin)?;
        let pid = worker.group.id();
        // Monitors start together with the job (a barrier inside `start`).
        let monitors = self.monitors.take().map(|m| m.start(pid));
        // Probed before the job starts: the chase would compete with it.
        let speed_before = self.speed(true);
        let worker = self.workers.get_mut(&job.plugin).expect("worker present");
        if worker.send(&request).is_err() {
            if let Some(m) = monitors {
                self.stop_monitors(m);
            }
            let w = self.workers.remove(&job.plugin).expect("worker present");
            return Err(self.died(w.reap(), Some(Stage::Load), &log, log_start));
        }
        let mut stage = None;
        let mut forks = ForkWatch::new();
        let noise_before = crate::run::noise::probe(Some(pid));
        let result = loop {
            if self.options.interrupt.load(Ordering::SeqCst) {
                let w = self.workers.remove(&job.plugin).expect("worker present");
                w.kill();
                break Err(Lost::Interrupted);
            }
            let worker = self.workers.get_mut(&job.plugin).expect("worker present");
            if let (Some(limit), Some(rss)) =
                (self.options.memory_limit, resident_bytes(worker.group.id()))
            {
                if rss > limit {
                    let w = self.workers.remove(&job.plugin).expect("worker present");
                    w.kill();
                    break Err(Lost::Died(Status::OutOfMemory, stage));
                }
            }
            if let Some(n) = forks.over_limit(&worker.group) {
                let w = self.workers.remove(&job.plugin).expect("worker present");
                w.kill();
                break Err(Lost::Died(Status::TooManyProcesses(n), stage));
            }
            if started.elapsed() >= timeout {
                let w = self.workers.remove(&job.plugin).expect("worker present");
                w.kill();
                break Err(Lost::Died(Status::TimedOut(timeout.as_secs()), stage));
            }
            let line = match worker.replies.recv_timeout(POLL) {
                Ok(line) => Ok(line),
                // The worker's death is read from the process, not from its pipe: a child it
                // forked may hold the pipe open.
                Err(RecvTimeoutError::Timeout) => match worker.group.state() {
                    State::Running => Err(RecvTimeoutError::Timeout),
                    State::Stopped(sig) => {
                        let w = self.workers.remove(&job.plugin).expect("worker present");
                        w.kill();
                        break Err(Lost::Died(
                            Status::Stopped(crate::run::process::signal_name(sig)),
                            stage,
                        ));
                    }
                    State::Exited(_) => Ok(worker.replies.try_recv().unwrap_or(Line::Closed)),
                },
                Err(e) => Err(e),
            };
            match line {
                Ok(Line::Reply(Reply::StageStarted { stage: s, .. })) => stage = Some(s),
                Ok(Line::Reply(Reply::Finished { result, .. })) => {
                    let after = crate::run::noise::probe(Some(pid)).with_speed(self.speed(false));
                    self.noise = Some((noise_before.with_speed(speed_before), after));
                    self.finished = true;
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
    fn stop_monitors(&mut self, running: crate::run::monitor::Running) {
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

    /// Runs every job not already in `done` (rows recorded by an interrupted run being
    /// resumed); returns every finished row in job order, and whether the run was interrupted.
    pub fn run(
        &mut self,
        jobs: &[Job],
        done: Vec<Row>,
        reporter: &mut dyn Reporter,
    ) -> (Vec<Row>, bool) {
        self.run_shared(jobs, &AtomicUsize::new(0), done, reporter)
    }

    /// [`Runner::run`], taking the jobs still to do one at a time from `next`, a queue shared
    /// with other runners: a runner that drew a long job does not hold back the rest.
    pub fn run_shared(
        &mut self,
        jobs: &[Job],
        next: &AtomicUsize,
        done: Vec<Row>,
        reporter: &mut dyn Reporter,
    ) -> (Vec<Row>, bool) {
        self.started.get_or_insert_with(Instant::now);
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
        // Scaling series that stopped climbing: the count and median call where they did.
        let mut capped: HashMap<String, (usize, f64)> = HashMap::new();
        let mut warned = std::collections::HashSet::new();
        for r in &rows {
            self.note_scaling_cap(r, &mut capped);
        }
        while let Some(&job) = todo.get(next.fetch_add(1, Ordering::SeqCst)) {
            if self.options.interrupt.load(Ordering::SeqCst) {
                interrupted = true;
                break;
            }
            reporter.event(&Event::JobStarted {
                job: job.label.job,
                title: format!("{} / {}", job.label.plugin, job.label.scene),
            });
            let reused = job
                .same_as
                .and_then(|id| rows.iter().find(|r| r.label.job == id && r.is_ok()))
                .map(|r| r.reused_as(&job.label));
            if let Some(row) = reused {
                reporter.event(&Event::JobFinished { row: &row });
                rows.push(row);
                continue;
            }
            let over_cap = scaling_series(&job.label).and_then(|(key, n)| {
                let (at, ms) = capped.get(&key)?;
                (n > *at).then(|| {
                    if warned.insert(key) {
                        reporter.event(&Event::Warned {
                            message: &format!(
                                "scaling: {} {} stopped climbing at {at} primitives (a call \
                                 took {ms:.1} ms, over --scaling-call-ms {}); larger counts \
                                 skipped",
                                job.label.plugin,
                                job.label.primitive.as_deref().unwrap_or("?"),
                                self.options.scaling_call_ms
                            ),
                        });
                    }
                    Status::Skipped(format!(
                        "the series stopped at {at} primitives, whose call took {ms:.1} ms \
                         (over --scaling-call-ms {})",
                        self.options.scaling_call_ms
                    ))
                })
            });
            let on_software = if job.skip_on_software {
                rows.iter()
                    .filter(|r| r.label.plugin == job.label.plugin)
                    .find_map(|r| crate::run::plan::software_adapter(&r.device))
            } else {
                None
            };
            let software_skip = on_software.map(|adapter| {
                if warned.insert(format!("software {}", job.label.plugin)) {
                    reporter.event(&Event::Warned {
                        message: &format!(
                            "sweep: {} runs on a software adapter ({adapter}): its settings \
                             past the render suite's are skipped (--software-sweep runs them)",
                            job.label.plugin
                        ),
                    });
                }
                Status::Skipped(format!(
                    "a GPU renderer on a software adapter ({adapter}); --software-sweep runs it"
                ))
            });
            let settled = job.settled.clone().or(over_cap).or(software_skip);
            let Some(row) = self.measure(job, settled.as_ref(), reporter) else {
                interrupted = true;
                break;
            };
            if settled.is_none() {
                self.note_scaling_cap(&row, &mut capped);
            }
            reporter.event(&Event::JobFinished { row: &row });
            rows.push(row);
        }
        rejudge(&mut rows, reporter);
        let mut again = false;
        if !interrupted {
            (interrupted, again) = self.more_sittings(jobs, &mut rows, reporter);
        }
        if self.options.remeasure_noisy && !interrupted {
            interrupted = self.remeasure(jobs, &mut rows, reporter);
            again = true;
        }
        if again {
            rejudge(&mut rows, reporter);
        }
        self.retire_workers();
        rows.sort_by_key(|r| r.label.job);
        reporter.event(&Event::RunFinished {
            rows: &rows,
            interrupted,
        });
        (rows, interrupted)
    }
}
