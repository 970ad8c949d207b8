//! `nrev diagnose` on a 51-recording campaign in the paper's layout (tests/cli/synthetic.rs:
//! 15 no-disc friction tests below 1 Hz, 36 disc tests 1–20 Hz, 2 kHz) with hidden
//! viscous damping and a force offset.
//!
//! Target (issue 8): under 60 s on 2 cores. Plain harness: `cargo bench --bench diagnose`;
//! `cargo bench --bench diagnose -- small` times the reduced layout of the blind suite
//! (26 recordings) instead, for quick comparisons.

#[path = "../tests/cli/synthetic.rs"]
#[allow(dead_code)]
mod synthetic;

use std::time::Instant;

fn main() -> anyhow::Result<()> {
    let dir = tempfile::tempdir()?;
    let full = !std::env::args().any(|a| a == "small");
    synthetic::write(dir.path(), 42, &["viscous_damping", "force_offset"], full);
    let campaign = nrev::ident::campaign::load(dir.path())?;
    let clock = Instant::now();
    let (diagnosis, _) = nrev::ident::diagnose::diagnose(&campaign, Default::default())?;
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
