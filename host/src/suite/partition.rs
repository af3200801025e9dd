//! `--partition K/N`: one deterministic, disjoint shard of a run's plan, as nextest writes it
//! (`hash:K/N`, the default, or `count:K/N`), and the plan's fingerprint, so that shards of
//! different plans are never merged.
//!
//! Jobs are sharded in units that must run together: a renderer's render job and its sweep
//! points on one scene (the sweep's default point reuses the render row), a tessellator's
//! whole scaling series (a series stops climbing where a call got too slow), a renderer's
//! metamorphic scenes in `host stability` (each variant is judged against the base), every
//! round of both sides of one effect pair in `host effects` (the ratio is per round), and any
//! other job alone. A shard is thus the same jobs, with the same statuses, as they have in the
//! unpartitioned run.

use std::hash::Hasher;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::measure::Suite;
use crate::run::plan::Job;

/// How jobs are dealt to shards.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scheme {
    /// By a stable hash of the unit's key: a shard keeps its jobs when others are added.
    Hash,
    /// Round-robin over the units in plan order: shards of equal size.
    Count,
}

/// Shard `k` of `n` (1-based).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Partition {
    /// How jobs are dealt.
    pub scheme: Scheme,
    /// This shard, 1..=n.
    pub k: usize,
    /// How many shards.
    pub n: usize,
}

impl std::fmt::Display for Partition {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let scheme = match self.scheme {
            Scheme::Hash => "hash",
            Scheme::Count => "count",
        };
        write!(f, "{scheme}:{}/{}", self.k, self.n)
    }
}

/// Parses `K/N`, `hash:K/N` or `count:K/N` (clap value parser).
pub fn parse_partition(s: &str) -> Result<Partition, String> {
    let (scheme, rest) = match s.split_once(':') {
        Some(("hash", r)) => (Scheme::Hash, r),
        Some(("count", r)) => (Scheme::Count, r),
        Some((other, _)) => {
            return Err(format!(
                "unknown partition scheme `{other}` (hash:K/N or count:K/N)"
            ))
        }
        None => (Scheme::Hash, s),
    };
    let (k, n) = rest
        .split_once('/')
        .ok_or_else(|| format!("`{s}` is not K/N (e.g. 1/3)"))?;
    let num = |v: &str| {
        v.trim()
            .parse::<usize>()
            .map_err(|_| format!("`{s}` is not K/N (e.g. 1/3)"))
    };
    let (k, n) = (num(k)?, num(n)?);
    if n == 0 || k == 0 || k > n {
        return Err(format!("`{s}`: K must be 1..=N and N at least 1"));
    }
    Ok(Partition { scheme, k, n })
}

/// A job's stable identity across runs of the same plan: plugin, suite, scene, knobs and
/// sweep setting.
pub fn job_key(job: &Job) -> String {
    let l = &job.label;
    let knobs: Vec<String> = l.knobs.iter().map(|(k, v)| format!("{k}={v}")).collect();
    format!(
        "{}|{}|{}|{}|{}",
        l.plugin,
        l.suite.as_str(),
        l.scene,
        knobs.join(","),
        l.setting.as_deref().unwrap_or("")
    )
}

/// The unit a job is sharded with (see the module's notes).
fn unit_key(job: &Job) -> String {
    let l = &job.label;
    match l.suite {
        Suite::Render | Suite::Sweep => format!("{}|render+sweep|{}", l.plugin, l.scene),
        Suite::Scaling => format!(
            "{}|scaling|{}",
            l.plugin,
            l.primitive.as_deref().unwrap_or(&l.scene)
        ),
        Suite::Stability if l.scene.starts_with("metamorphic/") => {
            format!("{}|stability|metamorphic", l.plugin)
        }
        Suite::Effects => {
            let setting = l.setting.as_deref().unwrap_or("");
            let pair = setting.split(':').next().unwrap_or(setting);
            format!("{}|effects|{pair}", l.plugin)
        }
        _ => job_key(job),
    }
}

fn fnv(text: &str) -> u64 {
    let mut h = fnv::FnvHasher::default();
    h.write(text.as_bytes());
    h.finish()
}

/// The jobs of shard `p`, in plan order, with their plan ids.
pub fn select(jobs: Vec<Job>, p: Partition) -> Vec<Job> {
    let mut units: Vec<String> = Vec::new();
    let mut index = std::collections::HashMap::new();
    let unit_of: Vec<usize> = jobs
        .iter()
        .map(|j| {
            let key = unit_key(j);
            *index.entry(key.clone()).or_insert_with(|| {
                units.push(key);
                units.len() - 1
            })
        })
        .collect();
    let mine = in_shard(&units, p);
    jobs.into_iter()
        .zip(unit_of)
        .filter(|(_, u)| mine[*u])
        .map(|(j, _)| j)
        .collect()
}

/// Whether each of `units` (in plan order, each once) is in shard `p`.
pub fn in_shard(units: &[String], p: Partition) -> Vec<bool> {
    units
        .iter()
        .enumerate()
        .map(|(i, u)| match p.scheme {
            Scheme::Hash => (fnv(u) % p.n as u64) as usize == p.k - 1,
            Scheme::Count => i % p.n == p.k - 1,
        })
        .collect()
}

/// The plan's fingerprint: its plugins and their versions, its scenes and their contents, the
/// options that shape its numbers and its job keys, as 16 hex digits. A scene without a file
/// (generated by the run: its name, count and seed are its content, and the generator is the
/// host's version, in the options) counts by its name.
pub fn fingerprint(
    plugins: &[(String, String)],
    scenes: &[(String, Option<&Path>)],
    options: &serde_json::Value,
    jobs: &[Job],
) -> String {
    let mut h = fnv::FnvHasher::default();
    let mut put = |s: &str| {
        h.write(s.as_bytes());
        h.write_u8(0);
    };
    for (name, version) in plugins {
        put(name);
        put(version);
    }
    for (name, path) in scenes {
        put(name);
        if let Some(path) = path {
            match std::fs::read(path) {
                Ok(bytes) => {
                    let mut content = fnv::FnvHasher::default();
                    content.write(&bytes);
                    put(&format!("{:016x}", content.finish()));
                }
                Err(e) => put(&e.to_string()),
            }
        }
    }
    put(&options.to_string());
    for j in jobs {
        put(&job_key(j));
    }
    format!("{:016x}", h.finish())
}

/// The plan's fingerprint ([`fingerprint`]) from a run's options (`host run`'s, as JSON) and
/// what shapes it: not the run's name or folder, nor where the plugins and scenes lie.
pub fn plan_fingerprint(
    mut options: serde_json::Value,
    plugins: &[crate::load::LoadedPlugin],
    scenes: &[crate::run::plan::SceneEntry],
    jobs: &[crate::run::plan::Job],
) -> anyhow::Result<String> {
    if let Some(o) = options.as_object_mut() {
        for k in [
            "plugins",
            "name",
            "out",
            "partition",
            "machine",
            "memory_limit",
            "monitors",
            "monitor_table",
            "no_images",
        ] {
            o.remove(k);
        }
        if let Some(s) = o.get_mut("scenes").and_then(|s| s.as_object_mut()) {
            for k in ["assets", "font_dirs", "resource_roots"] {
                s.remove(k);
            }
        }
    }
    let names: Vec<(String, String)> = plugins
        .iter()
        .flat_map(|p| {
            let r = p
                .renderer
                .as_ref()
                .map(|i| (i.name.to_string(), i.version.to_string()));
            let t = p
                .tessellator
                .as_ref()
                .map(|i| (i.name.to_string(), i.version.to_string()));
            r.into_iter().chain(t)
        })
        .collect();
    let files: Vec<(String, Option<&Path>)> = scenes
        .iter()
        .map(|s| {
            (
                s.name.clone(),
                s.generated.is_none().then_some(s.path.as_path()),
            )
        })
        .collect();
    Ok(fingerprint(&names, &files, &options, jobs))
}

/// A plan (`host run`, `host stability`, `host effects`): the jobs of shard `p` (all without
/// one), `plan.json`'s content and `run.json`'s record. The caller writes both files.
pub(crate) fn shard_plan(
    options: serde_json::Value,
    plugins: &[crate::load::LoadedPlugin],
    scenes: &[crate::run::plan::SceneEntry],
    jobs: Vec<Job>,
    p: Option<Partition>,
) -> anyhow::Result<(Vec<Job>, PlanFile, crate::report::PlanRecord)> {
    let file = PlanFile {
        fingerprint: plan_fingerprint(options, plugins, scenes, &jobs)?,
        jobs: jobs
            .iter()
            .map(|j| PlannedJob {
                job: j.label.job.0,
                key: job_key(j),
            })
            .collect(),
    };
    let all = jobs.len();
    let jobs = match p {
        Some(p) => {
            let mine = select(jobs, p);
            crate::noteln!(
                "host: partition {p}: {} of the plan's {all} jobs",
                mine.len()
            );
            mine
        }
        None => jobs,
    };
    let record = crate::report::PlanRecord {
        fingerprint: file.fingerprint.clone(),
        jobs: all,
        partition: p.map_or_else(|| "1/1".to_string(), |p| p.to_string()),
        shard_jobs: jobs.len(),
    };
    Ok((jobs, file, record))
}

/// One job of a plan, as `plan.json` lists it: merge names the jobs a missing shard had.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PlannedJob {
    /// The job's id in the whole plan.
    pub job: u64,
    /// [`job_key`].
    pub key: String,
}

/// The whole plan of a run, written to `plan.json` beside `run.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PlanFile {
    /// [`fingerprint`].
    pub fingerprint: String,
    /// Every job of the plan, every shard's.
    pub jobs: Vec<PlannedJob>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partitions_parse_as_nextest_writes_them() {
        let p = parse_partition("2/3").unwrap();
        assert_eq!((p.scheme, p.k, p.n), (Scheme::Hash, 2, 3));
        assert_eq!(parse_partition("count:1/2").unwrap().scheme, Scheme::Count);
        assert_eq!(parse_partition("hash:3/3").unwrap().to_string(), "hash:3/3");
        for bad in ["0/3", "4/3", "1/0", "x/3", "3", "slice:1/2", ""] {
            assert!(parse_partition(bad).is_err(), "{bad}");
        }
    }
}
