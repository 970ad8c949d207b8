//! `nrev correlate` end to end (identification, FE modes without cache, correlation,
//! location, updating, re-solve of the updated model) on a concealed test of the 2 000-grid
//! example airframe: 20 accelerometers, two shakers (fit) and a held-out excitation, FRFs of
//! the deck with a 60 kg mass the model lacks by modal superposition of its modes (or by
//! direct frequency response, tests/cli/correlate_direct.rs, with `NREV_BENCH_DIRECT=1`).
//!
//! Target (issue 17): under 60 s on 2 cores. `NREV_BENCH_AIRFRAME=1` also runs the shipped
//! 29 804-grid airframe (target 10 min), its test FRFs by modal superposition of the truth's
//! modes (a direct response of 179k DOF per line would take longer than the bench).
//! Plain harness: `cargo bench --bench correlate`.

#[path = "../tests/cli/correlate_direct.rs"]
mod correlate_direct;
#[path = "../tests/cli/correlate_gen.rs"]
#[allow(dead_code)]
mod correlate_gen;

use correlate_gen::{FIRST_LINE_HZ, LINE_STEP_HZ, Lcg, Modes, layout, test_toml, uff};
use std::path::Path;
use std::time::Instant;

/// The modes of a deck in the generator's layout (shapes per grid, 6 components, CD frame).
fn modes_of(deck: &nrev::nastran::Deck, max_hz: f64) -> anyhow::Result<Modes> {
    let model = nrev::fem::resolve(deck, &nrev::fem::Params::default())?;
    let system = nrev::fem::assemble(&model)?;
    let m = nrev::fem::modes_of(
        &model,
        &system,
        &nrev::fem::ModeRequest::below_hz(max_hz),
        &Default::default(),
        model.reference_point_m,
    )?;
    Ok(Modes {
        eigenvalues: m.eigenvalues_rad2_s2.clone(),
        grids: m.grid_ids.iter().map(|&g| g as u64).collect(),
        shapes: (0..m.frequencies_hz.len())
            .map(|r| (0..m.grid_ids.len()).map(|g| std::array::from_fn(|c| m.shapes[(6 * g + c, r)])).collect())
            .collect(),
    })
}

/// Writes the test folder; `direct` chooses direct frequency response (else modal superposition).
fn write_test(dir: &Path, nominal: &Modes, truth_path: &Path, direct: bool) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut rng = Lcg(17);
    let (sensors, excitations, lines) = layout(nominal, &mut rng);
    let frfs = if direct {
        correlate_direct::direct_frfs(truth_path, &sensors, &excitations, &lines, 0.01, &mut rng)
    } else {
        let truth = nrev::nastran::read_deck(truth_path).map_err(|e| anyhow::anyhow!("{e}"))?;
        correlate_gen::frfs(&modes_of(&truth, 60.0)?, &sensors, &excitations, &lines, 0.012, 0.01, &mut rng)
    };
    let (fit, held): (Vec<_>, Vec<_>) = frfs.into_iter().partition(|(_, e, _)| *e < 2);
    std::fs::write(dir.join("shakers.uff"), uff(&fit, &sensors, &excitations, FIRST_LINE_HZ, LINE_STEP_HZ))?;
    std::fs::write(dir.join("hammer.uff"), uff(&held, &sensors, &excitations, FIRST_LINE_HZ, LINE_STEP_HZ))?;
    std::fs::write(
        dir.join("test.toml"),
        test_toml("bench", &sensors, &excitations, &[("shakers.uff", "fit"), ("hammer.uff", "validation")], ""),
    )?;
    Ok(())
}

fn case(dir: &Path, deck_path: &Path, mass_grid: u32, direct: bool) -> anyhow::Result<()> {
    let text = std::fs::read_to_string(deck_path)?;
    let truth_path = dir.join("truth.bdf");
    std::fs::write(
        &truth_path,
        text.replacen("ENDDATA", &format!("CONM2   90001   {mass_grid:<8}        60.\nENDDATA"), 1),
    )?;
    let deck = nrev::nastran::read_deck(deck_path).map_err(|e| anyhow::anyhow!("{e}"))?;
    let clock = Instant::now();
    let nominal = modes_of(&deck, 60.0)?;
    write_test(&dir.join("gvt"), &nominal, &truth_path, direct)?;
    println!("{}: test generated in {:.1} s", deck_path.display(), clock.elapsed().as_secs_f64());
    let clock = Instant::now();
    let options = nrev::correlate::Options::default().with_cache_dir(None);
    let (c, _) = nrev::correlate::correlate(deck_path, &deck, &dir.join("gvt"), &options)?;
    let seconds = clock.elapsed().as_secs_f64();
    println!(
        "{} grids, 20 sensors: correlation + updating in {seconds:.1} s on {} threads ({} test modes, {} pairs, {} candidates, {} basis modes)",
        deck.grids.len(),
        rayon::current_num_threads(),
        c.test_modes.len(),
        c.pairs.len(),
        c.updating.n_candidates,
        c.updating.n_basis_modes
    );
    for ch in &c.changes {
        println!("  change {} at {}: {:?}", ch.name, ch.place, ch.params);
    }
    // NREV_BENCH_STEPS=1: every selection step (the candidates offered and why (not)).
    if std::env::var("NREV_BENCH_STEPS").is_ok_and(|v| v == "1") {
        for s in &c.updating.steps {
            println!(
                "  step {:?}: chi2 {:.1}, f RMS {:.3}%, held-out {:.4}: {}",
                s.changes, s.chi2, s.frequency_rms_error_pct, s.frf_nrmse_validation, s.reason
            );
        }
    }
    println!(
        "  frequency RMS error {:.2}% -> {:.2}%, mean MAC {:.3} -> {:.3}, held-out FRF NRMSE {:.3} -> {:.3}",
        c.fit.frequency_rms_error_pct_nominal,
        c.fit.frequency_rms_error_pct_updated,
        c.fit.mean_mac_nominal,
        c.fit.mean_mac_updated,
        c.fit.frf_nrmse_nominal_validation,
        c.fit.frf_nrmse_updated_validation
    );
    Ok(())
}

fn main() -> anyhow::Result<()> {
    let dir = tempfile::tempdir()?;
    let deck_path = dir.path().join("deck.bdf");
    let mut file = std::io::BufWriter::new(std::fs::File::create(&deck_path)?);
    nrev::example_airframe::write_example_airframe(2_000, &mut file)?;
    drop(file);
    // A boom grid of the 2 000-grid deck (x ≈ 10 m, top).
    // Test FRFs by modal superposition of the truth's modes; NREV_BENCH_DIRECT=1: by direct
    // frequency response (a complex sparse LU per line, ~6 CPU-min; not timed either way).
    let direct = std::env::var("NREV_BENCH_DIRECT").is_ok_and(|v| v == "1");
    case(dir.path(), &deck_path, boom_grid(&deck_path)?, direct)?;
    if std::env::var("NREV_BENCH_AIRFRAME").is_ok() {
        let big = Path::new(env!("CARGO_MANIFEST_DIR")).join("jobs/airframe/example_airframe.bdf");
        let sub = dir.path().join("airframe");
        std::fs::create_dir_all(&sub)?;
        case(&sub, &big, boom_grid(&big)?, false)?;
    }
    Ok(())
}

/// The highest grid near x = 10 m (on the tail boom).
fn boom_grid(deck_path: &Path) -> anyhow::Result<u32> {
    let deck = nrev::nastran::read_deck(deck_path).map_err(|e| anyhow::anyhow!("{e}"))?;
    deck.grids
        .values()
        .filter(|g| g.id >= 1001 && (g.x[0] - 10.0).abs() < 0.3)
        .max_by(|a, b| a.x[2].total_cmp(&b.x[2]))
        .map(|g| g.id)
        .ok_or_else(|| anyhow::anyhow!("no boom grid near x = 10 m"))
}
