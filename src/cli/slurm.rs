//! `nrev slurm submit` and `nrev slurm status`: a study as a Slurm job array of shards
//! plus a dependent merge job. Slurm does the scheduling; nrev only writes the scripts.
//!
//! Layout under `--dir` (default `slurm/<study>`): `array-<c>.sbatch` (one per chunk of
//! at most MaxArraySize tasks), `merge.sbatch`, `shards/shard-<K>-of-<N>.sqlite` (one
//! SQLite file per task: SQLite must not be shared over NFS), `logs/`, and
//! `submission.json` (what `status` reads).

use super::script::{refuse_control, sbatch_value, shell_quote};
use super::{Failure, open_existing, runtime};
use crate::study::job;
use clap::{Args, Subcommand};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Shards one submission may have.
const MAX_SHARDS: u64 = 100_000;

/// `nrev slurm ...`
#[derive(Debug, Subcommand)]
pub enum SlurmCommand {
    /// Write and submit the array of shards and the merge job (or print them with --dry-run).
    Submit(SubmitArgs),
    /// Progress of submitted studies, read from their shard files.
    Status(StatusArgs),
}

/// Arguments of `nrev slurm submit`.
#[derive(Debug, Args)]
pub struct SubmitArgs {
    /// The job file.
    job: PathBuf,
    /// Number of shards (array tasks).
    #[arg(long)]
    shards: u64,
    /// Slurm partition.
    #[arg(long)]
    partition: Option<String>,
    /// Time limit per task (Slurm format, e.g. 02:00:00).
    #[arg(long)]
    time: Option<String>,
    /// CPUs per task (nrev uses them all).
    #[arg(long, default_value_t = 1)]
    cpus_per_task: u32,
    /// At most this many tasks running at once (`%M`).
    #[arg(long)]
    throttle: Option<u64>,
    /// Print the scripts instead of submitting them.
    #[arg(long)]
    dry_run: bool,
    /// Folder for scripts, shard files and logs [default: slurm/<study>].
    #[arg(long)]
    dir: Option<PathBuf>,
    /// The merged database [default: nrev.sqlite].
    #[arg(long, default_value = "nrev.sqlite")]
    into: PathBuf,
    /// Largest array index + 1 the cluster accepts [default: from `scontrol show config`, else 1001].
    #[arg(long)]
    max_array_size: Option<u64>,
    /// The nrev binary the tasks run [default: this one].
    #[arg(long)]
    nrev: Option<PathBuf>,
}

/// Arguments of `nrev slurm status`.
#[derive(Debug, Args)]
pub struct StatusArgs {
    /// Folder holding submissions (or one submission) [default: slurm].
    #[arg(long, default_value = "slurm")]
    dir: PathBuf,
}

/// What was submitted, for `status`.
#[derive(Debug, Serialize, Deserialize)]
struct Submission {
    study: String,
    shards: u64,
    job: PathBuf,
    into: PathBuf,
    array_jobs: Vec<String>,
    merge_job: Option<String>,
}

/// Run `nrev slurm ...`.
pub fn run(command: &SlurmCommand) -> Result<(), Failure> {
    match command {
        SlurmCommand::Submit(args) => submit(args),
        SlurmCommand::Status(args) => status(args),
    }
}

fn absolute(path: &Path) -> Result<PathBuf, Failure> {
    std::path::absolute(path).map_err(|e| Failure::input(anyhow::anyhow!("{}: {e}", path.display())))
}

fn max_array_size() -> u64 {
    let output = Command::new("scontrol").args(["show", "config"]).output();
    output
        .ok()
        .and_then(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .find(|l| l.trim_start().starts_with("MaxArraySize"))
                .and_then(|l| l.split('=').nth(1))
                .and_then(|v| v.trim().parse().ok())
        })
        .unwrap_or(1001)
}

fn shard_file(dir: &Path, k: &str, n: u64) -> String {
    format!("{}/shards/shard-{k}-of-{n}.sqlite", dir.display())
}

/// An `#SBATCH` line, its value escaped for sbatch's parser.
fn directive(option: &str, value: &str) -> Result<String, Failure> {
    let value = sbatch_value(option, value).map_err(|m| Failure::input(anyhow::anyhow!(m)))?;
    Ok(format!("#SBATCH {option}={value}\n"))
}

/// `--output` of a task: the log file under `dir`, `%` doubled so that only the pattern's
/// own `%a` is a Slurm file-name pattern.
fn log_directive(dir: &Path, file: &str) -> Result<String, Failure> {
    directive("--output", &format!("{}/logs/{file}", dir.display().to_string().replace('%', "%%")))
}

/// The scripts of a submission: one per array chunk (with its path) and the merge job.
struct Scripts {
    arrays: Vec<(PathBuf, String)>,
    merge: String,
}

fn scripts(
    args: &SubmitArgs,
    name: &str,
    dir: &Path,
    job: &Path,
    into: &Path,
    nrev: &Path,
) -> Result<Scripts, Failure> {
    let path_text = |what: &str, path: &Path| {
        let text = path.to_str().ok_or_else(|| {
            Failure::input(anyhow::anyhow!("{what} {}: not UTF-8, cannot go into a script", path.display()))
        })?;
        refuse_control(what, text).map_err(|m| Failure::input(anyhow::anyhow!(m)))?;
        Ok::<_, Failure>(text.to_string())
    };
    let dir_text = path_text("--dir", dir)?;
    let (job, into, nrev) = (path_text("job file", job)?, path_text("--into", into)?, path_text("--nrev", nrev)?);
    let chunk = args.max_array_size.unwrap_or_else(max_array_size).max(1);
    let n = args.shards;
    let mut header = format!("#!/bin/bash\n#SBATCH --cpus-per-task={}\n", args.cpus_per_task);
    if let Some(p) = &args.partition {
        header.push_str(&directive("--partition", p)?);
    }
    if let Some(t) = &args.time {
        header.push_str(&directive("--time", t)?);
    }
    let mut arrays = Vec::new();
    for (c, offset) in (0..n).step_by(chunk as usize).enumerate() {
        let size = chunk.min(n - offset);
        let throttle = args.throttle.map(|m| format!("%{m}")).unwrap_or_default();
        let script = format!(
            "{header}{job_name}#SBATCH --array=0-{last}{throttle}\n{output}\
             set -euo pipefail\n# Shard K of {n}; rerun any task and its shard resumes where it stopped.\n\
             K=$((SLURM_ARRAY_TASK_ID + {offset}))\n\
             exec {nrev} run {job} --shard \"$K/{n}\" --db {shards}\"$K\"{shards_end} --threads \"${{SLURM_CPUS_PER_TASK:-1}}\" --quiet\n",
            job_name = directive("--job-name", &format!("nrev-{name}"))?,
            last = size - 1,
            output = log_directive(dir, &format!("shard-%a-chunk-{c}.out"))?,
            nrev = shell_quote(&nrev),
            job = shell_quote(&job),
            shards = shell_quote(&format!("{dir_text}/shards/shard-")),
            shards_end = shell_quote(&format!("-of-{n}.sqlite")),
        );
        arrays.push((dir.join(format!("array-{c}.sbatch")), script));
    }
    let merge = format!(
        "#!/bin/bash\n{job_name}{output}set -euo pipefail\n\
         shopt -s nullglob\nexec {nrev} merge {shards}shard-*-of-{n}.sqlite --into {into}\n",
        job_name = directive("--job-name", &format!("nrev-{name}-merge"))?,
        output = log_directive(dir, "merge.out")?,
        nrev = shell_quote(&nrev),
        shards = shell_quote(&format!("{dir_text}/shards/")),
        into = shell_quote(&into),
    );
    Ok(Scripts { arrays, merge })
}

fn submit(args: &SubmitArgs) -> Result<(), Failure> {
    let spec = job::load(&args.job).map_err(Failure::input)?;
    if !(1..=MAX_SHARDS).contains(&args.shards) {
        return Err(Failure::input(anyhow::anyhow!("--shards must be between 1 and {MAX_SHARDS}")));
    }
    if args.throttle == Some(0) || args.cpus_per_task == 0 {
        return Err(Failure::input(anyhow::anyhow!("--throttle and --cpus-per-task must be at least 1")));
    }
    let job = absolute(&args.job)?;
    let into = absolute(&args.into)?;
    let dir = absolute(&args.dir.clone().unwrap_or_else(|| Path::new("slurm").join(&spec.name)))?;
    let nrev = match &args.nrev {
        Some(p) => absolute(p)?,
        None => std::env::current_exe().map_err(Failure::runtime)?,
    };
    let n = args.shards;
    let Scripts { arrays, merge } = scripts(args, &spec.name, &dir, &job, &into, &nrev)?;
    if args.dry_run {
        for (path, script) in &arrays {
            println!("# {}\n{script}", path.display());
        }
        println!("# {} (sbatch --dependency=afterany:<array job ids>)\n{merge}", dir.join("merge.sbatch").display());
        return Ok(());
    }
    for sub in ["shards", "logs"] {
        std::fs::create_dir_all(dir.join(sub))
            .map_err(|e| Failure::runtime(anyhow::anyhow!("creating {}: {e}", dir.display())))?;
    }
    let write = |path: &Path, text: &str| {
        std::fs::write(path, text).map_err(|e| Failure::runtime(anyhow::anyhow!("writing {}: {e}", path.display())))
    };
    let mut array_jobs = Vec::new();
    for (path, script) in &arrays {
        write(path, script)?;
        array_jobs.push(sbatch(&[path.to_string_lossy().as_ref()])?);
    }
    let merge_path = dir.join("merge.sbatch");
    write(&merge_path, &merge)?;
    let dependency = format!("--dependency=afterany:{}", array_jobs.join(":"));
    let merge_job = sbatch(&[&dependency, merge_path.to_string_lossy().as_ref()])?;
    let submission = Submission {
        study: spec.name.clone(),
        shards: n,
        job,
        into,
        array_jobs: array_jobs.clone(),
        merge_job: Some(merge_job.clone()),
    };
    write(&dir.join("submission.json"), &serde_json::to_string_pretty(&submission).map_err(Failure::runtime)?)?;
    println!(
        "submitted study {}: {n} shards as array job(s) {} and merge job {merge_job} into {}; scripts in {}",
        spec.name,
        array_jobs.join(", "),
        submission.into.display(),
        dir.display()
    );
    Ok(())
}

/// `sbatch --parsable ARGS`, returning the job id.
fn sbatch(args: &[&str]) -> Result<String, Failure> {
    let output = Command::new("sbatch").arg("--parsable").args(args).output().map_err(|e| {
        Failure::runtime(anyhow::anyhow!("running sbatch: {e} (is Slurm installed? use --dry-run to see the scripts)"))
    })?;
    if !output.status.success() {
        return Err(Failure::runtime(anyhow::anyhow!(
            "sbatch {}: {}",
            args.join(" "),
            String::from_utf8_lossy(&output.stderr).trim()
        )));
    }
    let text = String::from_utf8_lossy(&output.stdout);
    Ok(text.trim().split(';').next().unwrap_or_default().to_string())
}

fn status(args: &StatusArgs) -> Result<(), Failure> {
    let mut submissions = Vec::new();
    let direct = args.dir.join("submission.json");
    if direct.exists() {
        submissions.push(args.dir.clone());
    } else if let Ok(entries) = std::fs::read_dir(&args.dir) {
        for entry in entries.flatten() {
            if entry.path().join("submission.json").exists() {
                submissions.push(entry.path());
            }
        }
    }
    if submissions.is_empty() {
        return Err(Failure::input(anyhow::anyhow!(
            "no submission under {} (nrev slurm submit writes submission.json)",
            args.dir.display()
        )));
    }
    submissions.sort();
    runtime()?.block_on(async {
        for dir in submissions {
            let text = std::fs::read_to_string(dir.join("submission.json")).map_err(Failure::runtime)?;
            let submission: Submission = serde_json::from_str(&text)
                .map_err(|e| Failure::input(anyhow::anyhow!("{}: {e}", dir.join("submission.json").display())))?;
            let mut lines = vec![["shard", "ok", "failed", "pending", "state"].map(String::from).to_vec()];
            let (mut ok, mut failed, mut pending, mut started) = (0, 0, 0, 0);
            for k in 0..submission.shards {
                let path = PathBuf::from(shard_file(&dir, &k.to_string(), submission.shards));
                let row = if !path.exists() {
                    vec![format!("{k}/{}", submission.shards), "-".into(), "-".into(), "-".into(), "not started".into()]
                } else {
                    let mut store = open_existing(&path).await?;
                    match store.find_study(&submission.study).await.map_err(Failure::runtime)? {
                        None => vec![format!("{k}/{}", submission.shards), "-".into(), "-".into(), "-".into(), "starting".into()],
                        Some(study) => {
                            let s = store.status(study.id).await.map_err(Failure::runtime)?;
                            started += 1;
                            (ok, failed, pending) = (ok + s.ok, failed + s.failed, pending + s.pending);
                            let state = if s.pending == 0 { "done" } else { "running or stopped" };
                            vec![format!("{k}/{}", submission.shards), s.ok.to_string(), s.failed.to_string(), s.pending.to_string(), state.into()]
                        }
                    }
                };
                lines.push(row);
            }
            println!(
                "study {} ({} shards, {started} started; array job {}, merge job {}): {ok} ok, {failed} failed, {pending} pending in started shards; merged into {}",
                submission.study,
                submission.shards,
                submission.array_jobs.join(","),
                submission.merge_job.as_deref().unwrap_or("-"),
                submission.into.display()
            );
            print!("{}", super::table::render(&lines));
        }
        Ok(())
    })
}
