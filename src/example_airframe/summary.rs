//! What a generated deck contains: counts, masses, landmark and strut ids.
//!
//! Masses are those a NASTRAN reader computes from the written deck: shells
//! $A(\rho t + m_{ns})$ with $A = \tfrac12 |d_1 \times d_2|$ for a CQUAD4 (diagonals) and
//! $\tfrac12 |e_1 \times e_2|$ for a CTRIA3; bars and rods $\rho A L$; CONM2 masses as
//! given. The centre of gravity places each element's mass at the mean of its grids.

use crate::example_airframe::model::{Airframe, ids};
use crate::example_airframe::properties as prop;
use crate::numeric::vec3::{cross, norm, sub};

/// Number of cards of each element type in the deck.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub struct ElementCounts {
    /// Skin and floor quadrilateral shells.
    pub cquad4: usize,
    /// Triangular shells closing the ring at the boom joint.
    pub ctria3: usize,
    /// Frames, stringers, longerons, floor beams and the mast.
    pub cbar: usize,
    /// Main-gearbox struts.
    pub crod: usize,
    /// Gearbox base springs.
    pub celas2: usize,
    /// Gearbox, seats and distributed non-structural masses.
    pub conm2: usize,
    /// Gearbox and seat rigid elements.
    pub rbe2: usize,
}

/// Mesh density actually used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub struct MeshDensity {
    /// Grids around a cabin ring (the boom rings have half as many).
    pub n_ring: usize,
    /// Station intervals per 0.5 m cabin frame bay.
    pub n_sub_cabin: usize,
    /// Station intervals per 0.55 m boom frame bay.
    pub n_sub_boom: usize,
    /// Shell intervals across the floor.
    pub n_floor: usize,
}

/// One main-gearbox strut (a CROD; inerters go between its two terminals, along its axis).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct Strut {
    /// CROD element id (11 fore-starboard, 12 fore-port, 13 aft-starboard, 14 aft-port).
    pub element_id: u32,
    /// Lower terminal: a roof grid on a main frame (airframe side).
    pub airframe_grid_id: u32,
    /// Upper terminal: a gearbox grid (dependent of the gearbox RBE2; id = element id).
    pub gearbox_grid_id: u32,
    /// Terminal-to-terminal length (m).
    pub length_m: f64,
    /// Unit vector from the airframe terminal to the gearbox terminal (basic frame).
    pub axis: [f64; 3],
    /// E A / L (N/m).
    pub axial_stiffness_n_per_m: f64,
}

/// Summary of a generated example airframe deck.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Summary {
    /// GRID count.
    pub n_nodes: usize,
    /// Element cards by type.
    pub elements: ElementCounts,
    /// Mesh density parameters.
    pub mesh: MeshDensity,
    /// Mass of shells, bars and rods (kg).
    pub structural_mass_kg: f64,
    /// Mass of all CONM2 (kg).
    pub point_mass_kg: f64,
    /// Total mass (kg).
    pub total_mass_kg: f64,
    /// Centre of gravity in the basic frame (m).
    pub centre_of_gravity_m: [f64; 3],
    /// The four main-gearbox struts.
    pub struts: [Strut; 4],
    /// Rotor hub centre grid (top of the mast; no rotor mass in the deck).
    pub hub_grid_id: u32,
    /// Gearbox centre grid (CONM2 and independent grid of the gearbox RBE2).
    pub gearbox_grid_id: u32,
    /// Pilot seat grid (starboard).
    pub pilot_seat_grid_id: u32,
    /// Co-pilot seat grid (port).
    pub copilot_seat_grid_id: u32,
    /// Upper frequency of the deck's EIGRL (Hz).
    pub max_frequency_hz: f64,
}

/// Upper frequency written on the EIGRL card (Hz).
pub(crate) const MAX_FREQUENCY_HZ: f64 = 50.0;

struct MassSum {
    mass_kg: f64,
    moment_kg_m: [f64; 3],
}

impl MassSum {
    fn add(&mut self, m: f64, at: [f64; 3]) {
        self.mass_kg += m;
        for (moment, x) in self.moment_kg_m.iter_mut().zip(at) {
            *moment += m * x;
        }
    }
}

fn centroid(points: &[[f64; 3]]) -> [f64; 3] {
    let n = points.len() as f64;
    let mut c = [0.0; 3];
    for p in points {
        for k in 0..3 {
            c[k] += p[k] / n;
        }
    }
    c
}

impl Summary {
    pub(crate) fn of(a: &Airframe) -> Self {
        let xyz = |id: u32| a.grid_xyz(id).unwrap_or([0.0; 3]);
        let mut structure = MassSum { mass_kg: 0.0, moment_kg_m: [0.0; 3] };
        let mut counts = ElementCounts::default();
        for s in &a.shells {
            let p: Vec<[f64; 3]> = s.grids.iter().map(|&g| xyz(g)).collect();
            let area = if p.len() == 4 {
                0.5 * norm(cross(sub(p[2], p[0]), sub(p[3], p[1])))
            } else {
                counts.ctria3 += 1;
                0.5 * norm(cross(sub(p[1], p[0]), sub(p[2], p[0])))
            };
            if p.len() == 4 {
                counts.cquad4 += 1;
            }
            let per_area = s.property.material.density_kg_per_m3 * s.property.thickness_m + s.property.nsm_kg_per_m2;
            structure.add(area * per_area, centroid(&p));
        }
        for b in &a.bars {
            let (p, q) = (xyz(b.ends[0]), xyz(b.ends[1]));
            structure.add(norm(sub(q, p)) * b.mass_per_length_kg_per_m, centroid(&[p, q]));
            counts.cbar += 1;
        }
        let mut struts = [Strut {
            element_id: 0,
            airframe_grid_id: 0,
            gearbox_grid_id: 0,
            length_m: 0.0,
            axis: [0.0; 3],
            axial_stiffness_n_per_m: 0.0,
        }; 4];
        for (i, st) in a.struts.iter().enumerate() {
            let (p, q) = (xyz(st.airframe_grid), xyz(st.gearbox_grid));
            let length_m = norm(sub(q, p));
            let d = sub(q, p);
            structure.add(length_m * a.strut_area_m2 * prop::STEEL.density_kg_per_m3, centroid(&[p, q]));
            struts[i] = Strut {
                element_id: st.eid,
                airframe_grid_id: st.airframe_grid,
                gearbox_grid_id: st.gearbox_grid,
                length_m,
                axis: [d[0] / length_m, d[1] / length_m, d[2] / length_m],
                axial_stiffness_n_per_m: prop::STEEL.young_pa * a.strut_area_m2 / length_m,
            };
        }
        counts.crod = a.rods.len();
        counts.celas2 = a.springs.len();
        counts.rbe2 = a.rigids.len();
        counts.conm2 = a.masses.len();
        let mut points = MassSum { mass_kg: 0.0, moment_kg_m: [0.0; 3] };
        for m in &a.masses {
            points.add(m.mass_kg, xyz(m.grid));
        }
        let total = structure.mass_kg + points.mass_kg;
        let cg = [0, 1, 2].map(|k| (structure.moment_kg_m[k] + points.moment_kg_m[k]) / total);
        Summary {
            n_nodes: a.grids.len(),
            elements: counts,
            mesh: MeshDensity {
                n_ring: a.size.n_ring,
                n_sub_cabin: a.size.n_sub_cabin,
                n_sub_boom: a.size.n_sub_boom,
                n_floor: a.size.n_floor,
            },
            structural_mass_kg: structure.mass_kg,
            point_mass_kg: points.mass_kg,
            total_mass_kg: total,
            centre_of_gravity_m: cg,
            struts,
            hub_grid_id: ids::HUB_GRID,
            gearbox_grid_id: ids::GEARBOX_GRID,
            pilot_seat_grid_id: ids::PILOT_SEAT_GRID,
            copilot_seat_grid_id: ids::COPILOT_SEAT_GRID,
            max_frequency_hz: MAX_FREQUENCY_HZ,
        }
    }
}
