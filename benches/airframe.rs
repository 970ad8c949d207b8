//! Detailed airframe model (issue 6): the per-sample path after the one-time reduction.
//!
//! Targets: one non-linear seat-response point (friction iteration converged to 1e-6)
//! under 5 ms; a 10,000-sample Monte Carlo in minutes on 2 cores. Peer: the same point by
//! a direct solve of the full 178,734-DOF deck (one sparse LDLᵀ at the excitation
//! frequency, `airframe::direct`), which is what a study without the reduction would pay
//! per sample and per configuration.
//!
//! The reduction of `jobs/airframe/example_airframe.bdf` is built on the first run and
//! cached in `target/nrev-bench-cache`.

use criterion::{Criterion, criterion_group, criterion_main};
use nrev::airframe::response::{AirframeOperatingPoint, FrictionSolver};
use nrev::airframe::spec::AirframeSpec;
use rayon::prelude::*;
use std::hint::black_box;
use std::path::Path;

fn spec() -> AirframeSpec {
    AirframeSpec {
        cache_dir: Path::new(env!("CARGO_MANIFEST_DIR")).join("target/nrev-bench-cache"),
        ..AirframeSpec::default()
    }
}

fn points(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::env::set_current_dir(root).expect("repository root");
    let (model, _) = spec().load(root, true).expect("example deck reduces");
    let mut group = c.benchmark_group("airframe_point");
    for forcing_n in [5e3, 20e3] {
        let point = AirframeOperatingPoint { forcing_n, ..AirframeOperatingPoint::default() };
        group.bench_function(format!("equivalent/{}kN", forcing_n / 1e3), |b| {
            b.iter(|| model.evaluate(black_box(&point), FrictionSolver::Equivalent, false).expect("solves"))
        });
        group.bench_function(format!("harmonic_balance/{}kN", forcing_n / 1e3), |b| {
            b.iter(|| model.evaluate(black_box(&point), FrictionSolver::HarmonicBalance, false).expect("solves"))
        });
    }
    group.finish();

    let mut group = c.benchmark_group("airframe_monte_carlo");
    group.sample_size(10);
    let samples: Vec<AirframeOperatingPoint> = (0..10_000)
        .map(|i| {
            let u = |k: u64| ((i as u64 * 2_654_435_761 + k * 40_503) % 10_007) as f64 / 10_007.0;
            AirframeOperatingPoint {
                forcing_n: 2e3 + 18e3 * u(1),
                friction_n: 300.0 + 400.0 * u(2),
                rotor_speed_deviation_pct: 4.0 * u(3) - 2.0,
                inertance_detuning_pct: 0.0,
            }
        })
        .collect();
    group.bench_function("10k_samples_equivalent", |b| {
        b.iter(|| samples.par_iter().filter(|p| model.evaluate(p, FrictionSolver::Equivalent, false).is_ok()).count())
    });
    group.finish();
}

fn direct_peer(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let deck_path = root.join(nrev::airframe::spec::EXAMPLE_DECK);
    let deck = nrev::nastran::read_deck(&deck_path).expect("example deck");
    let model = nrev::fem::resolve(&deck, &nrev::fem::Params::default()).expect("resolves");
    let layout = nrev::airframe::layout::Layout::resolve(&model, &Default::default(), &deck_path).expect("layout");
    let system = nrev::fem::assemble(&model).expect("assembles");
    let coordinates = nrev::airframe::coordinates::Coordinates::of(&model, &layout);
    let mut group = c.benchmark_group("airframe_direct_fe_peer");
    group.sample_size(10);
    group.bench_function("one_frequency_full_deck", |b| {
        b.iter(|| nrev::airframe::direct::direct_receptances(&system, &coordinates, &[20.0], &[]).expect("solves"))
    });
    group.finish();
}

criterion_group!(benches, points, direct_peer);
criterion_main!(benches);
