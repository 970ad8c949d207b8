//! Runner overhead: storing results (the per-sample database and bookkeeping cost).
//!
//! Target (issue 3): under 20 µs per sample, at least 50,000 stored results per second.
//! Plain harness: creates a study of 100,000 samples in a temporary SQLite file, then
//! stores 100,000 results (15 outputs each) in the runner's batches of 4096, and prints
//! the rates. `cargo bench --bench runner`.

use nrev::store::{NewStudy, Provenance, SampleResult, Store};
use std::time::Instant;

const N: usize = 100_000;
const BATCH: usize = 4096;

fn main() -> anyhow::Result<()> {
    let dir = tempfile::tempdir()?;
    let runtime = tokio::runtime::Builder::new_current_thread().enable_time().build()?;
    runtime.block_on(async {
        let mut store = Store::open(&dir.path().join("bench.sqlite")).await?;
        let inputs: Vec<String> = ["forcing_n", "friction_n", "rotor_speed_deviation_pct"].map(String::from).to_vec();
        let quarter = nrev::study::models::info("quarter").expect("registered");
        let outputs: Vec<String> = quarter.outputs.iter().map(|o| o.name.to_string()).collect();
        let provenance =
            Provenance { nrev_version: "bench".into(), git_revision: None, git_dirty: None, host: "bench".into() };
        let study = NewStudy {
            name: "bench",
            spec_toml: "",
            spec_hash: "0",
            seed: 0,
            model: "quarter",
            solver: "exact",
            design: "monte_carlo",
            input_names: &inputs,
            output_names: &outputs,
        };
        let start = Instant::now();
        store.create_study(&study, &provenance, None, (0..N).map(|i| (i as u64, vec![i as f64, 500.0, 0.1]))).await?;
        let create_s = start.elapsed().as_secs_f64();
        let row = store.find_study("bench").await?.expect("created");
        let run = store.start_run(row.id, &provenance, 1, "bench").await?;
        let results: Vec<SampleResult> = (0..N as u64)
            .map(|index| SampleResult {
                index,
                outcome: Ok((0..15).map(|k| index as f64 * 1e-3 + k as f64).collect()),
                wall_time_s: 5e-5,
            })
            .collect();
        let start = Instant::now();
        for batch in results.chunks(BATCH) {
            store.write_results(&row, run, batch).await?;
        }
        let write_s = start.elapsed().as_secs_f64();
        println!(
            "runner/create_samples/100k  {:>9.0} samples/s  ({:.2} µs each)",
            N as f64 / create_s,
            create_s / N as f64 * 1e6
        );
        println!(
            "runner/store_results/100k   {:>9.0} results/s  ({:.2} µs each)",
            N as f64 / write_s,
            write_s / N as f64 * 1e6
        );
        anyhow::Ok(())
    })
}
