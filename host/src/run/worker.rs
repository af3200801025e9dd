//! The worker: the child process that loads one plugin and measures jobs for the runner.
//!
//! It knows nothing of reporting: it takes samples and sends them back raw.

use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::os::fd::FromRawFd;
use std::path::Path;
use std::time::Instant;

use abi_stable::std_types::{RResult, RSlice};
use vgpu_plugin_api::{ErrorKind, PixelFormat, Pixels, PluginError, RendererBox, Scene};

use crate::load;
use crate::run::gauge::{faster, keep, keep_floor, record, Gauged, SampleClock};
use crate::run::protocol::{
    Failure, FailureKind, RenderJob, RenderSamples, Reply, Request, Samples, Stage, TessJob,
    TessSamples,
};
use crate::run::sampling::{batch_for, stationary, Stop, SOFTWARE_BUDGET_SHARE};
use crate::run::sandbox::Policy;
use crate::trace;

/// Takes the process's stdout for the protocol and points fd 1 at stderr, so a plugin that
/// prints cannot corrupt the channel.
fn take_protocol_channel() -> std::io::Result<File> {
    // SAFETY: plain descriptor calls on fds this process owns; the new fd is owned by the File.
    unsafe {
        let fd = libc::fcntl(1, libc::F_DUPFD_CLOEXEC, 3);
        if fd < 0 || libc::dup2(2, 1) < 0 {
            return Err(std::io::Error::last_os_error());
        }
        Ok(File::from_raw_fd(fd))
    }
}

struct Channel(BufWriter<File>);

impl Channel {
    fn send(&mut self, reply: &Reply) {
        // The runner treats a broken channel as a dead worker; nothing to do here.
        let _ = serde_json::to_writer(&mut self.0, reply);
        let _ = self.0.write_all(b"\n");
        let _ = self.0.flush();
    }
}

/// Enters the sandbox, when there is one, before any plugin code runs (and before any thread
/// starts: Landlock confines the calling thread and those it starts later).
fn confine(policy: Option<&Policy>) -> Result<Option<String>, String> {
    policy
        .map(|p| {
            crate::run::sandbox::enter(p).map_err(|e| format!("cannot enter the sandbox: {e}"))
        })
        .transpose()
}

/// Entry point of `host worker --probe`: loads the plugin, prints one JSON line with what it
/// provides (or why it was refused), exits.
pub fn probe(plugin_file: &Path, policy: Option<&Policy>) -> anyhow::Result<()> {
    let mut channel = BufWriter::new(take_protocol_channel()?);
    let result = match confine(policy) {
        Ok(_) => load::probe(plugin_file),
        Err(status) => Err(load::error::LoadError::ProbeFailed { status }),
    };
    serde_json::to_writer(&mut channel, &result)?;
    channel.write_all(b"\n")?;
    channel.flush()?;
    Ok(())
}

/// Entry point of `host worker --monitor`: loads a monitor plugin, answers each `poll` line on
/// stdin with one [`MonitorReply`](crate::run::protocol::MonitorReply) line, exits at end of input.
pub fn monitor(plugin_file: &Path, policy: Option<&Policy>) -> anyhow::Result<()> {
    use crate::run::protocol::MonitorReply;
    let mut channel = BufWriter::new(take_protocol_channel()?);
    let confined = confine(policy);
    let mut send = |reply: &MonitorReply| -> std::io::Result<()> {
        serde_json::to_writer(&mut channel, reply)?;
        channel.write_all(b"\n")?;
        channel.flush()
    };
    let opened = confined
        .and_then(|_| load::open_module(plugin_file).map_err(|e| e.to_string()))
        .and_then(|m| load::new_monitor(m).map_err(|e| e.to_string()))
        .map_err(|e| e.to_string())
        .and_then(|m| {
            let m = m.ok_or_else(|| "the plugin provides no monitor".to_string())?;
            let info = m.info().into_result().map_err(|e| e.message.to_string())?;
            Ok((m, info))
        });
    let (mut m, info) = match opened {
        Ok(v) => v,
        Err(message) => {
            send(&MonitorReply::Failed { message })?;
            return Ok(());
        }
    };
    send(&MonitorReply::Ready {
        channels: info.channels.iter().map(|c| c.to_string()).collect(),
    })?;
    for line in std::io::stdin().lock().lines() {
        if line?.trim() != "poll" {
            continue;
        }
        let reply = match m.poll().into_result() {
            Ok(samples) => MonitorReply::Samples {
                values: samples
                    .into_iter()
                    .map(|s| (s.channel.to_string(), s.value))
                    .collect(),
            },
            Err(e) => MonitorReply::Error {
                message: e.message.to_string(),
            },
        };
        send(&reply)?;
    }
    Ok(())
}

/// Keeps freed memory in the worker (glibc): no trimming of the heap's top, and blocks up to
/// 32 MiB from the heap rather than fresh mappings. Otherwise a plugin that frees its output
/// between calls hands the pages back and faults them in again on the next call, and at 100k
/// primitives timings spread 3-10x with the allocator's whims instead of the plugin's work.
/// The cold frame still pays the first touch.
fn steady_heap() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt takes two integers and has no other preconditions.
    unsafe {
        libc::mallopt(libc::M_TRIM_THRESHOLD, i32::MAX);
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
    }
}

/// Entry point of `host worker`.
pub fn run(plugin_file: &Path, policy: Option<&Policy>) -> anyhow::Result<()> {
    steady_heap();
    let mut channel = Channel(BufWriter::new(take_protocol_channel()?));
    let sandbox = match confine(policy) {
        Ok(s) => s,
        Err(message) => {
            channel.send(&Reply::LoadFailed { message });
            return Ok(());
        }
    };
    let module = match load::open_module(plugin_file) {
        Ok(m) => m,
        Err(e) => {
            channel.send(&Reply::LoadFailed {
                message: e.to_string(),
            });
            return Ok(());
        }
    };
    channel.send(&Reply::Ready { sandbox });
    let stdin = std::io::stdin();
    for line in stdin.lock().lines() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        let request: Request = serde_json::from_str(&line)?;
        match request {
            Request::Exit => break,
            Request::Render(job) => {
                let id = job.job;
                let result = render_job(module, &job, &mut |stage| {
                    channel.send(&Reply::StageStarted { job: id, stage })
                });
                channel.send(&Reply::Finished {
                    job: id,
                    result: result.map(Samples::Render),
                });
            }
            Request::Tessellate(job) => {
                let id = job.job;
                channel.send(&Reply::StageStarted {
                    job: id,
                    stage: Stage::Tessellate,
                });
                let result = tessellate_job(module, &job);
                channel.send(&Reply::Finished {
                    job: id,
                    result: result.map(Samples::Tessellate),
                });
            }
        }
    }
    Ok(())
}

fn failure(stage: Stage, e: PluginError) -> Failure {
    let kind = match e.kind {
        ErrorKind::PANIC => FailureKind::Panicked,
        ErrorKind::UNSUPPORTED => FailureKind::Unsupported,
        _ => FailureKind::Error,
    };
    Failure {
        stage,
        kind,
        message: e.message.into(),
    }
}

fn check<T>(stage: Stage, r: RResult<T, PluginError>) -> Result<T, Failure> {
    r.into_result().map_err(|e| failure(stage, e))
}

fn invalid(stage: Stage, message: String) -> Failure {
    Failure {
        stage,
        kind: FailureKind::InvalidOutput,
        message,
    }
}

fn nanos(t: Instant) -> u64 {
    t.elapsed().as_nanos() as u64
}

/// Measures one job: init, cold frame, dry samples, wet samples, readback, counters.
pub fn render_job(
    module: load::Module,
    job: &RenderJob,
    stage: &mut dyn FnMut(Stage),
) -> Result<RenderSamples, Failure> {
    stage(Stage::Load);
    let scene = read_scene(&job.scene_file).map_err(|m| Failure {
        stage: Stage::Load,
        kind: FailureKind::Error,
        message: m,
    })?;
    stage(Stage::Init);
    let scene_name = scene.file_name.to_string();
    let span = |plugin: &str, what: &str| trace::range(&format!("{plugin}/{scene_name}/{what}"));
    let init_range = span(&job.plugin, "init");
    let t = Instant::now();
    let mut r: RendererBox = load::new_renderer(module)
        .map_err(|e| Failure {
            stage: Stage::Init,
            kind: FailureKind::Error,
            message: e.to_string(),
        })?
        .ok_or_else(|| invalid(Stage::Init, "plugin has no renderer".into()))?;
    let mut init = job.init.clone();
    init.properties.push(vgpu_plugin_api::Property::new(
        "scene",
        scene.file_name.as_str(),
    ));
    let device = check(Stage::Init, r.init(&init))?;
    let init_ns = nanos(t);
    drop(init_range);
    let info = r.info().into_result().ok();
    let plugin = info
        .as_ref()
        .map(|i| i.name.to_string())
        .unwrap_or_else(|| "renderer".into());
    // A GPU renderer on a software adapter times llvmpipe, not itself: a quarter of the budget.
    let on_software = info
        .as_ref()
        .is_some_and(|i| i.kind == vgpu_plugin_api::RendererKind::GPU)
        && crate::run::plan::software_adapter(
            &device
                .iter()
                .map(|p| (p.key.to_string(), p.value.to_string()))
                .collect(),
        )
        .is_some();
    let span = |what: &str| span(&plugin, what);
    let knobs = RSlice::from_slice(&job.knobs);
    let (w, h) = (job.width, job.height);

    stage(Stage::Prepare);
    let g = span("prepare (cold)");
    let t = Instant::now();
    check(Stage::Prepare, r.prepare(&scene, w, h, knobs))?;
    let cold_prepare_ns = nanos(t);
    drop(g);
    stage(Stage::Render);
    let g = span("render (cold)");
    let t = Instant::now();
    check(Stage::Render, r.render())?;
    let cold_render_ns = nanos(t);
    drop(g);

    let mut n = job.samples;
    if on_software && n.target_ci > 0.0 {
        n.budget_ms /= SOFTWARE_BUDGET_SHARE;
    }
    // The job's sampling budget, counted from the end of the cold frame.
    let started = Instant::now();
    let over = |share: u32| {
        n.budget_ms > 0 && started.elapsed().as_millis() as u64 > n.budget_ms / share as u64
    };
    let mut prepare_ns = Vec::with_capacity(n.dry);
    stage(Stage::Prepare);
    // Floors before the budget may stop a series: 3 dry and 5 wet samples, or 1 and 3 for a
    // renderer whose cold frame alone took a tenth of the budget (seconds per frame on a
    // software adapter); the row then says `capped (time)`.
    let slow = n.budget_ms > 0 && cold_render_ns / 1_000_000 > n.budget_ms / 10;
    // A GPU renderer on a software adapter whose cold frame alone took its whole budget takes
    // no dry samples: its cold pair was one, pipelines included, and each more costs as much
    // as a wet frame of llvmpipe.
    // (A slow frame is one of a job with a budget: without one, nothing is skipped.)
    let no_dry =
        slow && on_software && n.target_ci > 0.0 && cold_render_ns / 1_000_000 > n.budget_ms;
    // And 2 wet frames for such a renderer on a software adapter, slow there: llvmpipe's.
    let min_wet_slow = if on_software && n.target_ci > 0.0 {
        2
    } else {
        3
    };
    let (min_dry, min_wet) = if slow { (1, min_wet_slow) } else { (3, 5) };
    let mut dry_end = if no_dry { Stop::Software } else { Stop::Count };
    // Sub-millisecond dry samples are batched as wet frames are: k (prepare + frame) pairs per
    // sample, k from the cold pair (never faster than a warm one, so k errs small).
    let dry_batch = batch_for(&[cold_prepare_ns + cold_render_ns]);
    // As wet samples are, each gauged (see below).
    let mut dry = Gauged::with_capacity(n.dry);
    let keep_dry = keep_floor(n.target_ci, min_dry);
    for i in 0..if no_dry { 0 } else { n.dry } {
        if let Some(end) = dry.stop(dry.fastest(), keep_dry, min_dry, n.target_ci, over(3)) {
            dry_end = end;
            break;
        }
        trace::mark(&format!("{plugin}/{scene_name}/dry sample {i}"));
        let (mut prepare, mut pair) = (std::time::Duration::ZERO, std::time::Duration::ZERO);
        // One range per pair, or per sample when batched (as wet samples are).
        let batched = (dry_batch > 1).then(|| span("dry (batch)"));
        let pair_span = |what: &str| (dry_batch == 1).then(|| span(what));
        let clock = SampleClock::start();
        for _ in 0..dry_batch {
            let g = pair_span("prepare");
            let t0 = Instant::now();
            check(Stage::Prepare, r.prepare(&scene, w, h, knobs))?;
            let t1 = Instant::now();
            drop(g);
            let g = pair_span("render (dry)");
            let t1b = Instant::now();
            check(Stage::Render, r.render())?;
            let t2 = Instant::now();
            drop(g);
            prepare += t1 - t0;
            pair += (t1 - t0) + (t2 - t1b);
        }
        drop(batched);
        prepare_ns.push(prepare.as_nanos() as u64 / dry_batch as u64);
        let frames = dry_batch as u64;
        dry.push(pair.as_nanos() as u64 / frames, &clock, frames);
    }
    if n.target_ci == 0.0 && dry.len() == n.dry {
        dry_end = Stop::Fixed;
    }
    stage(Stage::Render);
    // Warm-up frames, timed to choose the batch: sub-millisecond frames are timed in batches
    // of k so that each sample lasts at least BATCH_NS.
    // Then, with adaptive sampling, more until the frame time is stationary (a software
    // adapter compiles and caches for a while): at most 30 frames or a quarter of the budget.
    // A slow renderer's cold and dry frames were its warm-up: at a tenth of the budget per
    // frame, more would leave no time for the wet samples.
    let warmup = if slow && (no_dry || !dry.is_empty()) {
        0
    } else {
        n.warmup
    };
    let mut warm_ns = Vec::with_capacity(warmup);
    while warm_ns.len() < warmup
        || (n.target_ci > 0.0 && !slow && warm_ns.len() < 30 && !stationary(&warm_ns) && !over(4))
    {
        if over(2) {
            break;
        }
        let _g = span("render (warm-up)");
        let t = Instant::now();
        check(Stage::Render, r.render())?;
        warm_ns.push(nanos(t));
    }
    let batch = batch_for(&warm_ns);
    // Each wet sample is followed by a gauge of the core; with adaptive sampling, samples
    // taken while the core ran slow are left out (fixed counts keep every frame asked for).
    let mut wet = Gauged::with_capacity(n.wet);
    let keep_min = keep_floor(n.target_ci, min_wet);
    let mut wet_end = Stop::Count;
    for i in 0..n.wet {
        let fastest = faster(dry.fastest(), wet.fastest());
        if let Some(end) = wet.stop(fastest, keep_min, min_wet, n.target_ci, over(1)) {
            wet_end = end;
            break;
        }
        trace::mark(&format!("{plugin}/{scene_name}/wet sample {i}"));
        let g = span("render");
        let clock = SampleClock::start();
        for _ in 0..batch {
            check(Stage::Render, r.render())?;
        }
        let ns = clock.wall_ns();
        drop(g);
        wet.push(ns / batch as u64, &clock, batch as u64);
    }
    if n.target_ci == 0.0 && wet.len() == n.wet {
        wet_end = Stop::Fixed;
    }
    // Both series are judged against the fastest gauge of either.
    let fastest = faster(dry.fastest(), wet.fastest());
    let prepare_ns = keep(&prepare_ns, &dry.mask(fastest, keep_dry));
    let (dry, wet) = (dry.finish(fastest, keep_dry), wet.finish(fastest, keep_min));
    let core = record(&[&dry, &wet]);
    let (dry_ns, wet_ns) = (dry.times, wet.times);
    stage(Stage::Readback);
    let mut readback_ns = Vec::with_capacity(n.readback);
    let mut convert_ns = Vec::new();
    let mut pixels = None;
    for _ in 0..n.readback.max(1) {
        let g = span("readback");
        let t = Instant::now();
        let mut p = check(Stage::Readback, r.read_pixels())?;
        readback_ns.push(nanos(t));
        drop(g);
        // A plugin's native channel order is not its readback cost: converted apart.
        let converts = p.format != PixelFormat::RGBA8;
        let t = Instant::now();
        to_rgba8(&mut p)?;
        if converts {
            convert_ns.push(nanos(t));
        }
        pixels = Some(p);
    }
    let pixels = pixels.expect("at least one readback");
    validate_pixels(&pixels, w, h)?;
    stage(Stage::Stats);
    let counters: Vec<_> = check(Stage::Stats, r.stats())?.into_iter().collect();
    for c in &counters {
        if !c.value.is_finite() || c.value < 0.0 {
            return Err(invalid(
                Stage::Stats,
                format!("counter `{}` is {}", c.name, c.value),
            ));
        }
    }
    let image = match &job.image_out {
        Some(path) => {
            write_png(path, &pixels).map_err(|e| Failure {
                stage: Stage::Readback,
                kind: FailureKind::Error,
                message: format!("cannot write {}: {e}", path.display()),
            })?;
            Some(path.clone())
        }
        None => None,
    };
    Ok(RenderSamples {
        init_ns,
        cold_prepare_ns,
        cold_render_ns,
        dry_ns,
        prepare_ns,
        wet_ns,
        readback_ns,
        convert_ns,
        counters,
        device: device.into_iter().collect(),
        premultiplied: pixels.premultiplied,
        image,
        batch,
        dry_end: dry_end.to_string(),
        wet_end: wet_end.to_string(),
        budget_ms: (n.budget_ms > 0).then_some(n.budget_ms),
        dry_batch,
        core,
    })
}

/// Measures one tessellation job: the first call, then `samples` timed calls.
pub fn tessellate_job(module: load::Module, job: &TessJob) -> Result<TessSamples, Failure> {
    let scene = read_scene(&job.scene_file).map_err(|m| Failure {
        stage: Stage::Load,
        kind: FailureKind::Error,
        message: m,
    })?;
    let span = |what: &str| trace::range(&format!("{}/{}/{what}", job.plugin, scene.file_name));
    let init_range = span("init");
    let t = Instant::now();
    let mut tess = load::new_tessellator(module)
        .map_err(|e| Failure {
            stage: Stage::Init,
            kind: FailureKind::Error,
            message: e.to_string(),
        })?
        .ok_or_else(|| invalid(Stage::Init, "plugin has no tessellator".into()))?;
    let create_ns = nanos(t);
    drop(init_range);
    let knobs = RSlice::from_slice(&job.knobs);
    let started = Instant::now();
    let budget = std::time::Duration::from_millis(job.budget_ms);
    let g = span("tessellate (cold)");
    let t = Instant::now();
    let mut last = check(Stage::Tessellate, tess.tessellate(&scene, knobs))?;
    let cold_ns = nanos(t);
    drop(g);
    let mut warm_ns = Vec::with_capacity(job.warmup);
    // A call that alone took a tenth of the budget (100k primitives) was its own warm-up.
    let slow = job.budget_ms > 0 && cold_ns / 1_000_000 > job.budget_ms / 10;
    for _ in 0..if slow { 0 } else { job.warmup } {
        if started.elapsed() > budget / 4 {
            break;
        }
        let _g = span("tessellate (warm-up)");
        let t = Instant::now();
        last = check(Stage::Tessellate, tess.tessellate(&scene, knobs))?;
        warm_ns.push(nanos(t));
    }
    // Sub-millisecond calls are timed in batches, as render frames are; the outputs of a
    // batch are freed after its clock stops.
    let batch = batch_for(&warm_ns) as usize;
    let mut times = Gauged::with_capacity(job.samples);
    let keep_min = keep_floor(job.target_ci, 5);
    let sample_mark = format!("{}/{}/sample", job.plugin, scene.file_name);
    let mut outputs = Vec::with_capacity(batch);
    for i in 0..job.samples {
        let over = started.elapsed() > budget;
        if times
            .stop(times.fastest(), keep_min, 5, job.target_ci, over)
            .is_some()
        {
            break;
        }
        trace::mark(&format!("{sample_mark} {i}"));
        let _g = span("tessellate");
        // The previous output is freed before the call, as a caller reusing its buffers would.
        drop(std::mem::take(&mut last.meshes));
        outputs.clear();
        let clock = SampleClock::start();
        for _ in 0..batch {
            outputs.push(check(Stage::Tessellate, tess.tessellate(&scene, knobs))?);
        }
        let ns = clock.wall_ns();
        last = outputs.pop().expect("a batch has one call or more");
        times.push(ns / batch as u64, &clock, batch as u64);
    }
    drop(outputs);
    let fastest = times.fastest();
    let times = times.finish(fastest, keep_min);
    let core = record(&[&times]);
    let times_ns = times.times;
    let mut vertices = 0;
    let mut triangles = 0;
    for m in last.meshes.iter() {
        if m.indices.len() % 3 != 0 {
            return Err(invalid(
                Stage::Tessellate,
                format!(
                    "mesh of command {} has {} indices, not a multiple of 3",
                    m.command,
                    m.indices.len()
                ),
            ));
        }
        if let Some(bad) = m.indices.iter().find(|&&i| i as usize >= m.vertices.len()) {
            return Err(invalid(
                Stage::Tessellate,
                format!(
                    "mesh of command {} has index {bad} past its {} vertices",
                    m.command,
                    m.vertices.len()
                ),
            ));
        }
        if m.vertices
            .iter()
            .any(|v| !v.x.is_finite() || !v.y.is_finite())
        {
            return Err(invalid(
                Stage::Tessellate,
                format!("mesh of command {} has a non-finite vertex", m.command),
            ));
        }
        vertices += m.vertices.len();
        triangles += m.indices.len() / 3;
    }
    let counters: Vec<_> = last.counters.iter().cloned().collect();
    for c in &counters {
        if !c.value.is_finite() || c.value < 0.0 {
            return Err(invalid(
                Stage::Tessellate,
                format!("counter `{}` is {}", c.name, c.value),
            ));
        }
    }
    Ok(TessSamples {
        create_ns,
        cold_ns,
        times_ns,
        counters,
        vertices,
        triangles,
        meshes: job.return_meshes.then(|| last.meshes.into_iter().collect()),
        core,
    })
}

fn read_scene(path: &Path) -> Result<Scene, String> {
    let file =
        File::open(path).map_err(|e| format!("cannot open scene {}: {e}", path.display()))?;
    bincode::deserialize_from(BufReader::new(file))
        .map_err(|e| format!("cannot read scene {}: {e}", path.display()))
}

/// Converts a frame to RGBA8 in place (BGRA8: red and blue swapped).
fn to_rgba8(p: &mut Pixels) -> Result<(), Failure> {
    match p.format {
        PixelFormat::RGBA8 => Ok(()),
        PixelFormat::BGRA8 => {
            for px in p.data.as_mut_slice().chunks_exact_mut(4) {
                px.swap(0, 2);
            }
            p.format = PixelFormat::RGBA8;
            Ok(())
        }
        other => Err(invalid(
            Stage::Readback,
            format!("unknown pixel format {}", other.0),
        )),
    }
}

fn validate_pixels(p: &Pixels, w: u32, h: u32) -> Result<(), Failure> {
    let expected = w as usize * h as usize * 4;
    if p.width != w || p.height != h {
        return Err(invalid(
            Stage::Readback,
            format!("frame is {}x{}, expected {w}x{h}", p.width, p.height),
        ));
    }
    if p.data.len() != expected {
        return Err(invalid(
            Stage::Readback,
            format!(
                "pixel buffer is {} bytes, expected {expected} for {w}x{h} RGBA8",
                p.data.len()
            ),
        ));
    }
    Ok(())
}

/// Writes a frame as straight-alpha RGBA PNG.
pub fn write_png(path: &Path, p: &Pixels) -> std::io::Result<()> {
    let mut data = p.data.to_vec();
    if p.premultiplied {
        crate::analyze::unpremultiply(&mut data);
    }
    crate::imagefile::write(path, p.width, p.height, &data)
}
