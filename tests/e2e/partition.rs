//! `--partition K/N` and `host merge`: three shards merged are the unpartitioned run's job set
//! (keys and statuses); a shard of another plan, a missing shard and the same shard twice are
//! refused with one line; an interrupted shard resumes without duplicates; two machines merge
//! side by side. Slurm: a 3-task job array on a single-node cluster started here. Stability
//! and effects shards merge into the whole run's verdicts and pairs.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::support::{host, root, rows};

/// The job set of a run folder: (job id, plugin, suite, scene, knobs, setting) -> status kind.
fn job_set(dir: &Path) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    for r in rows(dir) {
        let key = format!(
            "{}|{}|{}|{}|{}|{}",
            r["job"], r["plugin"], r["suite"], r["scene"], r["knobs"], r["setting"]
        );
        let old = out.insert(key.clone(), r["status_kind"].as_str().unwrap().to_string());
        assert!(old.is_none(), "{key} twice in {}", dir.display());
    }
    out
}

/// Asserts two job sets are equal, naming only the jobs that differ.
fn same_jobs(got: &BTreeMap<String, String>, want: &BTreeMap<String, String>) {
    let diff: Vec<String> = got
        .keys()
        .chain(want.keys())
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .filter(|k| got.get(*k) != want.get(*k))
        .map(|k| format!("{k}: {:?} vs {:?}", got.get(k), want.get(k)))
        .collect();
    assert!(diff.is_empty(), "job sets differ:\n{}", diff.join("\n"));
}

fn thesis() -> String {
    root().join("../shared/corpus/thesis").display().to_string()
}

/// The quick `host run` options of these tests: resvg and lyon on the thesis corpus, every
/// suite, small.
fn quick_options() -> Vec<String> {
    [
        "--plugin",
        "resvg",
        "--plugin",
        "lyon",
        "--assets",
        &thesis(),
        "--frames",
        "3",
        "--dry",
        "1",
        "--size",
        "128",
        "--scaling-max",
        "50",
        "--no-host-cost",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

/// The plan of these tests: [`quick_options`] on the thesis corpus and assets/.
fn plan_args(out: &Path) -> Vec<String> {
    let mut args = vec!["run".to_string()];
    args.extend(quick_options());
    args.extend(
        [
            "--assets",
            root().join("assets").to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]
        .map(String::from),
    );
    args
}

fn run_plan(out: &Path, extra: &[&str]) -> crate::support::Run {
    let mut args = plan_args(out);
    args.extend(extra.iter().map(|s| s.to_string()));
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    host(&refs, None)
}

#[test]
fn three_shards_merge_into_the_unpartitioned_job_set_and_other_plans_are_refused() {
    let out = tempfile::tempdir().unwrap();
    let o = out.path();
    run_plan(o, &["--name", "whole"]).ok();
    let whole = job_set(&o.join("whole"));
    let mut sizes = vec![];
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let name = format!("s{k}");
        let run = run_plan(o, &["--partition", &shard, "--name", &name]);
        run.ok();
        assert!(
            run.stderr().contains(&format!("partition hash:{k}/3")),
            "{}",
            run.stderr()
        );
        let set = job_set(&o.join(&name));
        sizes.push(set.len());
        let info: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(o.join(&name).join("run.json")).unwrap())
                .unwrap();
        assert_eq!(info["plan"]["partition"], format!("hash:{k}/3"));
        assert_eq!(info["plan"]["jobs"].as_u64().unwrap() as usize, whole.len());
    }
    // Disjoint and complete: the sizes add up, and no shard is the whole.
    assert_eq!(sizes.iter().sum::<usize>(), whole.len(), "{sizes:?}");
    assert!(sizes.iter().all(|&n| n > 0 && n < whole.len()), "{sizes:?}");
    let shards: Vec<String> = (1..=3)
        .map(|k| o.join(format!("s{k}")).display().to_string())
        .collect();
    let merged = o.join("merged");
    let mut args = vec!["merge", merged.to_str().unwrap()];
    args.extend(shards.iter().map(String::as_str));
    let text = host(&args, None).ok();
    assert!(
        text.contains(&format!("merged {} rows from 3 runs", whole.len())),
        "{text}"
    );
    same_jobs(&job_set(&merged), &whole);
    for r in rows(&merged) {
        assert!(
            r["origin"]["shard"].as_str().unwrap().starts_with("hash:"),
            "{r}"
        );
    }
    for file in ["summary.csv", "report.html", "run.json", "plan.json"] {
        assert!(merged.join(file).is_file(), "{file}");
    }
    // A fourth shard of another plan (another warm-up) is refused with one line.
    run_plan(
        o,
        &["--partition", "2/3", "--name", "other", "--warmup", "2"],
    )
    .ok();
    let other = o.join("other");
    let bad = o.join("bad");
    let run = host(
        &[
            "merge",
            bad.to_str().unwrap(),
            &shards[0],
            other.to_str().unwrap(),
            &shards[2],
        ],
        None,
    );
    assert_eq!(run.code(), Some(1));
    assert_eq!(run.stderr().trim().lines().count(), 1, "{}", run.stderr());
    assert!(
        run.stderr().contains("a different plan"),
        "{}",
        run.stderr()
    );
    assert!(!bad.exists());
    // A missing shard is named, with jobs it had.
    let run = host(
        &["merge", bad.to_str().unwrap(), &shards[0], &shards[2]],
        None,
    );
    assert_eq!(run.code(), Some(1));
    assert!(
        run.stderr().contains("shard hash:2/3 missing") && run.stderr().contains("e.g. "),
        "{}",
        run.stderr()
    );
    // The same shard twice holds the same jobs twice.
    let run = host(
        &[
            "merge",
            bad.to_str().unwrap(),
            &shards[0],
            &shards[0],
            &shards[1],
            &shards[2],
        ],
        None,
    );
    assert_eq!(run.code(), Some(1));
    assert!(run.stderr().contains("is in both"), "{}", run.stderr());
}

#[test]
fn an_interrupted_shard_resumes_without_duplicates_and_two_machines_merge_side_by_side() {
    let out = tempfile::tempdir().unwrap();
    let o = out.path();
    // Shard 1 of 2 stops at its first line of output (its reader went away), then resumes.
    let mut args = plan_args(o);
    args.extend(["--partition", "1/2", "--name", "a1"].map(String::from));
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let (status, _) = crate::run::host_into_closed_pipe(&refs, false);
    assert!(status.success());
    let a1 = o.join("a1");
    let info = std::fs::read_to_string(a1.join("run.json")).unwrap();
    assert!(info.contains("\"interrupted\""), "{info}");
    // An unfinished shard is not merged.
    let early = o.join("early");
    let run = host(
        &["merge", early.to_str().unwrap(), a1.to_str().unwrap()],
        None,
    );
    assert!(
        run.stderr().contains("--resume") && run.stderr().contains("interrupted"),
        "{}",
        run.stderr()
    );
    host(&["run", "--resume", a1.to_str().unwrap()], None).ok();
    job_set(&a1); // no job twice
    run_plan(o, &["--partition", "2/2", "--name", "a2"]).ok();
    // The same plan on "another machine": the whole of it at once.
    run_plan(o, &["--machine", "bench-b", "--name", "b"]).ok();
    let whole = job_set(&o.join("b"));
    let merged = o.join("both");
    let text = host(
        &[
            "merge",
            merged.to_str().unwrap(),
            a1.to_str().unwrap(),
            o.join("a2").to_str().unwrap(),
            o.join("b").to_str().unwrap(),
        ],
        None,
    )
    .ok();
    assert!(text.contains("2 machines"), "{text}");
    let here = machine_dirs(&merged);
    assert_eq!(here.len(), 2, "{here:?}");
    for dir in &here {
        same_jobs(&job_set(dir), &whole);
    }
    let side = std::fs::read_to_string(merged.join("side_by_side.csv")).unwrap();
    assert!(side.starts_with("job,plugin,suite,scene,setting,machine,status,median_ms"));
    assert!(side.contains(",bench-b,"), "{side}");
    let html = std::fs::read_to_string(merged.join("report.html")).unwrap();
    assert!(html.contains("bench-b") && html.contains("Machines"));
    let machines = std::fs::read_to_string(merged.join("machines.csv")).unwrap();
    assert!(machines.lines().count() >= 5, "{machines}");
}

fn machine_dirs(merged: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(merged.join("machines"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

/// Whether this machine can run a local Slurm: its daemons installed and root to start them.
fn slurm_missing() -> Option<String> {
    for tool in ["slurmctld", "slurmd", "munged", "sbatch", "sinfo"] {
        let found = std::env::var_os("PATH")
            .map(|p| std::env::split_paths(&p).any(|d| d.join(tool).is_file()))
            .unwrap_or(false)
            || Path::new("/usr/sbin").join(tool).is_file();
        if !found {
            return Some(format!(
                "{tool} is not installed (apt-get install slurm-wlm munge)"
            ));
        }
    }
    // SAFETY: geteuid has no preconditions.
    if unsafe { libc::geteuid() } != 0 {
        return Some("the local Slurm daemons need root".into());
    }
    None
}

#[test]
fn a_slurm_job_array_runs_the_shards_and_its_merge_job_equals_the_unpartitioned_run() {
    if let Some(why) = slurm_missing() {
        eprintln!("skipped: {why}");
        return;
    }
    let cluster = tempfile::tempdir().unwrap();
    let script = root().join("tests/scripts/slurm-local.sh");
    let up = std::process::Command::new("bash")
        .arg(&script)
        .arg("start")
        .arg(cluster.path())
        .env(
            "PATH",
            format!("/usr/sbin:{}", std::env::var("PATH").unwrap_or_default()),
        )
        .output()
        .unwrap();
    assert!(
        up.status.success(),
        "slurm did not start: {}",
        String::from_utf8_lossy(&up.stderr)
    );
    let conf = cluster.path().join("slurm.conf");
    struct Down<'a>(&'a Path, &'a Path);
    impl Drop for Down<'_> {
        fn drop(&mut self) {
            let _ = std::process::Command::new("bash")
                .arg(self.0)
                .arg("stop")
                .arg(self.1)
                .status();
        }
    }
    let _down = Down(&script, cluster.path());
    let started = std::time::Instant::now();
    let out = tempfile::tempdir().unwrap();
    let o = out.path().join("slurm");
    let options = quick_options();
    let submit = std::process::Command::new("bash")
        .arg(root().join("host/contrib/slurm/submit.sh"))
        .arg(&o)
        .arg("3")
        .args(&options)
        .current_dir(root())
        .env("SLURM_CONF", &conf)
        .env("VGPU_HOST", crate::support::host_bin())
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&submit.stdout).to_string();
    assert!(
        submit.status.success() && said.starts_with("array "),
        "{said} {}",
        String::from_utf8_lossy(&submit.stderr)
    );
    // The merge job runs after the array: wait for its run folder.
    let merged = o.join("merged");
    while !merged.join("report.html").is_file() {
        assert!(
            started.elapsed().as_secs() < 300,
            "no merge after 300 s; merge.out: {}",
            std::fs::read_to_string(o.join("merge.out")).unwrap_or_default()
        );
        std::thread::sleep(std::time::Duration::from_millis(500));
    }
    // The unpartitioned run, here.
    let mut whole = vec!["run"];
    whole.extend(options.iter().map(String::as_str));
    let whole_out = out.path().join("whole");
    whole.extend(["--out", whole_out.to_str().unwrap(), "--name", "w"]);
    host(&whole, None).ok();
    same_jobs(&job_set(&merged), &job_set(&whole_out.join("w")));
    let shards: std::collections::BTreeSet<String> = rows(&merged)
        .iter()
        .map(|r| r["origin"]["shard"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(shards.len(), 3, "{shards:?}");
    eprintln!(
        "slurm: 3-task array and merge in {:.1} s",
        started.elapsed().as_secs_f64()
    );
}

#[test]
fn conformance_shards_gate_on_their_own_tests_and_merge_into_the_whole_verdicts() {
    let corpus = root().join("../shared/corpus/resvg");
    let out = tempfile::tempdir().unwrap();
    let o = out.path().to_str().unwrap();
    let baseline = out.path().join("baseline.csv");
    let base = [
        "conformance",
        "--plugin",
        "resvg",
        "--corpus",
        corpus.to_str().unwrap(),
        "--filter",
        "shapes/rect/",
        "--no-direct",
        "--out",
        o,
    ];
    host(
        &[
            &base[..],
            &[
                "--name",
                "whole",
                "--save-baseline",
                baseline.to_str().unwrap(),
            ],
        ]
        .concat(),
        None,
    )
    .ok();
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let name = format!("c{k}");
        let text = host(
            &[
                &base[..],
                &[
                    "--partition",
                    &shard,
                    "--name",
                    &name,
                    "--baseline",
                    baseline.to_str().unwrap(),
                ],
            ]
            .concat(),
            None,
        )
        .ok();
        // Each shard is judged on its own tests: the others are not missing.
        assert!(
            text.contains("0 regressions") && text.contains("0 of its tests not run"),
            "{text}"
        );
    }
    let merged = out.path().join("merged");
    let shards: Vec<String> = (1..=3).map(|k| format!("{o}/c{k}")).collect();
    let mut args = vec!["merge", merged.to_str().unwrap()];
    args.extend(shards.iter().map(String::as_str));
    host(&args, None).ok();
    let lines = |p: &Path| {
        let mut v: Vec<String> = std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .map(str::to_string)
            .collect();
        v.sort();
        v
    };
    assert_eq!(
        lines(&merged.join("conformance.csv")),
        lines(&out.path().join("whole/conformance.csv"))
    );
    assert!(merged.join("report.html").is_file() && merged.join("plots/conformance.svg").is_file());
    let run = host(
        &["merge", &format!("{o}/bad"), &shards[0], &shards[1]],
        None,
    );
    assert!(
        run.stderr().contains("shard hash:3/3 missing"),
        "{}",
        run.stderr()
    );
}

/// The lines of a CSV file, sorted, keeping only the columns `keep` (by index).
fn csv_lines(path: &Path, keep: &[usize]) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut v: Vec<String> = text
        .lines()
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            keep.iter()
                .map(|&i| cells.get(i).copied().unwrap_or(""))
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect();
    v.sort();
    v
}

#[test]
fn stability_and_effects_shards_merge_into_the_whole_analysis() {
    let out = tempfile::tempdir().unwrap();
    let o = out.path().to_str().unwrap();
    let merge = |name: &str, shards: &[String]| {
        let merged = out.path().join(name);
        let mut args = vec!["merge", merged.to_str().unwrap()];
        args.extend(shards.iter().map(String::as_str));
        host(&args, None).ok();
        merged
    };
    // Stability: every verdict, metamorphic step included, as the whole run has them.
    let st = [
        "stability",
        "--plugin",
        "resvg",
        "--plugin",
        "lyon",
        "--out",
        o,
    ];
    host(&[&st[..], &["--name", "st"]].concat(), None).ok();
    let mut shards = Vec::new();
    for k in 1..=2 {
        let name = format!("st{k}");
        let text = host(
            &[
                &st[..],
                &["--name", &name, "--partition", &format!("{k}/2")],
            ]
            .concat(),
            None,
        )
        .ok();
        assert!(text.contains("results:"), "{text}");
        shards.push(format!("{o}/{name}"));
    }
    let merged = merge("st-merged", &shards);
    same_jobs(&job_set(&merged), &job_set(&out.path().join("st")));
    // plugin, role, case, status, verdict, mean error, differing share.
    let cols = [0, 1, 2, 3, 4, 5, 6];
    assert_eq!(
        csv_lines(&merged.join("stability.csv"), &cols),
        csv_lines(&out.path().join("st/stability.csv"), &cols)
    );
    assert!(csv_lines(&merged.join("stability.csv"), &[2])
        .iter()
        .any(|c| c.starts_with("metamorphic")));
    assert!(merged.join("plots/stability.svg").is_file());
    let page = std::fs::read_to_string(merged.join("report.html")).unwrap();
    assert!(
        page.contains("Metamorphic breakdown"),
        "not the stability report"
    );
    // Effects: the same pairs and rounds, each effect's both sides in one shard.
    let ef = [
        "effects", "--plugin", "resvg", "--rounds", "2", "--frames", "3", "--shapes", "10",
        "--out", o,
    ];
    host(&[&ef[..], &["--name", "ef"]].concat(), None).ok();
    let mut shards = Vec::new();
    for k in 1..=3 {
        let name = format!("ef{k}");
        host(
            &[
                &ef[..],
                &["--name", &name, "--partition", &format!("{k}/3")],
            ]
            .concat(),
            None,
        )
        .ok();
        shards.push(format!("{o}/{name}"));
    }
    let merged = merge("ef-merged", &shards);
    same_jobs(&job_set(&merged), &job_set(&out.path().join("ef")));
    // plugin, effect, rounds, status: timings differ from run to run, what was measured not.
    let cols = [0, 1, 3, 9];
    let whole = csv_lines(&out.path().join("ef/effects.csv"), &cols);
    assert_eq!(csv_lines(&merged.join("effects.csv"), &cols), whole);
    assert!(whole.iter().any(|l| l.ends_with(",2,ok")), "{whole:?}");
    // A stability shard and an effects shard are two plans.
    let run = host(
        &[
            "merge",
            &format!("{o}/mixed"),
            &format!("{o}/st1"),
            &format!("{o}/ef1"),
        ],
        None,
    );
    assert!(
        run.stderr().contains("a different plan"),
        "{}",
        run.stderr()
    );
    assert!(!out.path().join("mixed").exists());
}
