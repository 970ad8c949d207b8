//! Resolve: `crate::nastran::Deck` (cards as written) → [`Model`] (checked, indexed, basic frame).
//!
//! - Grids are indexed by ascending id; positions go from CP to basic, and each grid's
//!   displacement frame is the CD triad at its position (`crate::nastran::resolve`).
//! - Every reference (grid, property, material, coordinate system) is checked; a missing
//!   one is an [`Error`] naming the card, its id and its line.
//! - Units: the deck is taken to be in one consistent unit system (SI expected; the names
//!   say `_m`, `_pa`, `_kg`); `PARAM,WTMASS` multiplies every mass term (densities, NSM,
//!   CONM2), as in NASTRAN.
//! - Properties: PBARL sections via the reader's section formulas; CBEAM uses the average of
//!   the end-A and end-B PBEAM sections (exact for constant sections, a warning otherwise);
//!   shell corner thicknesses T1–T4 (TFLAG) are averaged.
//! - Constraints: the SPC set selected by the case control (`SPC = n`) plus GRID PS. SPC cards
//!   of unselected sets are ignored with a warning (as NASTRAN does); enforced values are
//!   irrelevant for modes.
//! - Each card's contribution comes from its own [`crate::fem::cards::FeCard`] impl (the FE
//!   side of the card registry); this driver prepares the grids and the selected sets, then
//!   resolves the cards kind by kind (elements, masses, rigid elements, set entries) in id
//!   (or deck) order, which fixes the element order of the assembly.
//! - Not modelled (errors): scalar points (SPOINT, component 0), RBE3 `UM`.
//!   Not modelled (warnings): PSHELL MID4, CBEAM warping points SA/SB.

use std::collections::{BTreeSet, HashMap};

use crate::nastran::{Deck, Entry};

use crate::fem::cards::{FeCard, Resolver, bits};
use crate::fem::error::{Error, Result};
use crate::fem::model::Model;
use crate::fem::params::Params;
use crate::numeric::vec3::{IDENTITY, Mat3, Vec3};

/// Builds the analysis model of a deck.
pub fn resolve(deck: &Deck, params: &Params) -> Result<Model> {
    let geometry = crate::nastran::resolve::resolve_geometry(deck).map_err(Error::Geometry)?;
    let at = |loc| deck.describe(loc);

    // Grids and scalar points (ascending id), basic positions and CD frames from the reader's
    // resolve step; a scalar point sits at the origin with the identity frame.
    let spoints = deck.scalar_points();
    let mut points: Vec<(u32, Option<&crate::nastran::resolve::GridGeometry>)> =
        geometry.grids.iter().map(|(&id, g)| (id, Some(g))).collect();
    if !spoints.is_empty() {
        points.extend(spoints.iter().map(|&id| (id, None)));
        points.sort_by_key(|p| p.0);
    }
    let grid_ids: Vec<u32> = points.iter().map(|p| p.0).collect();
    let positions: Vec<Vec3> = points.iter().map(|p| p.1.map_or([0.0; 3], |g| g.position)).collect();
    let frames: Vec<Mat3> = points.iter().map(|p| p.1.map_or(IDENTITY, |g| g.displacement_frame)).collect();
    let is_scalar_point: Vec<bool> = points.iter().map(|p| p.1.is_none()).collect();
    drop(points);
    let index: HashMap<u32, usize> = grid_ids.iter().enumerate().map(|(i, &id)| (id, i)).collect();

    let mass_formulation = params.mass_formulation(int_param(deck, "COUPMASS"));
    let k6rot = params.k6rot.or_else(|| real_param(deck, "K6ROT")).unwrap_or(100.0);
    if !(k6rot >= 0.0 && k6rot.is_finite()) {
        return Err(Error::Param { name: "K6ROT", problem: format!("must be finite and >= 0, got {k6rot}") });
    }
    let wtmass = deck.wtmass();
    if !(wtmass > 0.0 && wtmass.is_finite()) {
        return Err(Error::Param { name: "WTMASS", problem: format!("must be finite and > 0, got {wtmass}") });
    }

    let mut warnings = Vec::new();
    let spc_sets = selected_sets(deck, false, &mut warnings);
    let mpc_sets = selected_sets(deck, true, &mut warnings);
    let mut cx = Resolver {
        deck,
        geometry,
        grid_ids,
        positions,
        frames,
        index,
        spc_sets,
        mpc_sets,
        is_scalar_point,
        scalar_masses: Vec::new(),
        equations: Vec::new(),
        elements: Vec::with_capacity(deck.elements.len() + deck.masses.len()),
        springs: Vec::new(),
        rigids: Vec::with_capacity(deck.rigids.len()),
        spc_dofs: Vec::new(),
        warnings,
    };
    // GRID PS; the unused slots 1–5 of scalar points.
    for i in 0..cx.grid_ids.len() {
        if cx.is_scalar_point[i] {
            cx.fix(i, 0b11_1110);
        } else if let Some(gr) = deck.grids.get(&cx.grid_ids[i]) {
            cx.fix(i, bits(gr.ps));
        }
    }
    for el in deck.elements.values() {
        el.resolve(&mut cx)?;
    }
    for m in deck.masses.values() {
        m.resolve(&mut cx)?;
    }
    for r in deck.rigids.values() {
        r.resolve(&mut cx)?;
    }
    for e in &deck.entries {
        e.resolve(&mut cx)?;
    }
    let Resolver {
        grid_ids,
        positions,
        frames,
        elements,
        springs,
        rigids,
        mut spc_dofs,
        mut warnings,
        is_scalar_point,
        scalar_masses,
        equations,
        ..
    } = cx;
    spc_dofs.sort_unstable();
    spc_dofs.dedup();

    for (name, u) in &deck.unsupported {
        if u.structural {
            warnings.push(format!("{} unsupported {name} card(s) ignored (first at {})", u.count, at(u.first)));
        }
    }

    let reference_point_m = match int_param(deck, "GRDPNT") {
        Some(g) if g > 0 => {
            let i = u32::try_from(g).ok().and_then(|g| grid_ids.binary_search(&g).ok()).ok_or_else(|| {
                Error::MissingGrid {
                    card: "PARAM",
                    id: 0,
                    at: deck.params.get("GRDPNT").map_or(String::new(), |p| at(p.loc)),
                    grid: g.clamp(0, u32::MAX as i64) as u32,
                }
            })?;
            positions[i]
        }
        _ => [0.0; 3],
    };
    Ok(Model {
        reference_point_m,
        files: deck.files.clone(),
        grid_ids,
        positions_m: positions,
        displacement_frames: frames,
        elements,
        springs,
        scalar_masses,
        equations,
        is_scalar_point,
        rigids,
        spc_dofs,
        mass_formulation,
        wtmass,
        k6rot,
        autospc: params.autospc.unwrap_or_else(|| deck.autospc()),
        autospc_ratio: params.autospc_ratio,
        warnings,
    })
}

/// The SPC (or MPC) set ids the case control selects, with SPCADD (MPCADD) unions expanded;
/// warnings when the selection names no card (NASTRAN runs such a deck without those
/// constraints), or when SPC cards are present but no set is selected.
fn selected_sets(deck: &Deck, mpc: bool, warnings: &mut Vec<String>) -> BTreeSet<u32> {
    let (what, selected) = if mpc { ("MPC", deck.case_control.mpc()) } else { ("SPC", deck.case_control.spc()) };
    let defines = |e: &Entry, sid: u32| match e {
        Entry::Spc(s) => !mpc && s.sid == sid,
        Entry::Spc1(s) => !mpc && s.sid == sid,
        Entry::Mpc(m) => mpc && m.sid == sid,
        Entry::SetAdd(a) => a.mpc == mpc && a.sid == sid,
        _ => false,
    };
    let Some(sid) = selected else {
        if !mpc && deck.entries.iter().any(|e| matches!(e, Entry::Spc(_) | Entry::Spc1(_))) {
            warnings.push(
                "SPC/SPC1 cards present but no SPC set selected in the case control: ignored (as NASTRAN)".into(),
            );
        }
        if mpc && deck.entries.iter().any(|e| matches!(e, Entry::Mpc(_))) {
            warnings.push("MPC cards present but no MPC set selected in the case control: ignored (as NASTRAN)".into());
        }
        return BTreeSet::new();
    };
    let mut sets = BTreeSet::new();
    let mut todo = vec![sid];
    while let Some(s) = todo.pop() {
        if !sets.insert(s) {
            continue;
        }
        for e in &deck.entries {
            if let Entry::SetAdd(a) = e
                && a.mpc == mpc
                && a.sid == s
            {
                todo.extend(a.sets.iter().copied());
            }
        }
    }
    for &s in &sets {
        if !deck.entries.iter().any(|e| defines(e, s)) {
            warnings.push(format!("case control {what} = {sid} selects set {s}, which has no {what} card"));
        }
    }
    sets
}

fn int_param(deck: &Deck, name: &str) -> Option<i64> {
    match deck.params.get(name)?.values.first()? {
        crate::nastran::cards::ParamValue::Int(i) => Some(*i),
        crate::nastran::cards::ParamValue::Real(r) => Some(*r as i64),
        crate::nastran::cards::ParamValue::Text(_) => None,
    }
}

fn real_param(deck: &Deck, name: &str) -> Option<f64> {
    match deck.params.get(name)?.values.first()? {
        crate::nastran::cards::ParamValue::Int(i) => Some(*i as f64),
        crate::nastran::cards::ParamValue::Real(r) => Some(*r),
        crate::nastran::cards::ParamValue::Text(_) => None,
    }
}
