//! The file reporter: writes `run.json`'s rows to `measurements.jsonl` and `frames.csv` as jobs
//! finish, and at the end every CSV, the worst diffs and the profile of the scenes.

use std::fs::File;
use std::io::{BufWriter, Write};

use crate::measure::Row;
use crate::report::csvfiles::{write_summary_csv, write_tessellation_csvs};
use crate::report::sweep::write_sweep;
use crate::run::event::{Event, Reporter};
use crate::scene::profile::Profile;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Writes the results folder as rows arrive: `measurements.jsonl` and `frames.csv` per row
/// (flushed before the next job starts), `summary.csv` at the end.
pub struct FileReporter {
    run_dir: PathBuf,
    /// Per monitor: its CSV and the channel columns of its header.
    monitors: BTreeMap<String, (csv::Writer<File>, Vec<String>)>,
    jsonl: BufWriter<File>,
    /// `frames.csv`, opened with the first job that has wet frames.
    frames: Option<csv::Writer<File>>,
    /// The first write error, if any: reported once at the end.
    pub error: Option<String>,
    /// Jobs whose rows were written, and whether one was written twice (measured again:
    /// `frames.csv` is then rebuilt from the final rows at the end).
    written: std::collections::HashSet<crate::run::protocol::JobId>,
    rewritten: bool,
    /// Rows judged again at the run's end ([`Event::Rejudged`]): each replaces its job's last
    /// line of `measurements.jsonl` when the run finishes, unless the job was measured again
    /// after it (its new line is then the final row).
    rejudged: BTreeMap<u64, Row>,
}

impl FileReporter {
    /// Opens the files in `run_dir`, empty.
    pub fn create(run_dir: &Path) -> std::io::Result<FileReporter> {
        FileReporter::resume(run_dir, &[])
    }

    /// Opens the files of a run being resumed: `measurements.jsonl` (already cut back to its
    /// complete rows, see [`read_rows`](crate::report::read_rows)) is appended to, `frames.csv` is rebuilt from `done`.
    pub fn resume(run_dir: &Path, done: &[Row]) -> std::io::Result<FileReporter> {
        let jsonl = BufWriter::new(
            File::options()
                .create(true)
                .append(true)
                .open(run_dir.join("measurements.jsonl"))?,
        );
        // Rebuilt from the rows kept (a run with no wet frames has no frames.csv).
        match std::fs::remove_file(run_dir.join("frames.csv")) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
            _ => {}
        }
        let mut me = FileReporter {
            run_dir: run_dir.to_path_buf(),
            monitors: BTreeMap::new(),
            jsonl,
            frames: None,
            error: None,
            written: done.iter().map(|r| r.label.job).collect(),
            rewritten: false,
            rejudged: BTreeMap::new(),
        };
        for row in done {
            me.write_frames(row)?;
        }
        if let Some(f) = &mut me.frames {
            f.flush()?;
        }
        Ok(me)
    }

    fn write_frames(&mut self, row: &Row) -> std::io::Result<()> {
        if row.frames_ns.is_empty() {
            return Ok(());
        }
        if self.frames.is_none() {
            let mut w = csv::Writer::from_path(self.run_dir.join("frames.csv"))?;
            w.write_record(["job", "plugin", "scene", "frame", "frame_ns"])?;
            self.frames = Some(w);
        }
        let frames = self.frames.as_mut().expect("opened above");
        for (i, ns) in row.frames_ns.iter().enumerate() {
            frames.write_record([
                row.label.job.0.to_string(),
                row.label.plugin.clone(),
                row.label.scene.clone(),
                i.to_string(),
                ns.to_string(),
            ])?;
        }
        Ok(())
    }

    /// `frames.csv` again from the final rows.
    fn rebuild_frames(&mut self, rows: &[Row]) -> std::io::Result<()> {
        self.frames = None;
        match std::fs::remove_file(self.run_dir.join("frames.csv")) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(e),
            _ => {}
        }
        for row in rows {
            self.write_frames(row)?;
        }
        match &mut self.frames {
            Some(f) => f.flush(),
            None => Ok(()),
        }
    }

    /// Replaces the last line of each rejudged job in `measurements.jsonl` with its final row
    /// (one line per job stays one line per job), by writing the file anew and renaming it.
    fn apply_rejudged(&mut self) -> std::io::Result<()> {
        if self.rejudged.is_empty() {
            return Ok(());
        }
        self.jsonl.flush()?;
        let path = self.run_dir.join("measurements.jsonl");
        let text = std::fs::read_to_string(&path)?;
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let job_of = |line: &str| {
            serde_json::from_str::<serde_json::Value>(line)
                .ok()?
                .get("job")?
                .as_u64()
        };
        for (job, row) in std::mem::take(&mut self.rejudged) {
            if let Some(k) = lines.iter().rposition(|l| job_of(l) == Some(job)) {
                lines[k] = serde_json::to_string(&row)?;
            }
        }
        let tmp = self.run_dir.join("measurements.jsonl.tmp");
        let mut f = BufWriter::new(File::create(&tmp)?);
        for l in &lines {
            f.write_all(l.as_bytes())?;
            f.write_all(b"\n")?;
        }
        f.flush()?;
        f.get_ref().sync_data()?;
        std::fs::rename(&tmp, &path)?;
        self.jsonl = BufWriter::new(File::options().append(true).open(&path)?);
        Ok(())
    }

    fn write_row(&mut self, row: &Row) -> std::io::Result<()> {
        self.rewritten |= !self.written.insert(row.label.job);
        serde_json::to_writer(&mut self.jsonl, row)?;
        self.jsonl.write_all(b"\n")?;
        self.jsonl.flush()?;
        self.jsonl.get_ref().sync_data()?;
        self.write_frames(row)?;
        match &mut self.frames {
            Some(f) => f.flush(),
            None => Ok(()),
        }
    }

    /// Appends one job's samples to `monitors/<monitor>.csv` (timestamp, job, values).
    fn write_monitor(
        &mut self,
        row: &Row,
        samples: &[crate::run::monitor::MonitorSample],
    ) -> std::io::Result<()> {
        for s in samples {
            if !self.monitors.contains_key(&s.monitor) {
                let dir = self.run_dir.join("monitors");
                std::fs::create_dir_all(&dir)?;
                let path = dir.join(format!("{}.csv", s.monitor));
                // A resumed run appends under the header it already has.
                let existing = File::open(&path).ok().and_then(|f| {
                    use std::io::BufRead;
                    let header = std::io::BufReader::new(f).lines().next()?.ok()?;
                    Some(
                        header
                            .split(',')
                            .skip(5)
                            .map(str::to_string)
                            .collect::<Vec<_>>(),
                    )
                });
                let file = File::options().create(true).append(true).open(&path)?;
                let mut w = csv::WriterBuilder::new().flexible(true).from_writer(file);
                let channels = match existing {
                    Some(c) => c,
                    None => {
                        let channels: Vec<String> = s.values.iter().map(|v| v.0.clone()).collect();
                        let mut header = vec![
                            "job".to_string(),
                            "plugin".into(),
                            "scene".into(),
                            "due_ms".into(),
                            "late_ms".into(),
                        ];
                        header.extend(channels.iter().cloned());
                        w.write_record(&header)?;
                        channels
                    }
                };
                self.monitors.insert(s.monitor.clone(), (w, channels));
            }
            let (w, channels) = self.monitors.get_mut(&s.monitor).expect("inserted above");
            let mut rec = vec![
                row.label.job.0.to_string(),
                row.label.plugin.clone(),
                row.label.scene.clone(),
                format!("{:.3}", s.due_ms),
                format!("{:.3}", s.late_ms),
            ];
            // Each value under its own column; a channel missing from a sample stays empty.
            rec.extend(channels.iter().map(|c| {
                s.values
                    .iter()
                    .find(|v| &v.0 == c)
                    .map(|v| format!("{:.3}", v.1))
                    .unwrap_or_default()
            }));
            w.write_record(&rec)?;
        }
        for (w, _) in self.monitors.values_mut() {
            w.flush()?;
        }
        Ok(())
    }

    fn note(&mut self, r: std::io::Result<()>) {
        if let Err(e) = r {
            self.error.get_or_insert_with(|| e.to_string());
        }
    }
}

/// Writes `images/<plugin>/<scene>.diff.png` (reference | mask | heat | output) for the `n`
/// render jobs of each plugin with the largest mean error against the reference.
pub fn write_worst_diffs(run_dir: &Path, rows: &[Row], n: usize) -> std::io::Result<()> {
    let mut by_plugin: BTreeMap<&str, Vec<&Row>> = BTreeMap::new();
    for r in rows
        .iter()
        .filter(|r| r.accuracy.as_ref().is_some_and(|a| a.differing > 0))
    {
        by_plugin.entry(&r.label.plugin).or_default().push(r);
    }
    for (_, mut list) in by_plugin {
        list.sort_by(|a, b| {
            let e = |r: &Row| r.accuracy.as_ref().map(|a| a.mae).unwrap_or(0.0);
            e(b).total_cmp(&e(a))
        });
        for r in list.into_iter().take(n) {
            let Some(image) = &r.image else { continue };
            let out_path = run_dir.join(image);
            let out = crate::imagefile::read(&out_path)?;
            let reference = run_dir
                .join("references")
                .join(crate::run::reference::file_name(
                    &r.label.scene,
                    out.width,
                    out.height,
                ));
            let Ok(reference) = crate::imagefile::read(&reference) else {
                continue;
            };
            if let Ok(d) = crate::analyze::image::diff_image(&reference, &out, 1) {
                let path = out_path.with_extension("diff.png");
                crate::imagefile::write(&path, d.width, d.height, &d.data)?;
            }
        }
    }
    Ok(())
}

/// A scene's line of `profile.csv`.
pub struct ProfileLine<'a> {
    /// Scene name.
    pub scene: &'a str,
    /// Its profile, if it loaded.
    pub profile: Option<Profile>,
    /// Its features.
    pub features: Vec<String>,
}

/// Writes `profile.csv`: paths, verbs by type, points and features of every scene.
pub fn write_profile_csv(path: &Path, lines: &[ProfileLine<'_>]) -> std::io::Result<()> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record([
        "scene", "paths", "draws", "M", "L", "Q", "C", "Z", "points", "features",
    ])?;
    for l in lines {
        let p = l.profile.as_ref();
        let f = |g: fn(&Profile) -> usize| p.map(|p| g(p).to_string()).unwrap_or_default();
        w.write_record([
            l.scene.to_string(),
            f(|p| p.paths),
            f(|p| p.draws),
            f(|p| p.move_to),
            f(|p| p.line_to),
            f(|p| p.quad_to),
            f(|p| p.cubic_to),
            f(|p| p.close),
            f(|p| p.points),
            l.features.join(" "),
        ])?;
    }
    w.flush()
}

impl Reporter for FileReporter {
    fn event(&mut self, event: &Event<'_>) {
        match event {
            Event::Rejudged { row } => {
                self.rejudged.insert(row.label.job.0, (*row).clone());
            }
            Event::JobFinished { row } => {
                // A job measured again (a sitting, --remeasure-noisy) after it was judged
                // again: its new row supersedes the judged one.
                self.rejudged.remove(&row.label.job.0);
                let r = self.write_row(row);
                self.note(r);
            }
            Event::Monitored { row, samples } => {
                let r = self.write_monitor(row, samples);
                self.note(r);
            }
            Event::RunFinished { rows, .. } => {
                let r = self.apply_rejudged();
                self.note(r);
                if self.rewritten {
                    let r = self.rebuild_frames(rows);
                    self.note(r);
                }
                let r = write_summary_csv(&self.run_dir.join("summary.csv"), rows);
                self.note(r);
                let r = write_worst_diffs(&self.run_dir, rows, 3);
                self.note(r);
                let r = write_sweep(&self.run_dir, rows);
                self.note(r);
                let r = write_tessellation_csvs(&self.run_dir, rows);
                self.note(r);
                let r = crate::report::charts::write_run_charts(&self.run_dir, rows);
                self.note(r);
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measure::{JobLabel, Status, Suite};

    #[test]
    fn a_rejudged_row_replaces_its_jobs_line_and_the_others_stay() {
        let dir = tempfile::tempdir().unwrap();
        let mut files = FileReporter::create(dir.path()).unwrap();
        let rows: Vec<Row> = (0..3)
            .map(|k| {
                let label = JobLabel::for_test(k, "p", &format!("s{k}.svg"), Suite::Render);
                Row::failed(label, &Status::Ok, None)
            })
            .collect();
        for row in &rows {
            files.event(&Event::JobFinished { row });
        }
        let mut again = rows[1].clone();
        again.noisy = Some("the worker's core was slow".into());
        files.event(&Event::Rejudged { row: &again });
        let done = [rows[0].clone(), again, rows[2].clone()];
        files.event(&Event::RunFinished {
            rows: &done,
            interrupted: false,
        });
        assert_eq!(files.error, None);
        let text = std::fs::read_to_string(dir.path().join("measurements.jsonl")).unwrap();
        assert_eq!(text.lines().count(), 3, "one line per job");
        let back = crate::report::read_rows(&dir.path().join("measurements.jsonl")).unwrap();
        let noisy: Vec<bool> = back.iter().map(|r| r.noisy.is_some()).collect();
        assert_eq!(noisy, vec![false, true, false]);
        // Rows written after the rewrite still land in the file.
        let label = JobLabel::for_test(3, "p", "s3.svg", Suite::Render);
        files.event(&Event::JobFinished {
            row: &Row::failed(label, &Status::Ok, None),
        });
        let text = std::fs::read_to_string(dir.path().join("measurements.jsonl")).unwrap();
        assert_eq!(text.lines().count(), 4);
    }

    #[test]
    fn a_job_measured_again_after_it_was_rejudged_keeps_its_new_row() {
        // The runner judges every row again before `--sittings` and `--remeasure-noisy` run:
        // the second measurement must not be overwritten by the first one's judgment.
        let dir = tempfile::tempdir().unwrap();
        let mut files = FileReporter::create(dir.path()).unwrap();
        let label = JobLabel::for_test(0, "p", "s0.svg", Suite::Render);
        let first = Row::failed(label, &Status::Ok, None);
        files.event(&Event::JobFinished { row: &first });
        let mut judged = first.clone();
        judged.noisy = Some("the worker's core was slow".into());
        files.event(&Event::Rejudged { row: &judged });
        let mut again = first.clone();
        again.remeasured = Some("second measurement; the first was noisy".into());
        files.event(&Event::JobFinished { row: &again });
        files.event(&Event::RunFinished {
            rows: std::slice::from_ref(&again),
            interrupted: false,
        });
        assert_eq!(files.error, None);
        let back = crate::report::read_rows(&dir.path().join("measurements.jsonl")).unwrap();
        assert_eq!(back.len(), 1);
        assert!(back[0].noisy.is_none(), "{:?}", back[0].noisy);
        assert!(back[0].remeasured.is_some());
    }
}
