//! `nrev merge SHARD.sqlite... --into DB`: gather shard databases into one.
//!
//! A study missing from the target is created there with all its samples (expanded from
//! the stored job, which the spec hash pins), then each shard's results are copied in;
//! merging twice is harmless. Shards of another specification are refused.

use super::{Failure, open_store, provenance, runtime};
use crate::store::{NewStudy, Store, StudyRow};
use crate::study::design::Plan;
use crate::study::job;
use clap::Args;
use std::path::{Path, PathBuf};

/// Arguments of `nrev merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard databases written by `nrev run --shard K/N`.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// The merged database (created if missing).
    #[arg(long)]
    into: PathBuf,
}

/// Run `nrev merge`. Exit code 2 when a shard was refused.
pub fn run(args: &MergeArgs) -> Result<(), Failure> {
    runtime()?.block_on(async {
        let mut target = open_store(&args.into).await?;
        let mut refused = Vec::new();
        let mut touched = Vec::new();
        for path in &args.shards {
            if path.canonicalize().ok() == args.into.canonicalize().ok() {
                refused.push(format!("{}: is the target itself", path.display()));
                continue;
            }
            match merge_one(&mut target, path).await {
                Ok(names) => touched.extend(names),
                Err(e) => refused.push(format!("{}: {e:#}", path.display())),
            }
        }
        touched.sort();
        touched.dedup();
        for name in &touched {
            if let Some(study) = target.find_study(name).await.map_err(Failure::runtime)? {
                let status = target.status(study.id).await.map_err(Failure::runtime)?;
                println!(
                    "study {name} in {}: {} total, {} ok, {} failed, {} pending",
                    args.into.display(),
                    study.n_samples,
                    status.ok,
                    status.failed,
                    status.pending
                );
            }
        }
        if refused.is_empty() {
            Ok(())
        } else {
            Err(Failure::input(anyhow::anyhow!("refused:\n  {}", refused.join("\n  "))))
        }
    })
}

/// Merge every study of one shard file; returns their names.
async fn merge_one(target: &mut Store, path: &Path) -> anyhow::Result<Vec<String>> {
    let studies = target.attach_shard(path).await?;
    let mut names = Vec::new();
    let mut outcome = Ok(());
    for shard_study in &studies {
        match merge_study(target, shard_study).await {
            Ok(()) => names.push(shard_study.name.clone()),
            Err(e) => {
                outcome = Err(e);
                break;
            }
        }
    }
    target.detach_shard().await?;
    outcome.map(|()| names)
}

async fn merge_study(target: &mut Store, shard_study: &StudyRow) -> anyhow::Result<()> {
    let into = match target.find_study(&shard_study.name).await? {
        Some(existing) if existing.shard.is_some() => {
            anyhow::bail!("the target holds study `{}` as a shard itself; merge into a new database", existing.name)
        }
        Some(existing) => existing,
        None => create_whole(target, shard_study).await?,
    };
    let outcome = target.merge_shard_study(shard_study, &into).await?;
    let part = shard_study.shard.map(|s| format!(" shard {s}")).unwrap_or_default();
    println!(
        "merged {}{part}: {} results added, {} already present, {} runs added",
        shard_study.name, outcome.results_added, outcome.results_present, outcome.runs_added
    );
    Ok(())
}

/// Create `like` in the target as a whole study with every sample of its plan.
async fn create_whole(target: &mut Store, like: &StudyRow) -> anyhow::Result<StudyRow> {
    let spec = job::parse(&format!("stored job of study {}", like.name), &like.spec_toml)?;
    if spec.spec_hash != like.spec_hash {
        anyhow::bail!(
            "study `{}`: its stored job no longer hashes to its spec hash (written by another nrev version?)",
            like.name
        );
    }
    let plan = Plan::new(&spec).map_err(|e| anyhow::anyhow!("study `{}`: {e}", like.name))?;
    let new = NewStudy {
        name: &like.name,
        spec_toml: &like.spec_toml,
        spec_hash: &like.spec_hash,
        seed: like.seed,
        model: &like.model,
        solver: &like.solver,
        design: &like.design,
        input_names: &like.input_names,
        output_names: &like.output_names,
    };
    let samples: Vec<(u64, Vec<f64>)> = (0..plan.len()).map(|i| (i, plan.inputs(i))).collect();
    target.create_study(&new, &provenance(), None, samples.into_iter()).await?;
    target.find_study(&like.name).await?.ok_or_else(|| anyhow::anyhow!("study `{}` vanished after creation", like.name))
}
