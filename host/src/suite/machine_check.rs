//! `host check-machine`: is this machine steady enough now to time plugins on, and to compare
//! two runs at `host compare`'s threshold? It watches the machine as a measuring worker sees
//! it: one thread reads the core gauge ([`crate::run::gauge::core_gauge`]) back to back for
//! `--seconds`, a millisecond slice at a time, and `/proc/stat` says what the hypervisor stole
//! and what other processes ran meanwhile. The verdict applies the rules a run's rows are
//! judged by ([`crate::run::noise`], [`crate::report::compare::CORE_DIFFERS`]), so that a
//! maintainer can tell before a run, or beside a surprising comparison, whether the machine
//! or the plugin moved.

use anyhow::Result;
use clap::Args;
use serde::Serialize;
use std::time::{Duration, Instant};

use crate::report::compare::CORE_DIFFERS;
use crate::run::gauge::{core_gauge, fast_of, SampleClock, GAUGE_KIND, INTERRUPTED, SLOW_CORE};
use crate::run::noise::{OTHERS_CORES, STEAL_CORES};
use crate::suite::Outcome;

/// `host check-machine`.
#[derive(Debug, Args)]
pub struct CheckMachineArgs {
    /// How long to watch the machine, seconds.
    #[arg(long, default_value_t = 10, value_parser = crate::suite::options::parse_seconds)]
    pub seconds: u64,
    /// Print one JSON document (`vgpu-bench/machine`) instead of the text.
    #[arg(long)]
    pub json: bool,
}

/// The share of the watched time the core must run within [`CORE_DIFFERS`] of its fast speed
/// for the machine to be steady: two runs' rows are judged by `compare` only where their
/// gauges are that close, so on a machine steady this share of the time most of them are.
pub const STEADY_SHARE: f64 = 0.90;

/// One millisecond slice of gauges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slice {
    /// The median gauge in the slice, ns.
    pub gauge_ns: f64,
    /// Whether the thread was off its CPU for over [`INTERRUPTED`] of the slice.
    pub interrupted: bool,
    /// The virtual CPU the slice ended on.
    pub cpu: i32,
}

/// One virtual CPU's slices.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct CpuSpeed {
    /// The CPU's number.
    pub cpu: i32,
    /// Its slices.
    pub slices: usize,
    /// Their median gauge, ns.
    pub median_ns: f64,
}

/// What `host check-machine` found.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct MachineCheck {
    /// Seconds watched.
    pub seconds: f64,
    /// Millisecond slices read.
    pub slices: usize,
    /// The gauge's kind ([`GAUGE_KIND`]), as rows record it.
    pub gauge_kind: u32,
    /// The fast speed: [`fast_of`] the slices' gauges, ns.
    pub fast_ns: f64,
    /// The slices' median gauge, ns.
    pub median_ns: f64,
    /// Share of slices within [`CORE_DIFFERS`] of the fast speed.
    pub steady_share: f64,
    /// Share of slices over [`SLOW_CORE`] times the fast speed (a row's samples taken then
    /// are left out, and a row measured then is `noisy`).
    pub slow_share: f64,
    /// Share of slices whose thread lost its CPU.
    pub interrupted_share: f64,
    /// CPU stolen by the hypervisor, in cores.
    pub steal_cores: f64,
    /// Other processes' CPU use, in cores.
    pub others_cores: f64,
    /// 1-minute load average after.
    pub load: f64,
    /// Each virtual CPU the thread ran on.
    pub cpus: Vec<CpuSpeed>,
    /// Whether the machine was steady: no reason below.
    pub steady: bool,
    /// Why not, one line each.
    pub reasons: Vec<String>,
}

/// Reads slices for `seconds`.
fn watch(seconds: f64) -> Vec<Slice> {
    let until = Instant::now() + Duration::from_secs_f64(seconds);
    let mut slices = Vec::with_capacity((seconds * 1000.0) as usize);
    let mut gauges = Vec::with_capacity(256);
    while Instant::now() < until {
        gauges.clear();
        let clock = SampleClock::start();
        while clock.wall_ns() < 1_000_000 {
            gauges.push(core_gauge());
        }
        let (wall, off) = (clock.wall_ns(), clock.off_ns());
        gauges.sort_unstable();
        // SAFETY: sched_getcpu has no preconditions.
        let cpu = unsafe { libc::sched_getcpu() };
        slices.push(Slice {
            gauge_ns: gauges[gauges.len() / 2] as f64,
            interrupted: off as f64 > wall as f64 * INTERRUPTED,
            cpu,
        });
    }
    slices
}

/// Judges `slices` watched over `seconds`, with the steal, other processes' use (in cores) and
/// the load seen meanwhile. `None` without slices.
pub fn judge(
    slices: &[Slice],
    seconds: f64,
    steal_cores: f64,
    others_cores: f64,
    load: f64,
) -> Option<MachineCheck> {
    let mut sorted: Vec<f64> = slices.iter().map(|s| s.gauge_ns).collect();
    sorted.sort_by(f64::total_cmp);
    let fast = fast_of(&sorted).filter(|&f| f > 0.0)?;
    let share = |f: &dyn Fn(&Slice) -> bool| {
        slices.iter().filter(|s| f(s)).count() as f64 / slices.len() as f64
    };
    let steady_share = share(&|s| s.gauge_ns <= fast * (1.0 + CORE_DIFFERS));
    let slow_share = share(&|s| s.gauge_ns > fast * SLOW_CORE);
    let interrupted_share = share(&|s| s.interrupted);
    let mut cpus: Vec<i32> = slices.iter().map(|s| s.cpu).collect();
    cpus.sort_unstable();
    cpus.dedup();
    let cpus = cpus
        .into_iter()
        .map(|cpu| {
            let mut g: Vec<f64> = slices
                .iter()
                .filter(|s| s.cpu == cpu)
                .map(|s| s.gauge_ns)
                .collect();
            g.sort_by(f64::total_cmp);
            CpuSpeed {
                cpu,
                slices: g.len(),
                median_ns: g[g.len() / 2],
            }
        })
        .collect();
    let mut reasons = Vec::new();
    if steady_share < STEADY_SHARE {
        reasons.push(format!(
            "the core ran within {:.0}% of its fast speed ({:.2} us a burst) {:.0}% of the \
             time, and over {SLOW_CORE}x slower {:.0}% of it: compare judges two rows only \
             where their gauges are within {:.0}%, and a row measured at over {SLOW_CORE}x is \
             noisy",
            CORE_DIFFERS * 100.0,
            fast / 1000.0,
            steady_share * 100.0,
            slow_share * 100.0,
            CORE_DIFFERS * 100.0,
        ));
    }
    if steal_cores >= STEAL_CORES {
        reasons.push(format!(
            "the hypervisor stole {:.0}% of a core (a job's rows are noisy past {:.0}%)",
            steal_cores * 100.0,
            STEAL_CORES * 100.0
        ));
    }
    if others_cores >= OTHERS_CORES {
        reasons.push(format!(
            "other processes used {:.0}% of a core (a job's rows are noisy past {:.0}%)",
            others_cores * 100.0,
            OTHERS_CORES * 100.0
        ));
    }
    Some(MachineCheck {
        seconds,
        slices: slices.len(),
        gauge_kind: GAUGE_KIND,
        fast_ns: fast,
        median_ns: sorted[sorted.len() / 2],
        steady_share,
        slow_share,
        interrupted_share,
        steal_cores,
        others_cores,
        load,
        cpus,
        steady: reasons.is_empty(),
        reasons,
    })
}

/// The text `host check-machine` prints.
pub fn render(c: &MachineCheck) -> String {
    let us = |ns: f64| ns / 1000.0;
    let mut s = format!(
        "watched {:.1} s, one thread, {} slices of 1 ms: the core gauge (kind {}) read {:.2} us \
         a burst at its fast speed, {:.2} us at the median ({:.2}x)\n",
        c.seconds,
        c.slices,
        c.gauge_kind,
        us(c.fast_ns),
        us(c.median_ns),
        c.median_ns / c.fast_ns
    );
    s += &format!(
        "  within {:.0}% of the fast speed: {:.0}% of the time; over {SLOW_CORE}x: {:.0}%; \
         thread off its CPU: {:.1}%\n",
        CORE_DIFFERS * 100.0,
        c.steady_share * 100.0,
        c.slow_share * 100.0,
        c.interrupted_share * 100.0
    );
    let per_cpu: Vec<String> = c
        .cpus
        .iter()
        .map(|p| {
            format!(
                "cpu {} {:.2} us ({} slices)",
                p.cpu,
                us(p.median_ns),
                p.slices
            )
        })
        .collect();
    s += &format!("  median by CPU: {}\n", per_cpu.join(", "));
    s += &format!(
        "  steal {:.1}% of a core, other processes {:.1}% of a core, load {:.2}\n",
        c.steal_cores * 100.0,
        c.others_cores * 100.0,
        c.load
    );
    if c.steady {
        s += "steady: runs timed now are comparable at compare's threshold\n";
    } else {
        s += "unsteady:\n";
        for r in &c.reasons {
            s += &format!("  - {r}\n");
        }
        s += "  timings taken now are flagged noisy where it shows; to compare runs from such \
              a machine, repeat each side and join them (`host compare OLD NEW --also-old OLD2 \
              --also-new NEW2`), or run where this says steady\n";
    }
    s
}

/// `host check-machine`: exit 0 when steady, 4 when not.
pub fn run(args: &CheckMachineArgs) -> Result<Outcome> {
    let seconds = args.seconds as f64;
    let before = crate::run::noise::probe(None);
    let slices = watch(seconds);
    let after = crate::run::noise::probe(None);
    let (i, _, _) = crate::run::noise::judge(&before, &after, &[], false, None, None);
    let check = judge(
        &slices,
        seconds,
        i.steal_cores,
        i.others_cores,
        i.load_after,
    )
    .ok_or_else(|| anyhow::anyhow!("no gauge could be read in {seconds} s"))?;
    if args.json {
        let mut doc = serde_json::to_value(&check)?;
        let obj = doc.as_object_mut().expect("an object");
        obj.insert("schema".into(), "vgpu-bench/machine".into());
        obj.insert(
            "schema_version".into(),
            crate::report::SCHEMA_VERSION.into(),
        );
        crate::outln!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        crate::outln!("{}", render(&check).trim_end());
    }
    Ok(if check.steady {
        Outcome::Done
    } else {
        Outcome::Unsteady
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slices(gauges: &[(f64, usize)]) -> Vec<Slice> {
        gauges
            .iter()
            .flat_map(|&(g, n)| {
                std::iter::repeat_n(
                    Slice {
                        gauge_ns: g,
                        interrupted: false,
                        cpu: 0,
                    },
                    n,
                )
            })
            .collect()
    }

    #[test]
    fn a_core_at_one_speed_is_steady_and_one_mostly_slow_is_not() {
        let steady = judge(&slices(&[(5300.0, 95), (5600.0, 5)]), 1.0, 0.0, 0.0, 0.1).unwrap();
        assert!(steady.steady, "{:?}", steady.reasons);
        assert_eq!((steady.steady_share, steady.slow_share), (1.0, 0.0));
        assert!(render(&steady).contains("steady: runs timed now are comparable"));

        // The VM this was built on: its fast speed a few seconds a minute, slower the rest.
        let slow = judge(
            &slices(&[(5300.0, 6), (6600.0, 30), (7800.0, 64)]),
            1.0,
            0.0,
            0.0,
            1.0,
        )
        .unwrap();
        assert!(!slow.steady);
        assert_eq!(slow.fast_ns, 5300.0);
        assert!(
            (slow.steady_share - 0.06).abs() < 1e-9,
            "{}",
            slow.steady_share
        );
        assert!((slow.slow_share - 0.64).abs() < 1e-9, "{}", slow.slow_share);
        assert!(
            slow.reasons[0].contains("6% of the time"),
            "{}",
            slow.reasons[0]
        );
        assert!(render(&slow).contains("--also-old"));
    }

    #[test]
    fn steal_and_other_processes_make_it_unsteady_at_a_steady_speed() {
        let s = slices(&[(5300.0, 100)]);
        let stolen = judge(&s, 1.0, 0.08, 0.0, 0.5).unwrap();
        assert!(!stolen.steady);
        assert_eq!(stolen.reasons.len(), 1);
        assert!(
            stolen.reasons[0].contains("stole 8%"),
            "{:?}",
            stolen.reasons
        );
        let busy = judge(&s, 1.0, 0.0, 0.9, 2.0).unwrap();
        assert!(
            busy.reasons[0].contains("other processes used 90%"),
            "{:?}",
            busy.reasons
        );
        assert!(judge(&[], 1.0, 0.0, 0.0, 0.0).is_none());
    }
}
