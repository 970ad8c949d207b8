//! `nrev diagnose` on a 51-recording campaign in the paper's layout (tests/cli/synthetic.rs:
//! 15 no-disc friction tests below 1 Hz, 36 disc tests 1–20 Hz, 2 kHz) with hidden
//! viscous damping and a force offset.
//!
//! Target (issue 8): under 60 s on 2 cores. Plain harness: `cargo bench --bench diagnose`;
//! `cargo bench --bench diagnose -- small` times the reduced layout of the blind suite
//! (22 recordings) instead, for quick comparisons; `hidden=backlash seed=16 max=2` runs
//! any campaign of `r8_blind_score_on_synthetic_campaigns` (its seeds are in the test).

#[path = "../tests/cli/synthetic.rs"]
#[allow(dead_code)]
mod synthetic;

use std::time::Instant;

fn main() -> anyhow::Result<()> {
    let dir = tempfile::tempdir()?;
    let args: Vec<String> = std::env::args().collect();
    let value = |key: &str| args.iter().find_map(|a| a.strip_prefix(key).map(str::to_string));
    let full = !args.iter().any(|a| a == "small");
    // `hidden=a,b seed=N max=K`: any campaign of the blind suite instead.
    let hidden: Vec<&'static str> = match value("hidden=") {
        Some(names) => names.split(',').map(|n| &*Box::leak(n.to_string().into_boxed_str())).collect(),
        None => vec!["viscous_damping", "force_offset"],
    };
    let seed = value("seed=").and_then(|s| s.parse().ok()).unwrap_or(42);
    synthetic::write(dir.path(), seed, &hidden, full);
    let campaign = nrev::ident::campaign::load(dir.path())?;
    let clock = Instant::now();
    let mut options = nrev::ident::diagnose::Options::default();
    if let Some(k) = value("max=").and_then(|s| s.parse().ok()) {
        options.max_effects = k;
    }
    let (diagnosis, _) = nrev::ident::diagnose::diagnose(&campaign, options)?;
    let seconds = clock.elapsed().as_secs_f64();
    let names: Vec<&str> = diagnosis.effects.iter().map(|e| e.name).collect();
    println!(
        "{} recordings: diagnosis in {seconds:.1} s on {} threads; named {names:?}",
        campaign.recordings.len(),
        rayon::current_num_threads()
    );
    for c in diagnosis.candidates.iter().filter(|c| c.seconds > 1.0) {
        println!("  step {} {:?}: {:.1} s", c.step, c.effects, c.seconds);
    }
    Ok(())
}
