//! `nrev airframe`: one operating point of the detailed helicopter model (paper §3.2), or
//! the accuracy of its reduction against the direct full-FE response (`--validate`).

use super::Failure;
use crate::airframe::Error;
use crate::airframe::response::{AirframeOperatingPoint, FrictionSolver};
use crate::airframe::spec::AirframeSpec;
use clap::{Args, ValueEnum};
use std::path::PathBuf;

/// Friction solver on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum Solver {
    /// Iterated equivalent viscous damping (the paper's method).
    Equivalent,
    /// Multi-harmonic balance.
    HarmonicBalance,
}

/// Arguments of `nrev airframe`.
#[derive(Debug, Args)]
pub struct AirframeArgs {
    /// NASTRAN deck [default: the shipped example airframe].
    #[arg(long)]
    deck: Option<PathBuf>,
    /// A bulk-data file read after the deck, as if INCLUDEd at its end: the updated-model
    /// include `nrev correlate` writes (its cards replace same-id cards), added CONM2 … .
    /// Repeatable.
    #[arg(long, value_name = "FILE")]
    include: Vec<PathBuf>,
    /// N/rev hub force amplitude (N).
    #[arg(long, default_value_t = crate::physics::quarter::DEFAULT_FORCING_N, allow_negative_numbers = true)]
    forcing_n: f64,
    /// Coulomb friction of each inerter (N).
    #[arg(long, default_value_t = crate::physics::quarter::DEFAULT_FRICTION_N, allow_negative_numbers = true)]
    friction_n: f64,
    /// Rotor speed deviation from nominal (%).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    rotor_speed_deviation_pct: f64,
    /// Inertance detuning from the tuned value (%).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    inertance_detuning_pct: f64,
    /// Friction solver for the non-linear configuration (both are reported).
    #[arg(long, value_enum, default_value_t = Solver::Equivalent)]
    solver: Solver,
    /// Odd harmonics of the harmonic balance.
    #[arg(long, default_value_t = 5)]
    harmonics: usize,
    /// Fixed-interface modes kept below this frequency (Hz).
    #[arg(long, default_value_t = 50.0)]
    cutoff_hz: f64,
    /// Folder of the reduction cache (keyed by the deck's content hash).
    #[arg(long, default_value = ".nrev-cache")]
    cache_dir: PathBuf,
    /// Rebuild the reduction even if cached (and do not write the cache).
    #[arg(long)]
    no_cache: bool,
    /// Largest fixed-interface problem (DOFs) solved densely when Lanczos falls short of the
    /// Sturm count; 0: Lanczos only (then an incomplete mode set fails the reduction).
    #[arg(long)]
    dense_max_dof: Option<usize>,
    /// Compare Craig–Bampton, modal truncation and truncation with residual flexibility
    /// with the direct full-FE frequency response instead.
    #[arg(long)]
    validate: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Bad decks, layouts and parameters are input errors (exit 2); solver failures are runtime
/// errors (exit 1).
fn failure(e: Error) -> Failure {
    match e {
        Error::Layout { .. } | Error::Input { .. } | Error::Parameter { .. } | Error::Fem(_) => Failure::input(e),
        _ => Failure::runtime(e),
    }
}

/// Run `nrev airframe`.
pub fn run(args: &AirframeArgs) -> Result<(), Failure> {
    let spec = AirframeSpec {
        deck: args.deck.clone(),
        include: args.include.clone(),
        cutoff_hz: args.cutoff_hz,
        n_harmonics: args.harmonics,
        cache_dir: args.cache_dir.clone(),
        dense_max_dof: args.dense_max_dof,
        solver: match args.solver {
            Solver::Equivalent => FrictionSolver::Equivalent,
            Solver::HarmonicBalance => FrictionSolver::HarmonicBalance,
        },
        ..AirframeSpec::default()
    };
    if args.validate {
        return validate(&spec, args.json);
    }
    let clock = std::time::Instant::now();
    let (model, cached) = spec.load(std::path::Path::new(""), !args.no_cache).map_err(failure)?;
    let load_s = clock.elapsed().as_secs_f64();
    let point = AirframeOperatingPoint {
        forcing_n: args.forcing_n,
        friction_n: args.friction_n,
        rotor_speed_deviation_pct: args.rotor_speed_deviation_pct,
        inertance_detuning_pct: args.inertance_detuning_pct,
    };
    let clock = std::time::Instant::now();
    let r = model.evaluate(&point, spec.solver, true).map_err(failure)?;
    let solve_s = clock.elapsed().as_secs_f64();
    if !r.converged {
        eprintln!(
            "warning: the friction solver did not converge (residual {:.3e}); results are the last iterate",
            r.residual
        );
    }
    if args.json {
        let mut value = serde_json::to_value(&r).map_err(Failure::runtime)?;
        value["reduction_cached"] = cached.into();
        value["reduction_time_s"] = model.reduction.build_time_s.into();
        value["load_time_s"] = load_s.into();
        value["solve_time_s"] = solve_s.into();
        println!("{}", serde_json::to_string_pretty(&value).map_err(Failure::runtime)?);
        return Ok(());
    }
    let red = &model.reduction;
    println!("deck {} ({}, {} DOF)", r.deck, r.deck_hash, red.n_dof);
    println!(
        "Craig–Bampton: {} fixed-interface modes below {} Hz (airframe {}, gearbox {}), {} boundary DOFs, {} coupled modes{}",
        r.modes_used,
        red.cutoff_hz,
        red.n_fixed_interface_modes[0],
        red.n_fixed_interface_modes[1],
        red.n_boundary_dofs.iter().sum::<usize>(),
        r.coupled_modes,
        if cached { " (cached)" } else { "" }
    );
    println!(
        "N/rev {:.3} Hz (nominal {:.3} Hz), hub force {:.0} N, friction {:.0} N per inerter, inertance {:.1} kg",
        r.excitation_hz, r.blade_passage_hz, r.forcing_n, r.friction_n, r.inertance_kg
    );
    println!(
        "seat vibration index (m/s²):  baseline {:.4}  linear {:.4}  non-linear {:.4}",
        r.seat_accel_baseline_mps2, r.seat_accel_linear_mps2, r.seat_accel_nonlinear_mps2
    );
    println!("ratio to baseline:            linear {:.4}  non-linear {:.4}", r.ratio_linear, r.ratio_nonlinear);
    println!(
        "strut elongation ratio:       linear {:.3}  non-linear {:.3}",
        r.strut_elongation_ratio_linear, r.strut_elongation_ratio
    );
    println!(
        "friction solver {:?}: {} iterations, residual {:.2e}, {} inerters locked",
        r.solver, r.iterations, r.residual, r.locked_inerters
    );
    if let Some(h) = &r.harmonic_balance {
        println!(
            "harmonic balance ({} odd harmonics): first-harmonic ratio {:.4} ({:+.2} % from equivalent damping), all harmonics {:.4} m/s², stick fraction {:.3}",
            h.n_harmonics,
            h.ratio_h1,
            100.0 * h.difference_from_equivalent,
            h.seat_accel_all_harmonics_mps2,
            h.stick_fraction
        );
    }
    for s in &r.struts {
        println!(
            "strut {}: stroke {:.3e} / {:.3e} / {:.3e} m, inerter force {:.0} / {:.0} N{}",
            s.element,
            s.stroke_baseline_m,
            s.stroke_linear_m,
            s.stroke_nonlinear_m,
            s.inerter_force_linear_n,
            s.inerter_force_nonlinear_n,
            if s.locked { " (locked)" } else { "" }
        );
    }
    println!("solve {:.2} ms (reduction load {:.2} s)", 1e3 * solve_s, load_s);
    Ok(())
}

fn validate(spec: &AirframeSpec, json: bool) -> Result<(), Failure> {
    let deck = spec.deck_path(std::path::Path::new("")).map_err(failure)?;
    let build = spec.build_spec(&deck).map_err(failure)?;
    let design = spec.design();
    let frequencies: Vec<f64> = VALIDATION_GRID_FRACTIONS.iter().map(|f| f * design.blade_passage_hz()).collect();
    let v = crate::airframe::reduction_accuracy::validate(
        &deck,
        &build,
        spec.rotor.mass_kg,
        design.blade_passage_hz(),
        &frequencies,
    )
    .map_err(failure)?;
    if json {
        println!("{}", serde_json::to_string_pretty(&v).map_err(Failure::runtime)?);
        return Ok(());
    }
    println!(
        "{}: {} DOF, rotor {} kg, inertance {:.1} kg per strut; errors relative to the largest baseline response",
        deck.display(),
        v.n_dof,
        v.rotor_mass_kg,
        v.inertance_kg[0]
    );
    print!("{:<22}{:>7}", "method", "modes");
    for f in &v.frequencies_hz {
        print!("{:>9.2}", f);
    }
    println!("   (Hz)");
    for m in &v.methods {
        for (label, values) in
            [("seats", &m.seat_error_baseline), ("seats, inerters", &m.seat_error_inerter), ("struts", &m.strut_error)]
        {
            print!("{:<22}{:>7}", format!("{} {}", short(&m.method), label), m.modes_used);
            for e in values {
                print!("{:>8.2}%", 100.0 * e);
            }
            println!();
        }
    }
    Ok(())
}

/// Frequencies of `--validate`, as fractions of the nominal N/rev (between the example
/// deck's modes, since the comparison is undamped).
const VALIDATION_GRID_FRACTIONS: [f64; 6] = [0.35, 0.6, 0.7, 0.925, 1.0, 1.05];

fn short(method: &str) -> &str {
    match method {
        "craig_bampton" => "CB",
        "truncation" => "trunc",
        _ => "trunc+resid",
    }
}
