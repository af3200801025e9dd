//! Process lifetimes: every child of a run (plugin worker, monitor worker, load probe) leads a
//! process group of its own, is waited for (not read to end-of-file, which a forked child can
//! hold open), and is killed together with everything it started.
//!
//! The host makes itself a child subreaper, so a descendant that leaves its group (`setsid`)
//! and loses its parent is re-parented to the host, found by [`sweep_orphans`] and killed. Live
//! groups are registered, so a second Ctrl-C, a panic or an early exit ([`kill_all`]) takes
//! them down too. Only a `SIGKILL` of the host itself leaves the workers' descendants behind
//! (the workers die with the host: `PR_SET_PDEATHSIG`).

pub mod child;

use std::collections::HashSet;
use std::io;
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::process::{Child, ChildStdin, ChildStdout, Command, ExitStatus};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

/// Processes one worker's group may hold (the worker included) before it is killed as a fork
/// bomb.
pub const MAX_PROCESSES: usize = 64;

/// Tasks (threads included) the system may gain during a job before the worker's group is
/// counted: counting scans `/proc`, reading `/proc/loadavg` costs one small read.
const TASK_SLACK: u64 = 128;

/// Leaders of the live groups.
fn live() -> &'static Mutex<HashSet<i32>> {
    static LIVE: OnceLock<Mutex<HashSet<i32>>> = OnceLock::new();
    LIVE.get_or_init(|| Mutex::new(HashSet::new()))
}

static SUBREAPER: AtomicBool = AtomicBool::new(false);

/// Makes the host a child subreaper (descendants of its workers that lose their parent come
/// back to it) and installs a panic hook that kills every live group. Idempotent.
pub fn adopt_orphans() {
    if SUBREAPER.swap(true, Ordering::SeqCst) {
        return;
    }
    // SAFETY: prctl with integer arguments only.
    unsafe {
        libc::prctl(libc::PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0);
    }
    install_panic_hook();
}

thread_local! {
    /// Set while [`catch_panic`] runs its closure on this thread.
    static CATCHING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// The host's panic hook, installed once: a panic inside [`catch_panic`] is silent (it is a
/// result, reported by the caller); any other panic is a host bug, so every live worker group
/// is killed before the standard message.
fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if CATCHING.with(|c| c.get()) {
                return;
            }
            kill_all();
            previous(info);
        }));
    });
}

/// Runs `f` and turns a panic into `None`, without the hook's message or its killing of
/// the workers: for third-party code the host runs in its own process (resvg rendering a
/// reference or the direct conformance check), whose panic on hostile input is a finding
/// about that input, not a host bug.
pub fn catch_panic<T>(f: impl FnOnce() -> T) -> Option<T> {
    install_panic_hook();
    let was = CATCHING.with(|c| c.replace(true));
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    CATCHING.with(|c| c.set(was));
    r.ok()
}

/// Kills every live group and the orphans the host adopted (before an early exit).
pub fn kill_all() {
    let leaders: Vec<i32> = live()
        .lock()
        .map(|l| l.iter().copied().collect())
        .unwrap_or_default();
    for pid in leaders {
        // SAFETY: plain signal calls; a group that is gone answers ESRCH.
        unsafe {
            libc::kill(-pid, libc::SIGKILL);
        }
    }
    sweep_orphans();
}

/// What a group's leader is doing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    /// Running (or sleeping).
    Running,
    /// Stopped by this signal (`SIGSTOP`, `SIGTSTP`, ...).
    Stopped(i32),
    /// Gone, with this status.
    Exited(ExitStatus),
}

/// A child process leading its own process group.
pub struct Group {
    pid: i32,
    exit: Option<ExitStatus>,
    stopped: Option<i32>,
}

/// A spawned group with the pipes its command asked for.
pub struct Spawned {
    /// The group.
    pub group: Group,
    /// The leader's stdin, when piped.
    pub stdin: Option<ChildStdin>,
    /// The leader's stdout, when piped.
    pub stdout: Option<ChildStdout>,
}

/// The soft `RLIMIT_NPROC` for workers: the user's tasks now plus room for a plugin's threads
/// and helpers, so a fork bomb fails to fork. `None` for root, whom the kernel exempts (the
/// host's count of the group is what stops a fork bomb there).
fn nproc_limit() -> Option<u64> {
    static LIMIT: OnceLock<Option<u64>> = OnceLock::new();
    *LIMIT.get_or_init(|| {
        // SAFETY: getuid has no preconditions.
        let uid = unsafe { libc::getuid() };
        if uid == 0 {
            return None;
        }
        let mut tasks = 0u64;
        for entry in std::fs::read_dir("/proc").ok()?.flatten() {
            let Ok(status) = std::fs::read_to_string(entry.path().join("status")) else {
                continue;
            };
            let field = |name: &str| {
                status
                    .lines()
                    .find_map(|l| l.strip_prefix(name))
                    .and_then(|v| v.split_whitespace().next().map(str::to_string))
            };
            if field("Uid:").and_then(|u| u.parse::<u32>().ok()) == Some(uid) {
                tasks += field("Threads:").and_then(|t| t.parse().ok()).unwrap_or(1);
            }
        }
        Some(tasks + 4096)
    })
}

impl Group {
    /// Spawns `cmd` as the leader of a new process group that dies with the host.
    pub fn spawn(cmd: &mut Command) -> io::Result<Spawned> {
        let nproc = nproc_limit();
        // SAFETY: only async-signal-safe calls between fork and exec.
        unsafe {
            cmd.pre_exec(move || {
                libc::setpgid(0, 0);
                libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
                if let Some(n) = nproc {
                    let mut lim = libc::rlimit {
                        rlim_cur: 0,
                        rlim_max: 0,
                    };
                    if libc::getrlimit(libc::RLIMIT_NPROC, &mut lim) == 0 && lim.rlim_cur > n {
                        lim.rlim_cur = n;
                        libc::setrlimit(libc::RLIMIT_NPROC, &lim);
                    }
                }
                Ok(())
            });
        }
        // Registered under the lock it is spawned under, so that a concurrent sweep never
        // takes a new child for an orphan.
        let mut l = live().lock().unwrap_or_else(|e| e.into_inner());
        let mut child: Child = cmd.spawn()?;
        let pid = child.id() as i32;
        l.insert(pid);
        drop(l);
        Ok(Spawned {
            stdin: child.stdin.take(),
            stdout: child.stdout.take(),
            // The Child is dropped unwaited: this Group waits for the pid itself.
            group: Group {
                pid,
                exit: None,
                stopped: None,
            },
        })
    }

    /// The leader's pid (also the group id).
    pub fn id(&self) -> u32 {
        self.pid as u32
    }

    /// What the leader is doing now, without blocking.
    pub fn state(&mut self) -> State {
        if let Some(status) = self.exit {
            return State::Exited(status);
        }
        let mut raw = 0;
        // SAFETY: waitpid on our own child with a valid status pointer.
        let r = unsafe {
            libc::waitpid(
                self.pid,
                &mut raw,
                libc::WNOHANG | libc::WUNTRACED | libc::WCONTINUED,
            )
        };
        if r == self.pid {
            if libc::WIFSTOPPED(raw) {
                self.stopped = Some(libc::WSTOPSIG(raw));
            } else if libc::WIFCONTINUED(raw) {
                self.stopped = None;
            } else {
                self.exit = Some(ExitStatus::from_raw(raw));
                self.stopped = None;
                self.unregister();
            }
        } else if r < 0 {
            // Not our child any more (reaped elsewhere): treat as gone.
            self.exit = Some(ExitStatus::from_raw(libc::SIGKILL));
            self.unregister();
        }
        match (self.exit, self.stopped) {
            (Some(status), _) => State::Exited(status),
            (None, Some(sig)) => State::Stopped(sig),
            (None, None) => State::Running,
        }
    }

    /// Waits up to `limit` for the leader to exit by itself.
    pub fn wait_exit(&mut self, limit: Duration) -> Option<ExitStatus> {
        let deadline = Instant::now() + limit;
        loop {
            if let State::Exited(status) = self.state() {
                return Some(status);
            }
            if Instant::now() >= deadline {
                return None;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }

    /// Kills the whole group (and any orphan the host adopted), reaps the leader; returns how
    /// the leader ended when it had ended by itself first.
    pub fn kill(&mut self) -> Option<ExitStatus> {
        let ended = self.exit;
        for _ in 0..100 {
            // SAFETY: plain signal call on our own group; ESRCH once it is empty.
            let r = unsafe { libc::kill(-self.pid, libc::SIGKILL) };
            if self.exit.is_none() {
                let mut raw = 0;
                // SAFETY: waitpid on our own child with a valid status pointer.
                if unsafe { libc::waitpid(self.pid, &mut raw, 0) } == self.pid {
                    self.exit = Some(ExitStatus::from_raw(raw));
                } else {
                    self.exit = Some(ExitStatus::from_raw(libc::SIGKILL));
                }
            }
            if r != 0 {
                break;
            }
            // Members re-parented to the host: reap them so the group empties.
            sweep_orphans();
            std::thread::sleep(Duration::from_millis(1));
        }
        sweep_orphans();
        self.unregister();
        ended
    }

    /// Processes of the group besides the leader, and orphans the host adopted (descendants
    /// that left the group): what a plugin left running.
    pub fn strays(&self) -> Vec<i32> {
        let me = std::process::id() as i32;
        let live: HashSet<i32> = live().lock().map(|l| l.clone()).unwrap_or_default();
        scan()
            .into_iter()
            .filter(|p| {
                p.pid != self.pid
                    && !p.zombie
                    && (p.pgrp == self.pid || (p.ppid == me && !live.contains(&p.pid)))
            })
            .map(|p| p.pid)
            .collect()
    }

    /// Whether the group may have strays, cheaply: the leader has children, or the host has
    /// a child no live group leads (an adopted orphan). Reads `/proc/<pid>/task/*/children`.
    pub fn may_have_strays(&self) -> bool {
        let children = |pid: i32| -> Vec<i32> {
            let Ok(tasks) = std::fs::read_dir(format!("/proc/{pid}/task")) else {
                return Vec::new();
            };
            tasks
                .flatten()
                .filter_map(|t| std::fs::read_to_string(t.path().join("children")).ok())
                .flat_map(|text| {
                    text.split_whitespace()
                        .filter_map(|c| c.parse().ok())
                        .collect::<Vec<i32>>()
                })
                .collect()
        };
        if !children(self.pid).is_empty() {
            return true;
        }
        let live: HashSet<i32> = live().lock().map(|l| l.clone()).unwrap_or_default();
        children(std::process::id() as i32)
            .iter()
            .any(|c| !live.contains(c))
    }

    /// Kills the strays; returns how many there were.
    pub fn kill_strays(&self) -> usize {
        let strays = self.strays();
        for &pid in &strays {
            // SAFETY: plain signal call.
            unsafe {
                libc::kill(pid, libc::SIGKILL);
            }
        }
        sweep_orphans();
        strays.len()
    }

    /// CPU time the leader's threads have used, in nanoseconds.
    pub fn cpu_ns(&self) -> Option<u64> {
        cpu_ns(self.pid)
    }

    fn unregister(&self) {
        if let Ok(mut l) = live().lock() {
            l.remove(&self.pid);
        }
    }
}

impl Drop for Group {
    fn drop(&mut self) {
        self.kill();
    }
}

/// CPU time of a process (all its threads), in nanoseconds.
pub fn cpu_ns(pid: i32) -> Option<u64> {
    let mut clock: libc::clockid_t = 0;
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: valid out pointers; a process that is gone answers an error.
    unsafe {
        if libc::clock_getcpuclockid(pid, &mut clock) != 0
            || libc::clock_gettime(clock, &mut ts) != 0
        {
            return None;
        }
    }
    Some(ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64)
}

struct Proc {
    pid: i32,
    ppid: i32,
    pgrp: i32,
    /// Dead, waiting for its parent to reap it: holds no resources but a pid.
    zombie: bool,
}

/// Every process's pid, parent and group, from `/proc/<pid>/stat`.
fn scan() -> Vec<Proc> {
    let Ok(dir) = std::fs::read_dir("/proc") else {
        return Vec::new();
    };
    dir.flatten()
        .filter_map(|e| {
            let pid: i32 = e.file_name().to_str()?.parse().ok()?;
            let stat = std::fs::read_to_string(e.path().join("stat")).ok()?;
            // The command name may hold spaces and parentheses: fields follow the last ')'.
            let mut fields = stat.rsplit_once(')')?.1.split_whitespace();
            let zombie = fields.next()? == "Z";
            let ppid = fields.next()?.parse().ok()?;
            let pgrp = fields.next()?.parse().ok()?;
            Some(Proc {
                pid,
                ppid,
                pgrp,
                zombie,
            })
        })
        .collect()
}

/// Kills and reaps the host's children that no live group leads: descendants of workers that
/// were re-parented to the host (it is a subreaper). Does nothing unless [`adopt_orphans`] ran.
pub fn sweep_orphans() {
    if !SUBREAPER.load(Ordering::SeqCst) {
        return;
    }
    let me = std::process::id() as i32;
    for _ in 0..50 {
        // Held while the orphans are killed: no group is spawned meanwhile.
        let live = live().lock().unwrap_or_else(|e| e.into_inner());
        let orphans: Vec<i32> = scan()
            .into_iter()
            .filter(|p| p.ppid == me && !live.contains(&p.pid))
            .map(|p| p.pid)
            .collect();
        if orphans.is_empty() {
            return;
        }
        for pid in orphans {
            let mut raw = 0;
            // SAFETY: signal and wait on our own (adopted) child.
            unsafe {
                libc::kill(pid, libc::SIGKILL);
                libc::waitpid(pid, &mut raw, 0);
            }
        }
    }
}

/// Watches a job for a fork bomb: the system's task count is cheap to read; the group is
/// counted when that count has grown by `TASK_SLACK` (128) over its lowest point in the job,
/// and at least every `COUNT_EVERY` (500 ms) whatever it does (other work finishing on a
/// loaded machine can hide a bomb's growth in the system's count).
pub struct ForkWatch {
    baseline: u64,
    counted: Instant,
}

/// The longest a job runs between two counts of its group.
const COUNT_EVERY: Duration = Duration::from_millis(500);

impl ForkWatch {
    /// Starts watching (at the start of a job).
    pub fn new() -> ForkWatch {
        ForkWatch {
            baseline: system_tasks().unwrap_or(0),
            counted: Instant::now(),
        }
    }

    /// Whether to count the group now, with `now` tasks on the system and `since` the last
    /// count; lowers the baseline to `now` when the system has fewer.
    fn should_count(&mut self, now: u64, since: Duration) -> bool {
        self.baseline = self.baseline.min(now);
        now >= self.baseline + TASK_SLACK || since >= COUNT_EVERY
    }

    /// The number of processes in the group when it is over [`MAX_PROCESSES`].
    pub fn over_limit(&mut self, group: &Group) -> Option<usize> {
        let now = system_tasks()?;
        if !self.should_count(now, self.counted.elapsed()) {
            return None;
        }
        let count = group.strays().len() + 1;
        if count > MAX_PROCESSES {
            return Some(count);
        }
        self.baseline = now;
        self.counted = Instant::now();
        None
    }
}

impl Default for ForkWatch {
    fn default() -> Self {
        Self::new()
    }
}

/// Tasks (threads included) on the system: the fourth field of `/proc/loadavg`, `R/T`.
pub fn system_tasks() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    text.split_whitespace()
        .nth(3)?
        .split_once('/')?
        .1
        .parse()
        .ok()
}

/// Whether a worker keeps a core busy while it should be idle. First, cheaply: is any of its
/// threads running or runnable (`R` in `/proc/<pid>/task/*/stat`)? An idle worker's threads
/// all sleep, and a spinning thread is runnable even while a loaded machine has not given it
/// a core. Then confirmed over 200 ms: a thread still runnable and at least [`BUSY_SHARE`] of a
/// core used (thread pools spin briefly before they park). Returns the share of a core used.
pub fn busy_after_job(group: &Group) -> Option<f64> {
    // Runnable twice, 2 ms apart: a thread that is only finishing its work is not.
    if !group.has_runnable_thread() {
        return None;
    }
    std::thread::sleep(Duration::from_millis(2));
    if !group.has_runnable_thread() {
        return None;
    }
    let start = Instant::now();
    let cpu = group.cpu_ns()?;
    std::thread::sleep(Duration::from_millis(200));
    let used = group.cpu_ns()?.saturating_sub(cpu) as f64;
    let share = used / start.elapsed().as_nanos().max(1) as f64;
    (share >= BUSY_SHARE && group.has_runnable_thread()).then_some(share)
}

/// Share of a core an idle worker may use after a job before it counts as left running.
pub const BUSY_SHARE: f64 = 0.1;

impl Group {
    /// Whether a thread of the leader other than its main thread (the worker's protocol loop,
    /// which runs no plugin code between calls) is running or runnable.
    pub fn has_runnable_thread(&self) -> bool {
        let Ok(tasks) = std::fs::read_dir(format!("/proc/{}/task", self.pid)) else {
            return false;
        };
        let main = self.pid.to_string();
        tasks
            .flatten()
            .filter(|t| t.file_name().to_str() != Some(main.as_str()))
            .any(|t| {
                std::fs::read_to_string(t.path().join("stat"))
                    .ok()
                    .and_then(|s| {
                        s.rsplit_once(')')
                            .map(|(_, rest)| rest.trim_start().starts_with('R'))
                    })
                    .unwrap_or(false)
            })
    }
}

/// A signal's name, or its number.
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
        libc::SIGSTOP => "SIGSTOP",
        libc::SIGTSTP => "SIGTSTP",
        libc::SIGTTIN => "SIGTTIN",
        libc::SIGTTOU => "SIGTTOU",
        _ => return format!("signal {sig}"),
    };
    name.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stopped_child_is_seen_stopped_and_a_killed_group_takes_its_children() {
        let mut cmd = Command::new("sh");
        cmd.args(["-c", "sleep 60 & kill -STOP $$; wait"]);
        let mut s = Group::spawn(&mut cmd).unwrap();
        let deadline = Instant::now() + Duration::from_secs(5);
        let stopped = loop {
            match s.group.state() {
                State::Stopped(sig) => break Some(sig),
                _ if Instant::now() > deadline => break None,
                _ => std::thread::sleep(Duration::from_millis(5)),
            }
        };
        assert_eq!(stopped, Some(libc::SIGSTOP));
        let pid = s.group.id() as i32;
        let deadline = Instant::now() + Duration::from_secs(5);
        while s.group.strays().is_empty() && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(5));
        }
        assert_eq!(s.group.strays().len(), 1, "the backgrounded sleep");
        s.group.kill();
        // Killed members not yet reaped by their new parent are zombies: they hold nothing.
        assert!(
            scan().iter().all(|p| p.pgrp != pid || p.zombie),
            "group members left"
        );
    }

    #[test]
    fn the_system_task_count_reads() {
        assert!(system_tasks().unwrap() > 0);
    }

    #[test]
    fn a_fork_bomb_is_counted_when_other_work_finishing_hides_its_growth() {
        let mut w = ForkWatch {
            baseline: 1000,
            counted: Instant::now(),
        };
        let soon = Duration::from_millis(10);
        assert!(!w.should_count(1000 + TASK_SLACK - 1, soon));
        // 400 tasks of other tests end, then the bomb adds 512: 1112 is under the job's
        // first count plus the slack, not under its lowest.
        assert!(!w.should_count(600, soon));
        assert!(w.should_count(1112, soon));
        // However quiet the system, the group is counted every COUNT_EVERY.
        assert!(w.should_count(600, COUNT_EVERY));
    }
}
