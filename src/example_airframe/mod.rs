//! Example airframe generator: a medium-helicopter-like NASTRAN deck for `nrev fem
//! example-airframe OUT.bdf [--nodes N]`.
//!
//! The deck is a free–free SOL 103 model in SI units (m, kg, s, N, Pa) with EIGRL V2 = 50 Hz:
//! - a light-alloy semi-monocoque fuselage (aluminium MAT1, $E = 71$ GPa, $\nu = 0.33$,
//!   $\rho = 2800$ kg/m³): CQUAD4 skin over a superellipse cabin 2.0 m wide and 1.8 m high,
//!   6.5 m long with nose and aft taper, and a tapering tail boom to $x = 12$ m
//!   (shape: `geometry`); CBAR frames, stringers, boom longerons and floor beams; a sandwich
//!   CQUAD4 floor;
//! - a main gearbox (800 kg CONM2 with inertia) on four steel CROD struts, each of axial
//!   stiffness $EA/L = 2.5 \times 10^7$ N/m, plus base springs (CELAS2, fore-aft and lateral
//!   at two feet, hence also yaw), and a steel CBAR mast to the hub centre;
//! - pilot and co-pilot seats (100 kg CONM2 each on an RBE2 to the floor) and
//!   non-structural masses (CONM2) for avionics, fuel, engines, payload, landing gear,
//!   tail rotor and systems; about 5,500 kg in total (exact value in [`Summary`]).
//!
//! Ids that the Craig–Bampton coupling needs are fixed for every mesh density: hub grid 1,
//! gearbox grid 3, strut CRODs 11–14 whose gearbox terminals are grids 11–14, pilot seat 21,
//! co-pilot seat 22. The airframe terminals of the struts depend on the mesh and are
//! returned in [`Summary::struts`] and written in the deck header.
//!
//! The mesh density follows the target node count (`sizing`); the output is a pure function
//! of it, so the same target gives a byte-identical deck.
//!
//! Assumptions: no rotor mass at the hub (the rotor is coupled as a separate impedance);
//! bars have no offsets (frames and stringers share the skin grids) and no shear
//! flexibility; the struts are pinned (CROD: axial and torsion only).

mod deck;
mod geometry;
mod model;
mod properties;
mod rounding;
mod sizing;
mod summary;

pub use summary::{ElementCounts, MeshDensity, Strut, Summary};

/// Default target node count of `nrev fem example-airframe` (about 180k DOF).
pub const DEFAULT_N_NODES: usize = 30_000;

/// Write the example airframe deck for about `n_nodes_target` grids to `out` and return what
/// it contains. Targets below the coarsest mesh (about 1,000 grids) give the coarsest mesh.
///
/// # Errors
/// Only the errors of `out`.
///
/// # Example
/// ```
/// let mut deck = Vec::new();
/// let summary = nrev::example_airframe::write_example_airframe(2_000, &mut deck)?;
/// assert!((summary.n_nodes as f64 - 2_000.0).abs() < 200.0);
/// assert_eq!(summary.struts[0].element_id, 11);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_example_airframe(n_nodes_target: usize, out: &mut impl std::io::Write) -> std::io::Result<Summary> {
    let airframe = model::Airframe::build(n_nodes_target);
    let summary = Summary::of(&airframe);
    out.write_all(deck::deck_text(&airframe, &summary).as_bytes())?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::vec3::{cross, norm, sub};

    fn deck(n: usize) -> (String, Summary) {
        let mut buf = Vec::new();
        let s = write_example_airframe(n, &mut buf).expect("writing to a Vec cannot fail");
        (String::from_utf8(buf).expect("the deck is ASCII"), s)
    }

    /// The small-field text loses nothing: read back, it is the deck that was built
    /// (compared as free-field text, which writes every real exactly).
    #[test]
    fn written_deck_reads_back_to_the_built_deck() {
        use crate::nastran::{Format, write_deck};
        let airframe = model::Airframe::build(2_000);
        let summary = Summary::of(&airframe);
        let built = deck::deck(&airframe, &summary);
        let read = crate::nastran::parse_deck_str(&deck::deck_text(&airframe, &summary), "example_airframe.bdf")
            .unwrap_or_else(|e| panic!("{e:?}"));
        assert!(read.warnings.is_empty(), "{:?}", read.warnings);
        assert_eq!(write_deck(&read, Format::Free), write_deck(&built, Format::Free));
    }

    #[test]
    fn same_target_gives_identical_bytes() {
        assert_eq!(deck(2_000).0, deck(2_000).0);
    }

    #[test]
    fn node_count_within_ten_percent() {
        for n in [2_000, 8_000] {
            let (_, s) = deck(n);
            assert!((s.n_nodes as f64 / n as f64 - 1.0).abs() < 0.1, "{n}: {}", s.n_nodes);
        }
    }

    #[test]
    fn default_size_is_about_thirty_thousand_nodes_and_deterministic() {
        let (a, s) = deck(DEFAULT_N_NODES);
        assert!((s.n_nodes as f64 / DEFAULT_N_NODES as f64 - 1.0).abs() < 0.1, "{}", s.n_nodes);
        assert_eq!(a, deck(DEFAULT_N_NODES).0);
        let d = crate::nastran::parse_deck_str(&a, "example_airframe.bdf").unwrap_or_else(|e| panic!("{e:?}"));
        assert_eq!(d.grids.len(), s.n_nodes);
        assert!((parsed_mass_kg(&d) / s.total_mass_kg - 1.0).abs() < 1e-9);
    }

    #[test]
    fn total_mass_is_in_the_medium_helicopter_range() {
        let (_, s) = deck(2_000);
        assert!((5_000.0..8_000.0).contains(&s.total_mass_kg), "{}", s.total_mass_kg);
        assert!((s.structural_mass_kg + s.point_mass_kg - s.total_mass_kg).abs() < 1e-9);
    }

    fn parsed(n: usize) -> (crate::nastran::Deck, Summary) {
        let (text, s) = deck(n);
        let d = crate::nastran::parse_deck_str(&text, "example_airframe.bdf").unwrap_or_else(|e| panic!("{e:?}"));
        (d, s)
    }

    fn density(d: &crate::nastran::Deck, mid: Option<u32>) -> f64 {
        mid.and_then(|m| d.materials.get(&m)).map_or(f64::NAN, |m| match m {
            crate::nastran::Material::Mat1(m) => m.rho,
            _ => f64::NAN,
        })
    }

    fn distance(p: [f64; 3], q: [f64; 3]) -> f64 {
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
    }

    /// Total mass recomputed from the parsed cards (the masses a NASTRAN reader assembles).
    fn parsed_mass_kg(d: &crate::nastran::Deck) -> f64 {
        use crate::nastran::{Element, Property};
        let x = |g: &u32| d.grids[g].x;
        let mut total: f64 =
            d.masses.values().map(|m| if let crate::nastran::Mass::Conm2(m) = m { m.mass } else { f64::NAN }).sum();
        for e in d.elements.values() {
            let nodes: Vec<[f64; 3]> = e.nodes().iter().map(x).collect();
            let prop = e.pid().and_then(|p| d.properties.get(&p));
            total += match (e, prop) {
                (Element::Cquad4(_) | Element::Ctria3(_), Some(Property::Pshell(p))) => {
                    let (a, b) = if nodes.len() == 4 {
                        (sub(nodes[2], nodes[0]), sub(nodes[3], nodes[1]))
                    } else {
                        (sub(nodes[1], nodes[0]), sub(nodes[2], nodes[0]))
                    };
                    0.5 * norm(cross(a, b)) * (p.t.unwrap_or(0.0) * density(d, p.mid1) + p.nsm)
                }
                (Element::Cbar(_), Some(Property::Pbar(p))) => {
                    distance(nodes[0], nodes[1]) * (p.a * density(d, Some(p.mid)) + p.nsm)
                }
                (Element::Cbar(_), Some(Property::Pbarl(p))) => {
                    distance(nodes[0], nodes[1]) * (p.section.properties().a * density(d, Some(p.mid)) + p.nsm)
                }
                (Element::Crod(_), Some(Property::Prod(p))) => {
                    distance(nodes[0], nodes[1]) * (p.a * density(d, Some(p.mid)) + p.nsm)
                }
                (Element::Celas2(_), None) => 0.0,
                (other, _) => panic!("unexpected element {other:?}"),
            };
        }
        total
    }

    #[test]
    fn deck_parses_with_every_reference_resolved() {
        let (d, s) = parsed(2_000);
        assert!(d.unsupported.is_empty(), "{:?}", d.unsupported);
        assert_eq!(d.grids.len(), s.n_nodes);
        assert_eq!(d.case_control.method(), Some(1));
        let crate::nastran::Method::Eigrl(e) = &d.methods[&1] else { panic!("EIGRL 1") };
        assert_eq!(e.v2, Some(50.0));
        assert!(d.entries.is_empty(), "free-free");
        for e in d.elements.values() {
            for g in e.nodes() {
                assert!(d.grids.contains_key(&g), "element {} grid {g}", e.id());
            }
            if let Some(p) = e.pid() {
                assert!(d.properties.contains_key(&p), "element {} property {p}", e.id());
            }
        }
        for p in d.properties.values() {
            let mids: Vec<Option<u32>> = match p {
                crate::nastran::Property::Pshell(p) => vec![p.mid1, p.mid2, p.mid3],
                crate::nastran::Property::Pbar(p) => vec![Some(p.mid)],
                crate::nastran::Property::Pbarl(p) => vec![Some(p.mid)],
                crate::nastran::Property::Prod(p) => vec![Some(p.mid)],
                other => panic!("unexpected property {other:?}"),
            };
            for m in mids.into_iter().flatten() {
                assert!(d.materials.contains_key(&m), "property {} material {m}", p.id());
            }
        }
        for m in d.masses.values() {
            assert!(m.nodes().iter().all(|g| d.grids.contains_key(g)));
        }
        for r in d.rigids.values() {
            let crate::nastran::Rigid::Rbe2(r) = r else { panic!("only RBE2 expected") };
            assert!(d.grids.contains_key(&r.gn));
            assert!(r.gm.iter().all(|g| d.grids.contains_key(g)) && !r.gm.is_empty());
        }
        let counts = &s.elements;
        let n_elem = counts.cquad4 + counts.ctria3 + counts.cbar + counts.crod + counts.celas2;
        assert_eq!(d.elements.len(), n_elem);
        assert_eq!(d.masses.len(), counts.conm2);
        assert_eq!(d.rigids.len(), counts.rbe2);
    }

    #[test]
    fn ids_are_unique_across_elements_masses_and_rigids() {
        // the reader rejects a reused id; check the union explicitly too
        let (d, _) = parsed(2_000);
        let mut all: Vec<u32> = d.elements.keys().chain(d.masses.keys()).chain(d.rigids.keys()).copied().collect();
        let n = all.len();
        all.sort_unstable();
        all.dedup();
        assert_eq!(all.len(), n);
    }

    #[test]
    fn parsed_mass_equals_the_documented_total() {
        let (d, s) = parsed(2_000);
        let m = parsed_mass_kg(&d);
        assert!((m / s.total_mass_kg - 1.0).abs() < 1e-9, "{m} vs {}", s.total_mass_kg);
    }

    #[test]
    fn landmarks_are_where_the_summary_says() {
        let (d, s) = parsed(2_000);
        for st in &s.struts {
            let crate::nastran::Element::Crod(rod) = &d.elements[&st.element_id] else { panic!("strut is not a CROD") };
            assert_eq!(rod.nodes, [st.airframe_grid_id, st.gearbox_grid_id]);
            let length = distance(d.grids[&rod.nodes[0]].x, d.grids[&rod.nodes[1]].x);
            assert!((length - st.length_m).abs() < 1e-12);
        }
        let crate::nastran::Rigid::Rbe2(gearbox) = &d.rigids[&2] else { panic!("gearbox RBE2") };
        assert_eq!(gearbox.gn, s.gearbox_grid_id);
        for st in &s.struts {
            assert!(gearbox.gm.contains(&st.gearbox_grid_id));
        }
        let crate::nastran::Mass::Conm2(engine) = &d.masses[&3] else { panic!("CONM2 3") };
        assert!((engine.mass - 800.0).abs() < 1e-12);
        for (seat, rbe2) in [(s.pilot_seat_grid_id, 21), (s.copilot_seat_grid_id, 22)] {
            let crate::nastran::Rigid::Rbe2(r) = &d.rigids[&rbe2] else { panic!("seat RBE2") };
            assert_eq!(r.gn, seat);
            assert!(r.gm.len() >= 2);
        }
        assert!(d.grids[&s.pilot_seat_grid_id].x[1] > 0.0, "pilot on the starboard side");
    }

    #[test]
    fn struts_have_the_documented_ids_and_stiffness() {
        let (_, s) = deck(2_000);
        for (i, st) in s.struts.iter().enumerate() {
            assert_eq!(st.element_id, 11 + i as u32);
            assert_eq!(st.gearbox_grid_id, 11 + i as u32);
            assert!(st.airframe_grid_id >= 1001);
            assert!((st.axial_stiffness_n_per_m / 2.5e7 - 1.0).abs() < 1e-4);
            // upward from the roof to the gearbox
            assert!(st.axis[2] > 0.5);
        }
    }
}
