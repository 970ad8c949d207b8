//! `nrev run JOB.toml`: create or resume a study, evaluate its pending samples in
//! parallel, store every result, print a summary.

use super::{Failure, database_arg, open_store, provenance, runtime};
use crate::store::{NewStudy, SampleResult, Shard, Store, StudyRow};
use crate::study::design::Plan;
use crate::study::models::SampleModel;
use crate::study::{job, runner};
use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Arguments of `nrev run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The job file (TOML).
    job: PathBuf,
    /// Results database.
    #[arg(long, default_value = database_arg::DEFAULT)]
    db: PathBuf,
    /// Compute threads [default: all cores].
    #[arg(long)]
    threads: Option<usize>,
    /// No progress output.
    #[arg(long, short)]
    quiet: bool,
    /// Run only shard K of N (samples whose index is K modulo N), into a database of its own.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
}

/// Results per transaction at most, and the longest a result waits to be committed.
const BATCH_MAX: usize = 4096;
const BATCH_WAIT: Duration = Duration::from_millis(200);

/// Run `nrev run`. Exit code 3 when the study has failed samples.
pub fn run(args: &RunArgs) -> Result<(), Failure> {
    let shard = args.shard.as_deref().map(Shard::parse).transpose().map_err(|e| Failure::input(anyhow::anyhow!(e)))?;
    let spec = job::load(&args.job).map_err(Failure::input)?;
    let plan = Plan::new(&spec).map_err(|e| Failure::input(anyhow::anyhow!("{}: {e}", args.job.display())))?;
    let threads = match args.threads {
        Some(0) => return Err(Failure::input(anyhow::anyhow!("--threads must be at least 1"))),
        Some(n) => n,
        None => std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
    };
    runtime()?.block_on(async {
        let mut store = open_store(&args.db).await?;
        let study = find_or_create(&mut store, &spec, &plan, shard, &args.db).await?;
        // Results go under the stored study's output names: a study stored by an older
        // nrev keeps its own list even when the model has gained outputs since.
        let info = spec.model_info();
        if let Some(gone) = study.output_names.iter().find(|n| !info.outputs.iter().any(|d| d.name == n.as_str())) {
            return Err(Failure::input(anyhow::anyhow!(
                "study `{}` in {} stores output `{gone}`, which this nrev's {} model no longer produces; \
                 resume it with the nrev version stored with the study, or start a new study",
                study.name,
                args.db.display(),
                info.name
            )));
        }
        let status = store.status(study.id).await.map_err(Failure::runtime)?;
        if status.pending == 0 {
            println!(
                "study {} is complete in {} ({} ok, {} failed): nothing to do",
                study.name,
                args.db.display(),
                status.ok,
                status.failed
            );
            return finish(&study.name, status.failed);
        }
        let work = store.pending_inputs(&study).await.map_err(Failure::runtime)?;
        let n_pending = work.len();
        let command = std::env::args().collect::<Vec<_>>().join(" ");
        let run_id = store.start_run(study.id, &provenance(), threads, &command).await.map_err(Failure::runtime)?;
        // One-time work of the model (an airframe deck's reduction, from the cache when
        // the deck was seen before).
        let prepared = spec.model.prepare(&spec.job_dir).map_err(Failure::input)?;
        if let Some(note) = prepared.note.filter(|_| !args.quiet) {
            eprintln!("{note}");
        }
        let model = SampleModel::new(&spec.model, prepared.evaluator, &plan.names, &study.output_names);
        let started = Instant::now();
        let progress = Progress::new(&study.name, work.len() as u64, args.quiet);
        let (tx, rx) = tokio::sync::mpsc::unbounded_channel::<SampleResult>();
        let compute = std::thread::spawn(move || {
            // The receiver only closes when the writer failed: computing on would be wasted.
            runner::execute(&model, &work, threads, |result| tx.send(result).is_ok())
        });
        let written = write_all(&mut store, &study, run_id, rx, &progress).await;
        let joined = compute.join();
        written?;
        joined.map_err(|_| Failure::runtime(anyhow::anyhow!("compute thread panicked")))?.map_err(Failure::runtime)?;
        progress.finish();
        store.finish_run(study.id, run_id).await.map_err(Failure::runtime)?;
        let status = store.status(study.id).await.map_err(Failure::runtime)?;
        let elapsed = started.elapsed().as_secs_f64();
        let part = study.shard.map(|s| format!(", shard {s}")).unwrap_or_default();
        println!("study {} (id {}{part}) in {}", study.name, study.id, args.db.display());
        println!(
            "  samples: {} total, {} ok, {} failed, {} pending",
            study.n_samples, status.ok, status.failed, status.pending
        );
        println!(
            "  this run: {} samples in {:.2} s ({:.0} samples/s) on {} threads, run {} of the study",
            n_pending,
            elapsed,
            n_pending as f64 / elapsed.max(1e-9),
            threads,
            status.runs
        );
        print_output_ranges(&mut store, &study).await?;
        finish(&study.name, status.failed)
    })
}

fn finish(name: &str, failed: u64) -> Result<(), Failure> {
    if failed > 0 {
        Err(Failure {
            error: anyhow::anyhow!("{failed} samples failed (see `nrev query {name} --where status=failed`)"),
            code: 3,
        })
    } else {
        Ok(())
    }
}

async fn find_or_create(
    store: &mut Store,
    spec: &job::StudySpec,
    plan: &Plan,
    shard: Option<Shard>,
    db: &std::path::Path,
) -> Result<StudyRow, Failure> {
    for _ in 0..2 {
        if let Some(existing) = store.find_study(&spec.name).await.map_err(Failure::runtime)? {
            if existing.shard != shard {
                let describe =
                    |s: Option<Shard>| s.map_or_else(|| "the whole study".to_string(), |s| format!("shard {s}"));
                return Err(Failure::input(anyhow::anyhow!(
                    "{} holds {} of study `{}`, this run asks for {}: use one database per shard",
                    db.display(),
                    describe(existing.shard),
                    spec.name,
                    describe(shard)
                )));
            }
            if existing.spec_hash != spec.spec_hash {
                return Err(Failure::input(anyhow::anyhow!(
                    "study `{}` already exists in {} with a different specification (stored hash {}, job hash {}); \
                     its results are kept apart: give the changed job a new [study] name or use another --db",
                    spec.name,
                    db.display(),
                    &existing.spec_hash[..12],
                    &spec.spec_hash[..12]
                )));
            }
            return Ok(existing);
        }
        let new = NewStudy {
            name: &spec.name,
            spec_toml: &spec.source_text,
            spec_hash: &spec.spec_hash,
            seed: spec.seed,
            model: spec.model_info().name,
            solver: spec.solver_name(),
            design: spec.design.name(),
            input_names: &plan.names,
            output_names: &spec.outputs,
        };
        let samples: Vec<(u64, Vec<f64>)> =
            (0..plan.len()).filter(|&i| shard.is_none_or(|s| s.contains(i))).map(|i| (i, plan.inputs(i))).collect();
        match store.create_study(&new, &provenance(), shard, samples.into_iter()).await {
            Ok(_) => continue,
            // Another process created it first: read it back on the next pass.
            Err(sqlx::Error::Database(e)) if e.is_unique_violation() => continue,
            Err(e) => return Err(Failure::runtime(anyhow::Error::new(e).context("creating the study"))),
        }
    }
    Err(Failure::runtime(anyhow::anyhow!("study `{}` could not be created", spec.name)))
}

async fn write_all(
    store: &mut Store,
    study: &StudyRow,
    run_id: i64,
    mut rx: tokio::sync::mpsc::UnboundedReceiver<SampleResult>,
    progress: &Progress,
) -> Result<(), Failure> {
    let mut batch = Vec::with_capacity(BATCH_MAX);
    while let Some(first) = rx.recv().await {
        batch.push(first);
        let deadline = tokio::time::Instant::now() + BATCH_WAIT;
        while batch.len() < BATCH_MAX {
            match tokio::time::timeout_at(deadline, rx.recv()).await {
                Ok(Some(result)) => batch.push(result),
                Ok(None) | Err(_) => break,
            }
        }
        store.write_results(study, run_id, &batch).await.context("storing results").map_err(Failure::runtime)?;
        progress.advance(batch.len() as u64);
        batch.clear();
    }
    Ok(())
}

/// An indicatif bar on a terminal, a plain line every 5 s otherwise, nothing with `--quiet`.
struct Progress {
    bar: Option<ProgressBar>,
    plain: Option<std::sync::Mutex<(Instant, u64)>>,
    name: String,
    total: u64,
    started: Instant,
}

impl Progress {
    fn new(name: &str, total: u64, quiet: bool) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = (!quiet && terminal).then(|| {
            let bar = ProgressBar::new(total);
            bar.set_style(
                ProgressStyle::with_template("{prefix} [{bar:40}] {pos}/{len} {per_sec} ETA {eta}")
                    .expect("valid template")
                    .progress_chars("=> "),
            );
            bar.set_prefix(name.to_string());
            bar
        });
        let plain = (!quiet && !terminal).then(|| std::sync::Mutex::new((Instant::now(), 0)));
        Self { bar, plain, name: name.to_string(), total, started: Instant::now() }
    }

    fn advance(&self, n: u64) {
        if let Some(bar) = &self.bar {
            bar.inc(n);
        }
        if let Some(state) = &self.plain {
            let mut state = state.lock().expect("progress lock");
            state.1 += n;
            if state.0.elapsed() >= Duration::from_secs(5) {
                state.0 = Instant::now();
                let rate = state.1 as f64 / self.started.elapsed().as_secs_f64().max(1e-9);
                let eta = (self.total - state.1) as f64 / rate.max(1e-9);
                eprintln!("{}: {}/{} samples, {:.0}/s, ETA {:.0} s", self.name, state.1, self.total, rate, eta);
            }
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Min / mean / max of each output over the ok samples.
async fn print_output_ranges(store: &mut Store, study: &StudyRow) -> Result<(), Failure> {
    let rows = store.query(study, &[], None).await.map_err(Failure::runtime)?;
    let ok: Vec<&Vec<f64>> = rows.iter().filter_map(|r| r.outputs.as_ref()).collect();
    if ok.is_empty() {
        return Ok(());
    }
    let width = study.output_names.iter().map(|n| n.len()).max().unwrap_or(0);
    println!("  {:<width$}  {:>12}  {:>12}  {:>12}", "output", "min", "mean", "max");
    for (k, name) in study.output_names.iter().enumerate() {
        let values = ok.iter().map(|o| o[k]);
        let (min, max) = values.clone().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
        let mean = values.sum::<f64>() / ok.len() as f64;
        println!("  {name:<width$}  {min:>12.5e}  {mean:>12.5e}  {max:>12.5e}");
    }
    Ok(())
}
