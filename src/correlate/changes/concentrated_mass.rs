//! A concentrated mass the deck left out (equipment, ballast, instrumentation, the shaker's
//! moving mass) at one grid: $M \to M + m\,\Delta M_g$, $\Delta M_g$ the three translations of
//! grid $g$ (WTMASS applied). The grids are screened by the one-parameter fit of the paired
//! eigenvalue errors by $-|\phi_r(g)|^2$ (a positive mass only); the best few become
//! candidates, with grids spread over the neighbourhood of the best one (the screen is
//! first-order, the fit is not: [`local_picks`]). Parameter `mass_kg` (the deck's mass
//! unit), fitted as $m/m_{ref}$ with $m_{ref}$ = 1 % of the total mass. Written as a CONM2.

use super::edit::Update;
use super::{Basis, Candidate, Change, Context, Law, one_parameter_fit, pair_errors};

/// Concentrated mass at a grid.
pub struct ConcentratedMass;

/// Grids kept after screening.
const N_SCREENED: usize = 8;
/// Grids added around the best screened one, spread over the neighbourhood.
const N_LOCAL: usize = 40;
/// Radius of that neighbourhood as a share of the model's bounding-box diagonal.
const LOCAL_RADIUS_SHARE: f64 = 0.05;
/// Reference mass as a share of the total.
const REFERENCE_SHARE: f64 = 0.01;

impl Change for ConcentratedMass {
    fn name(&self) -> &'static str {
        "concentrated_mass"
    }

    fn candidates(&self, ctx: &Context) -> Vec<Candidate> {
        let errors = pair_errors(ctx);
        let shapes = &ctx.modes.shapes;
        let mut scored: Vec<(f64, usize)> = (0..ctx.model.grid_ids.len())
            .filter(|&g| !ctx.model.is_scalar_point[g])
            .filter_map(|g| {
                let sens: Vec<f64> = ctx
                    .pairs
                    .iter()
                    .map(|p| -(0..3).map(|c| shapes[(6 * g + c, p.fe)].powi(2)).sum::<f64>() * ctx.model.wtmass)
                    .collect();
                let (delta, explained) = one_parameter_fit(&errors, &sens);
                (delta > 0.0 && explained > 0.0).then_some((explained, g))
            })
            .collect();
        scored.sort_by(|a, b| b.0.total_cmp(&a.0));
        let reference = REFERENCE_SHARE * ctx.total_mass_kg / ctx.model.wtmass;
        local_picks(ctx, &scored)
            .into_iter()
            .map(|g| Candidate {
                change: &ConcentratedMass,
                place: format!("grid {}", ctx.model.grid_ids[g]),
                ids: vec![ctx.model.grid_ids[g]],
                mass_ids: Vec::new(),
                basis: Basis::PointMass { grid: g },
                law: Law::Linear,
                bounds: [0.0, 20.0],
                prior_sd: 5.0,
                reference,
            })
            .collect()
    }

    fn params(&self, c: &Candidate, u: f64) -> Vec<(&'static str, f64)> {
        vec![("mass_kg", u * c.reference)]
    }

    fn apply(&self, c: &Candidate, u: f64, update: &mut Update) -> Result<(), String> {
        update.add_mass(c.ids[0], u * c.reference);
        update.notes.push(format!("concentrated_mass: {:.4} at {}", u * c.reference, c.place));
        Ok(())
    }
}

/// The screened grids: the [`N_SCREENED`] best of `scored` (explained share, grid; best
/// first), then up to [`N_LOCAL`] more of it within [`LOCAL_RADIUS_SHARE`] of the model's size
/// of the best one, each the farthest from those already picked. The first-order screen
/// ($-|\phi_r(g)|^2$) ignores the local deformation under the mass, which the static
/// correction vectors of the fit carry: on the 2 000-grid example deck 60 kg on the boom's
/// top grid at x = 10.21 m ranks 125th of the grids, behind a whole ring 0.27 m forward (the
/// updated frequencies of the deck's modes 18–20 owe almost half their shift to that
/// deformation), so the grids near the best one are left to the fit to tell apart.
fn local_picks(ctx: &Context, scored: &[(f64, usize)]) -> Vec<usize> {
    let mut picks: Vec<usize> = scored.iter().take(N_SCREENED).map(|&(_, g)| g).collect();
    let Some(&best) = picks.first() else { return picks };
    let at = |g: usize| ctx.model.positions_m[g];
    let distance = |a: usize, b: usize| (0..3).map(|i| (at(a)[i] - at(b)[i]).powi(2)).sum::<f64>().sqrt();
    let structural = || (0..ctx.model.grid_ids.len()).filter(|&g| !ctx.model.is_scalar_point[g]);
    let (lo, hi) = structural().fold(([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]), |(lo, hi), g| {
        (std::array::from_fn(|i| lo[i].min(at(g)[i])), std::array::from_fn(|i| hi[i].max(at(g)[i])))
    });
    let radius = LOCAL_RADIUS_SHARE * (0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>().sqrt();
    let mut pool: Vec<usize> =
        scored.iter().map(|&(_, g)| g).filter(|&g| !picks.contains(&g) && distance(g, best) <= radius).collect();
    let mut nearest: Vec<f64> =
        pool.iter().map(|&g| picks.iter().map(|&p| distance(g, p)).fold(f64::INFINITY, f64::min)).collect();
    for _ in 0..N_LOCAL {
        let Some(k) = (0..pool.len()).max_by(|&a, &b| nearest[a].total_cmp(&nearest[b])) else { break };
        let g = pool.swap_remove(k);
        nearest.swap_remove(k);
        for (d, &q) in nearest.iter_mut().zip(&pool) {
            *d = d.min(distance(q, g));
        }
        picks.push(g);
    }
    picks
}
