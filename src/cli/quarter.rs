//! `nrev quarter`: one operating point of the quarter-helicopter model.

use super::Failure;
use crate::physics::Error;
use crate::physics::quarter::{
    DEFAULT_FORCING_N, DEFAULT_FRICTION_N, QuarterCase, QuarterModel, QuarterOperatingPoint,
};
use crate::physics::response::{QuarterResponse, Solver, evaluate};
use clap::{Args, ValueEnum};

/// Arguments of `nrev quarter`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct QuarterArgs {
    /// Hub force amplitude f_g (N); a quarter acts on the model.
    #[arg(long, default_value_t = DEFAULT_FORCING_N)]
    forcing_n: f64,
    /// Coulomb friction of the inerter f_f (N).
    #[arg(long, default_value_t = DEFAULT_FRICTION_N)]
    friction_n: f64,
    /// Excitation frequency (Hz) [default: 20, the N/rev of Table 1].
    #[arg(long, conflicts_with = "rotor_speed_deviation_pct")]
    excitation_hz: Option<f64>,
    /// Rotor speed deviation (%): excitation = 20 Hz × (1 + D/100).
    #[arg(long)]
    rotor_speed_deviation_pct: Option<f64>,
    /// Inertance b (kg) [default: tuned to N/rev, k/ω² = 6332.6 kg].
    #[arg(long)]
    inertance_kg: Option<f64>,
    /// Friction solver.
    #[arg(long, value_enum, default_value_t = SolverArg::Exact)]
    solver: SolverArg,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum SolverArg {
    Exact,
    Equivalent,
}

impl From<SolverArg> for Solver {
    fn from(arg: SolverArg) -> Self {
        match arg {
            SolverArg::Exact => Solver::Exact,
            SolverArg::Equivalent => Solver::Equivalent,
        }
    }
}

/// Run `nrev quarter`.
pub fn run(args: &QuarterArgs) -> Result<(), Failure> {
    let model = QuarterModel::default();
    let excitation_hz = match (args.excitation_hz, args.rotor_speed_deviation_pct) {
        (Some(hz), _) => hz,
        (None, Some(pct)) => model.excitation_hz_at_deviation(pct),
        (None, None) => model.blade_passage_hz,
    };
    let inertance_kg = match args.inertance_kg {
        Some(b) => b,
        None => model.tuned_inertance_kg().map_err(Failure::input)?,
    };
    let point =
        QuarterOperatingPoint { forcing_n: args.forcing_n, friction_n: args.friction_n, excitation_hz, inertance_kg };
    let case = QuarterCase::new(model, point).map_err(Failure::input)?;
    let response = evaluate(&case, args.solver.into()).map_err(|e| match e {
        Error::InvalidParameter { .. } | Error::AtPole { .. } => Failure::input(e),
        _ => Failure::runtime(e),
    })?;
    if args.json {
        let text = serde_json::to_string_pretty(&response).map_err(Failure::runtime)?;
        println!("{text}");
    } else {
        print!("{}", table(&response));
    }
    Ok(())
}

fn table(r: &QuarterResponse) -> String {
    let rows: [(&str, String); 14] = [
        ("solver", r.solver.name().to_string()),
        ("hub force f_g", format!("{:.1} N", r.forcing_n)),
        ("friction f_f", format!("{:.1} N", r.friction_n)),
        ("excitation", format!("{:.4} Hz", r.excitation_hz)),
        ("inertance b", format!("{:.1} kg", r.inertance_kg)),
        ("coupled pole", format!("{:.4} Hz", r.pole_hz)),
        ("baseline airframe accel", format!("{:.6} m/s²", r.baseline_accel_mps2)),
        (
            "linear inerter accel",
            format!("{:.6} m/s²  ({:.2}% of baseline)", r.linear_accel_mps2, 100.0 * r.linear_ratio),
        ),
        (
            "with friction, 1st harmonic",
            format!("{:.6} m/s²  ({:.2}% of baseline)", r.accel_h1_mps2, 100.0 * r.ratio_h1),
        ),
        ("with friction, peak", format!("{:.6} m/s²  ({:.2}% of baseline)", r.accel_peak_mps2, 100.0 * r.ratio_peak)),
        (
            "strut elongation / bare strut",
            format!("{:.3} (frictionless {:.3})", r.strut_elongation_ratio, r.strut_elongation_ratio_linear),
        ),
        ("stick fraction", format!("{:.4}", r.stick_fraction)),
        ("iterations", r.iterations.to_string()),
        ("residual", format!("{:.2e}", r.residual)),
    ];
    let width = rows.iter().map(|(k, _)| k.chars().count()).max().unwrap_or(0);
    rows.iter().map(|(k, v)| format!("{k:<width$}  {v}\n")).collect()
}
