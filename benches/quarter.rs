//! Per-sample path of the quarter model: one non-linear steady-state point.
//!
//! Target (issue 2): f_g = 10 kN, f_f = 500 N, 20 Hz, exact solver, under 1 ms on one
//! core. The peer, an event-driven scipy integration, is `benches/peer/quarter_scipy.py`.

use criterion::{Criterion, criterion_group, criterion_main};
use nrev::physics::quarter::{QuarterCase, QuarterModel};
use nrev::physics::response::{Solver, evaluate};
use std::hint::black_box;

fn case(forcing_n: f64) -> QuarterCase {
    QuarterCase::tuned(QuarterModel::default(), forcing_n, 500.0, 20.0).expect("Table 1 is valid")
}

fn steady_state(c: &mut Criterion) {
    let mut group = c.benchmark_group("quarter_point");
    for forcing_n in [3e3, 10e3, 20e3] {
        let case = case(forcing_n);
        for solver in [Solver::Exact, Solver::Equivalent] {
            let id = format!("{}/{}kN", solver.name(), forcing_n / 1e3);
            group.bench_function(id, |b| b.iter(|| evaluate(black_box(&case), solver).expect("solves")));
        }
    }
    group.finish();
}

criterion_group!(benches, steady_state);
criterion_main!(benches);
