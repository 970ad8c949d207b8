//! `nrev fem ...`: modes of a NASTRAN deck, and the example airframe deck.

use super::Failure;
use super::table;
use crate::fem::eigen::ModeRequest;
use crate::fem::modal_file::{Source, cache_path, cached_modes, from_punch, to_punch};
use crate::fem::{Coverage, MassChoice, ModalResult, Params, Support, assemble, coverage, mode_request, resolve};
use crate::report::cell::cell;
use clap::{Args, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::time::Instant;

/// `nrev fem ...`
#[derive(Debug, Subcommand)]
pub enum FemCommand {
    /// Natural frequencies and modal effective masses of a deck (shift-invert Lanczos).
    Modes(ModesArgs),
    /// Which cards of a deck nrev models, accepts without effect, or cannot model.
    Check(CheckArgs),
    /// Write the analysis-set K and M (after constraints) as Matrix Market files, for other
    /// eigen solvers (benches/peer/eigsh_scipy.py).
    Matrices(MatricesArgs),
    /// Write the example medium-helicopter airframe deck.
    ExampleAirframe(ExampleArgs),
}

/// Mass matrix choice on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum Mass {
    /// As the deck says (PARAM,COUPMASS), lumped by default.
    Deck,
    /// Lumped.
    Lumped,
    /// Consistent.
    Consistent,
}

/// Arguments of `nrev fem modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// NASTRAN bulk-data deck.
    deck: PathBuf,
    /// A bulk-data file read after the deck, as if INCLUDEd at its end: the updated-model
    /// include `nrev correlate` writes (its cards replace same-id cards), added CONM2 … .
    /// Repeatable.
    #[arg(long, value_name = "FILE")]
    include: Vec<PathBuf>,
    /// Every mode up to this frequency (Hz) [default: the deck's METHOD/EIGRL, else 50].
    #[arg(long)]
    max_hz: Option<f64>,
    /// Print the modes as JSON.
    #[arg(long)]
    json: bool,
    /// Mass matrix.
    #[arg(long, value_enum, default_value_t = Mass::Deck)]
    mass: Mass,
    /// Write the modes as a NASTRAN punch file.
    #[arg(long, value_name = "OUT.pch")]
    punch: Option<PathBuf>,
    /// Read the modes from a NASTRAN SOL 103 punch file instead of solving.
    #[arg(long, value_name = "IN.pch", conflicts_with = "max_hz")]
    from_punch: Option<PathBuf>,
    /// Folder of the modes cache (files keyed by the deck's content hash).
    #[arg(long, default_value = ".nrev-cache")]
    cache_dir: PathBuf,
    /// Solve even if cached modes exist (and do not write the cache).
    #[arg(long)]
    no_cache: bool,
    /// Largest model (DOFs) solved densely when Lanczos falls short of the Sturm count or
    /// every shift is singular (a mechanism); 0: Lanczos only.
    #[arg(long, default_value_t = crate::fem::eigen::EigenParams::default().dense_max_dof)]
    dense_max_dof: usize,
    /// Threads of the factorisations and block solves (0: all cores; 1: one thread, the
    /// faster choice on a machine whose cores are busy, see the README's Performance).
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

/// Arguments of `nrev fem matrices`.
#[derive(Debug, Args)]
pub struct MatricesArgs {
    /// NASTRAN bulk-data deck.
    deck: PathBuf,
    /// Output folder: K.mtx, M.mtx, dofs.csv.
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Mass matrix.
    #[arg(long, value_enum, default_value_t = Mass::Deck)]
    mass: Mass,
}

/// Arguments of `nrev fem check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// NASTRAN bulk-data deck.
    deck: PathBuf,
    /// A bulk-data file read after the deck, as if INCLUDEd at its end: the updated-model
    /// include `nrev correlate` writes (its cards replace same-id cards), added CONM2 … .
    /// Repeatable.
    #[arg(long, value_name = "FILE")]
    include: Vec<PathBuf>,
    /// Print the coverage as JSON.
    #[arg(long)]
    json: bool,
}

/// Arguments of `nrev fem example-airframe`.
#[derive(Debug, Args)]
pub struct ExampleArgs {
    /// Output deck.
    out: PathBuf,
    /// Target number of grid points (the mesh density scales to it).
    #[arg(long, default_value_t = crate::example_airframe::DEFAULT_N_NODES as u32, value_parser = clap::value_parser!(u32).range(500..=2_000_000))]
    nodes: u32,
}

/// Run `nrev fem ...`.
pub fn run(command: &FemCommand) -> Result<(), Failure> {
    match command {
        FemCommand::Modes(args) => modes(args),
        FemCommand::Check(args) => check(args),
        FemCommand::Matrices(args) => matrices(args),
        FemCommand::ExampleAirframe(args) => example(args),
    }
}

fn example(args: &ExampleArgs) -> Result<(), Failure> {
    let file =
        std::fs::File::create(&args.out).map_err(|e| Failure::input(anyhow::anyhow!("{}: {e}", args.out.display())))?;
    let mut writer = std::io::BufWriter::new(file);
    let summary = crate::example_airframe::write_example_airframe(args.nodes as usize, &mut writer)
        .map_err(|e| Failure::runtime(anyhow::anyhow!("{}: {e}", args.out.display())))?;
    std::io::Write::flush(&mut writer).map_err(|e| Failure::runtime(anyhow::anyhow!("{}: {e}", args.out.display())))?;
    println!(
        "{}: {} grids, {} CQUAD4, {} CTRIA3, {} CBAR, {} CROD, {} CONM2, total mass {:.1} kg",
        args.out.display(),
        summary.n_nodes,
        summary.elements.cquad4,
        summary.elements.ctria3,
        summary.elements.cbar,
        summary.elements.crod,
        summary.elements.conm2,
        summary.total_mass_kg
    );
    println!(
        "hub grid {}, pilot seat grid {}, co-pilot seat grid {}, strut elements {:?}",
        summary.hub_grid_id,
        summary.pilot_seat_grid_id,
        summary.copilot_seat_grid_id,
        summary.struts.iter().map(|s| s.element_id).collect::<Vec<_>>()
    );
    Ok(())
}

/// The JSON form of a coverage report: three groups of `{card, count, first, why}`.
fn coverage_json(c: &Coverage) -> serde_json::Value {
    let group = |class: u8| -> Vec<serde_json::Value> {
        c.group(class)
            .map(|e| {
                let why = match e.support {
                    Support::Modelled => None,
                    Support::Approximated(w) | Support::NoEffect(w) | Support::NotSupported(w) => Some(w),
                };
                serde_json::json!({"card": e.card, "count": e.count, "first": e.first, "why": why})
            })
            .collect()
    };
    serde_json::json!({
        "complete": c.complete(),
        "modelled": group(0),
        "accepted_without_effect": group(1),
        "not_supported": group(2),
    })
}

/// The error for a deck with cards nrev cannot model (file, line and card of each).
fn incomplete(c: &Coverage) -> Failure {
    let lines: Vec<String> = c
        .group(2)
        .map(|e| {
            let why = match e.support {
                Support::NotSupported(w) => w,
                _ => "",
            };
            format!("  {}: {}: not supported ({} in the deck): {why}", e.first, e.card, e.count)
        })
        .collect();
    Failure::input(anyhow::anyhow!(
        "{} card type(s) the FE model cannot represent; the modes would be wrong without them:\n{}",
        lines.len(),
        lines.join("\n")
    ))
}

fn check(args: &CheckArgs) -> Result<(), Failure> {
    let deck = crate::nastran::read_deck_with(&args.deck, &args.include)
        .map_err(|e| Failure::input(anyhow::anyhow!("{e}")))?;
    let c = coverage(&deck);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&coverage_json(&c)).map_err(Failure::runtime)?);
    } else {
        for line in c.lines() {
            println!("{line}");
        }
    }
    if c.complete() { Ok(()) } else { Err(incomplete(&c)) }
}

impl Mass {
    fn params(self) -> Params {
        match self {
            Mass::Deck => Params::default(),
            Mass::Lumped => Params::default().with_mass(MassChoice::Lumped),
            Mass::Consistent => Params::default().with_mass(MassChoice::Consistent),
        }
    }
}

fn matrices(args: &MatricesArgs) -> Result<(), Failure> {
    let deck = crate::nastran::read_deck(&args.deck).map_err(|e| Failure::input(anyhow::anyhow!("{e}")))?;
    let cover = coverage(&deck);
    if !cover.complete() {
        return Err(incomplete(&cover));
    }
    let model = resolve(&deck, &args.mass.params()).map_err(|e| Failure::input(anyhow::anyhow!("{e}")))?;
    let system = assemble(&model).map_err(|e| Failure::input(anyhow::anyhow!("{e}")))?;
    crate::fem::matrix_market::write_system(&args.out, &model, &system, &args.deck.display().to_string())
        .map_err(|e| Failure::runtime(anyhow::anyhow!("{}: {e}", args.out.display())))?;
    println!(
        "{}: K.mtx (nnz {}), M.mtx (nnz {}), dofs.csv: {} analysis DOFs",
        args.out.display(),
        system.stiffness.compute_nnz(),
        system.mass.compute_nnz(),
        system.dofs.n_reduced()
    );
    Ok(())
}

fn modes(args: &ModesArgs) -> Result<(), Failure> {
    let clock = Instant::now();
    let deck = crate::nastran::read_deck_with(&args.deck, &args.include)
        .map_err(|e| Failure::input(anyhow::anyhow!("{e}")))?;
    let cover = coverage(&deck);
    if !cover.complete() {
        return Err(incomplete(&cover));
    }
    if !args.json {
        for line in cover.lines() {
            eprintln!("cards: {line}");
        }
    }
    let read_s = clock.elapsed().as_secs_f64();
    let model = resolve(&deck, &args.mass.params()).map_err(|e| Failure::input(anyhow::anyhow!("{e}")))?;
    // Reader and resolve notes (ignored fields, sets selecting nothing …): stderr, and in the JSON.
    let notes: Vec<String> = deck
        .warnings
        .iter()
        .map(|w| format!("{}: {}: {}", deck.describe(w.loc), w.card, w.message))
        .chain(model.warnings.iter().cloned())
        .collect();
    if !args.json {
        notes.iter().for_each(|n| eprintln!("warning: {n}"));
    }
    let system = assemble(&model).map_err(|e| Failure::input(anyhow::anyhow!("{e}")))?;
    let request = match args.max_hz {
        Some(f) if f.is_finite() && f > 0.0 => ModeRequest { f_max_hz: Some(f), ..ModeRequest::default() },
        Some(f) => return Err(Failure::input(anyhow::anyhow!("--max-hz {f}: must be a positive frequency"))),
        None => mode_request(&deck, 50.0).map_err(|e| Failure::input(anyhow::anyhow!("{e}")))?,
    };
    // "Every mode" (EIGR transformation methods) is capped at the number of DOFs.
    let request = ModeRequest { n_modes: request.n_modes.map(|n| n.min(system.dofs.n_reduced())), ..request };
    let eigen = crate::fem::eigen::EigenParams::default()
        .with_n_threads(args.threads)
        .with_dense_max_dof(args.dense_max_dof)
        .map_err(|e| Failure::input(anyhow::anyhow!("--dense-max-dof: {e}")))?;
    let (result, source) = if let Some(pch) = &args.from_punch {
        let text =
            std::fs::read_to_string(pch).map_err(|e| Failure::input(anyhow::anyhow!("{}: {e}", pch.display())))?;
        (
            from_punch(&model, &system, &text, &pch.display().to_string())
                .map_err(|e| Failure::input(anyhow::anyhow!("{e}")))?,
            None,
        )
    } else if args.no_cache {
        let r = crate::fem::modes_of(&model, &system, &request, &eigen, model.reference_point_m)
            .map_err(|e| Failure::runtime(anyhow::anyhow!("{e}")))?;
        (r, Some(Source::Solved))
    } else {
        let file = cache_path(&args.cache_dir, deck.content_hash, &model, &request);
        let (r, source) = cached_modes(&model, &system, &request, &eigen, &file)
            .map_err(|e| Failure::runtime(anyhow::anyhow!("{e}")))?;
        (r, Some(source))
    };
    if !args.json {
        result.solver_notes.iter().for_each(|n| eprintln!("note: {n}"));
    }
    if let Some(out) = &args.punch {
        let text = to_punch(&result, &format!("nrev modes of {}", args.deck.display()))
            .map_err(|e| Failure::runtime(anyhow::anyhow!("{e}")))?;
        std::fs::write(out, text).map_err(|e| Failure::runtime(anyhow::anyhow!("{}: {e}", out.display())))?;
    }
    let seconds = clock.elapsed().as_secs_f64();
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&json(&result, &deck, (&cover, &notes), source.as_ref(), read_s, seconds))
                .map_err(Failure::runtime)?
        );
    } else {
        print_table(&result, source.as_ref(), seconds);
    }
    incomplete_solve(&result)
}

/// The failure of a solve the Sturm count says is incomplete (any termination but
/// `Converged`); cached and imported modes carry no diagnostics (only complete solves are
/// cached).
fn incomplete_solve(result: &ModalResult) -> Result<(), Failure> {
    match result.diagnostics.as_ref().map(|d| d.termination) {
        None | Some(crate::fem::eigen::Termination::Converged) => Ok(()),
        Some(crate::fem::eigen::Termination::SturmMismatch { expected, found }) => {
            Err(Failure::runtime(anyhow::anyhow!(
                "Sturm check: {expected} modes lie in the band, {found} were found; the mode set is incomplete (not cached)"
            )))
        }
    }
}

const DIRECTIONS: [&str; 6] = ["T1", "T2", "T3", "R1", "R2", "R3"];

fn json(
    r: &ModalResult,
    deck: &crate::nastran::Deck,
    (cover, notes): (&Coverage, &[String]),
    source: Option<&Source>,
    read_s: f64,
    seconds: f64,
) -> serde_json::Value {
    let modes: Vec<serde_json::Value> = (0..r.frequencies_hz.len())
        .map(|j| {
            serde_json::json!({
                "mode": j + 1,
                "frequency_hz": r.frequencies_hz[j],
                "effective_mass": DIRECTIONS.iter().enumerate().map(|(k, d)| (d.to_string(), serde_json::json!(r.effective_mass.effective_mass[j][k]))).collect::<serde_json::Map<_, _>>(),
                "effective_mass_fraction": DIRECTIONS.iter().enumerate().map(|(k, d)| (d.to_string(), serde_json::json!(r.effective_mass.fraction[j][k]))).collect::<serde_json::Map<_, _>>(),
            })
        })
        .collect();
    let diagnostics = match (&r.diagnostics, source) {
        (Some(d), _) => Some(serde_json::json!({
            "sturm_count_below_max": d.sturm_count_below_max,
            "max_relative_residual": d.max_relative_residual,
            "n_factorisations": d.n_factorisations,
            "factor_nnz": d.factor_nnz,
            "termination": format!("{:?}", d.termination),
            "method": match &d.method {
                crate::fem::eigen::Method::Lanczos => "lanczos".to_string(),
                crate::fem::eigen::Method::LanczosRetry { .. } => "lanczos_retry".to_string(),
                crate::fem::eigen::Method::Dense { .. } => "dense".to_string(),
            },
            "notes": r.solver_notes,
            "eigen_seconds": d.total_time_s,
            "numeric_factorisation_seconds": d.numeric_factorisation_time_s,
            "n_massless_condensed": d.n_massless_condensed,
            "mechanisms": d.mechanisms.len(),
        })),
        // Only complete solves are cached: the entry records its Sturm count.
        (None, Some(Source::Cache(record))) => Some(serde_json::json!({
            "sturm_count_below_max": record.sturm_count_below_max,
            "termination": "Converged",
            "notes": r.solver_notes,
        })),
        (None, _) => None,
    };
    serde_json::json!({
        "frequencies_hz": r.frequencies_hz,
        "dof_count": r.n_dof,
        "n_grids": r.grid_ids.len(),
        "total_mass_kg": r.effective_mass.total[0],
        "autospc_dofs": r.autospc.len(),
        "modes": modes,
        "source": source_label(source),
        "deck_hash": format!("{:016x}", deck.content_hash),
        "read_seconds": read_s,
        "seconds": seconds,
        "diagnostics": diagnostics,
        "coverage": coverage_json(cover),
        "warnings": notes,
    })
}

/// `solved`, `cache` or `punch`.
fn source_label(source: Option<&Source>) -> &'static str {
    match source {
        Some(Source::Solved) => "solved",
        Some(Source::Cache(_)) => "cache",
        None => "punch",
    }
}

fn print_table(r: &ModalResult, source: Option<&Source>, seconds: f64) {
    let source = source_label(source);
    let mut rows =
        vec![["mode", "frequency (Hz)", "T1 %", "T2 %", "T3 %", "R1 %", "R2 %", "R3 %"].map(String::from).to_vec()];
    for j in 0..r.frequencies_hz.len() {
        let mut row = vec![(j + 1).to_string(), cell(r.frequencies_hz[j])];
        row.extend((0..6).map(|k| format!("{:.1}", 100.0 * r.effective_mass.fraction[j][k])));
        rows.push(row);
    }
    print!("{}", table::render(&rows));
    println!(
        "{} modes, {} DOF ({} removed by AUTOSPC), total mass {:.2} kg; modes {source} in {seconds:.1} s",
        r.frequencies_hz.len(),
        r.n_dof,
        r.autospc.len(),
        r.effective_mass.total[0]
    );
}
