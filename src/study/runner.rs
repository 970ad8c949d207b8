//! Parallel evaluation of samples: rayon across samples, one sample per task, results
//! handed to a sink (the CLI's database writer) as they finish.
//!
//! Each sample's inputs are a pure function of (spec, seed, index) and each solve is
//! sequential, so the thread count changes only the order in which results arrive,
//! never their values. A panic inside a model is caught and stored as a failed sample
//! ("internal error"), so one bad sample cannot stop a study.

use super::models::SampleModel;
use crate::store::SampleResult;
use rayon::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::Instant;

/// Evaluate sample `index` with `inputs`.
pub fn evaluate_one(model: &SampleModel, index: u64, inputs: &[f64]) -> SampleResult {
    let start = Instant::now();
    let outcome = match catch_unwind(AssertUnwindSafe(|| model.evaluate(inputs))) {
        Ok(outcome) => outcome,
        Err(panic) => {
            let what =
                panic.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| panic.downcast_ref::<String>().cloned());
            Err(format!("internal error (please report): {}", what.unwrap_or_default()))
        }
    };
    SampleResult { index, outcome, wall_time_s: start.elapsed().as_secs_f64() }
}

/// Evaluate every `(index, inputs)` of `work` on `threads` threads, passing each result
/// to `sink`; stops early once `sink` returns `false` (its consumer has gone).
pub fn execute(
    model: &SampleModel,
    work: &[(u64, Vec<f64>)],
    threads: usize,
    sink: impl Fn(SampleResult) -> bool + Sync,
) -> Result<(), rayon::ThreadPoolBuildError> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
    pool.install(|| {
        // An early stop is reported by the consumer, not here.
        let _ = work
            .par_iter()
            .try_for_each(|(index, inputs)| if sink(evaluate_one(model, *index, inputs)) { Ok(()) } else { Err(()) });
    });
    Ok(())
}
