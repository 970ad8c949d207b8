//! In-memory example airframe: grids, elements and point masses, before writing.
//!
//! Topology (see `geometry` for the shape and `sizing` for the density):
//! - skin: CQUAD4 between consecutive stations of equal ring size, outward normals; at the
//!   boom joint the ring halves and three CTRIA3 per boom-ring interval close the gap;
//! - frames: CBAR around the rings at the frame stations ($v$ along $+x$);
//! - stringers: CBAR along the rings every 15° from the nose to the boom joint, boom
//!   longerons every 30° to the tail ($v$ radial);
//! - floor: CQUAD4 between the skin grids at $\theta = -30°$ and $210°$ from frame 2 to 10,
//!   with a transverse CBAR floor beam at each of its frames ($v$ along $+z$);
//! - main gearbox: a CONM2 (800 kg with inertia) at its centre, an RBE2 from the centre to
//!   the mast base, base and the four strut upper terminals; four CROD struts to the roof
//!   grids at $\theta = 60°, 120°$ of the main frames at $x = 2.5$ and $3.5$ m; two gearbox
//!   feet coincident with the roof centre-line grids of those frames, each sprung to its roof
//!   grid in $x$ and $y$ (CELAS2: the anti-torque/base plate; yaw comes from the couple);
//!   a steel CBAR mast to the hub centre (no rotor mass: the rotor is a separate impedance);
//! - seats: a CONM2 (100 kg) per seat on an RBE2 to the four floor grids nearest the corners
//!   of a 0.4 m x 0.4 m footprint; non-structural masses as CONM2 spread over grid groups.

use crate::example_airframe::geometry::{
    self, FLOOR_EDGE_THETA_RAD, FLOOR_FIRST_FRAME, FLOOR_LAST_FRAME, N_CABIN_BAYS, N_FRAMES, STRUT_THETA_RAD,
};
use crate::example_airframe::properties::{self as prop, Bar as BarProperty, Shell as ShellProperty};
use crate::example_airframe::rounding::rounded;
use crate::example_airframe::sizing::MeshSize;

/// Fixed grid ids of the landmarks (independent of the mesh density).
pub(crate) mod ids {
    /// Rotor hub centre.
    pub const HUB_GRID: u32 = 1;
    /// Top of the gearbox, foot of the mast.
    pub const MAST_BASE_GRID: u32 = 2;
    /// Gearbox centre of gravity (CONM2, RBE2 independent grid).
    pub const GEARBOX_GRID: u32 = 3;
    /// Gearbox base feet (fore, aft), coincident with the roof grids they are sprung to.
    pub const GEARBOX_BASE_GRIDS: [u32; 2] = [4, 5];
    /// Strut upper (gearbox-side) terminals; strut `i` (0..4) uses `STRUT_UPPER_GRID0 + i`.
    pub const STRUT_UPPER_GRID0: u32 = 11;
    /// Pilot seat (starboard, right-hand seat).
    pub const PILOT_SEAT_GRID: u32 = 21;
    /// Co-pilot seat (port).
    pub const COPILOT_SEAT_GRID: u32 = 22;
    /// First grid of the skin and floor mesh.
    pub const FIRST_MESH_GRID: u32 = 1001;

    /// Mast CBAR.
    pub const MAST_ELEMENT: u32 = 1;
    /// Gearbox RBE2.
    pub const GEARBOX_RBE2: u32 = 2;
    /// Gearbox CONM2.
    pub const GEARBOX_CONM2: u32 = 3;
    /// Strut CRODs: strut `i` (0..4) is `STRUT_ELEMENT0 + i`, same number as its upper grid.
    pub const STRUT_ELEMENT0: u32 = 11;
    /// Seat RBE2s (pilot, co-pilot).
    pub const SEAT_RBE2: [u32; 2] = [21, 22];
    /// Seat CONM2s (pilot, co-pilot).
    pub const SEAT_CONM2: [u32; 2] = [23, 24];
    /// Gearbox base CELAS2 springs: fore foot x, y; aft foot x, y.
    pub const BASE_SPRINGS: [u32; 4] = [31, 32, 33, 34];
    /// First element id of the mesh (shells, bars, distributed CONM2s).
    pub const FIRST_MESH_ELEMENT: u32 = 1001;
}

/// Gearbox and seat data (SI).
pub(crate) const GEARBOX_MASS_KG: f64 = 800.0;
/// Gearbox inertia about its centre, I11, I22, I33 (kg m^2): a 0.9 x 0.8 x 0.7 m box.
pub(crate) const GEARBOX_INERTIA_KG_M2: [f64; 3] = [75.0, 87.0, 97.0];
/// Gearbox position: centre x and y of everything on the centre line.
const GEARBOX_X_M: f64 = 3.0;
const GEARBOX_Z_M: f64 = 2.2;
const MAST_BASE_Z_M: f64 = 2.5;
const HUB_Z_M: f64 = 3.3;
const STRUT_UPPER_DX_M: f64 = 0.2;
const STRUT_UPPER_DY_M: f64 = 0.2;
const STRUT_UPPER_Z_M: f64 = 2.15;
/// Frames carrying the strut lower terminals (x = 2.5, 3.5 m).
const STRUT_FRAMES: [usize; 2] = [5, 7];
/// Frames with main-frame properties.
const MAIN_FRAMES: [usize; 4] = [5, 7, 10, 13];
/// Seat + occupant mass (kg) and inertia (kg m^2).
pub(crate) const SEAT_MASS_KG: f64 = 100.0;
const SEAT_INERTIA_KG_M2: [f64; 3] = [8.0, 8.0, 6.0];
const SEAT_X_M: f64 = 1.5;
const SEAT_Y_M: f64 = 0.45;
const SEAT_HEIGHT_M: f64 = 0.45;
const SEAT_HALF_FOOTPRINT_M: f64 = 0.2;

/// Which grids a distributed mass is spread over (all sites are symmetric port/starboard).
#[derive(Debug, Clone, Copy)]
enum MassSite {
    /// Ring grids of `frames` whose angle from the bottom centre line, $\psi \in [0°, 180°]$
    /// either way round, is in `lo_deg..=hi_deg` (0 = keel, 90 = side, 180 = roof).
    Ring { frames: &'static [usize], lo_deg: f64, hi_deg: f64 },
    /// Interior floor grids on `frames`.
    Floor { frames: &'static [usize] },
}

const NOSE_FRAMES: &[usize] = &[0, 1];
const FUEL_FRAMES: &[usize] = &[5, 6, 7, 8, 9];
const ENGINE_FRAMES: &[usize] = &[8, 9];
const CABIN_FLOOR_FRAMES: &[usize] = &[4, 5, 6, 7, 8, 9];
const GEAR_FRAMES: &[usize] = &[3, 8];
const TAIL_FRAMES: &[usize] = &[N_FRAMES - 1];
const FORWARD_FRAMES: &[usize] = &[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13];

/// Distributed non-structural masses: name, total (kg), site.
const DISTRIBUTED_MASSES: [(&str, f64, MassSite); 7] = [
    ("avionics, nose bay", 250.0, MassSite::Ring { frames: NOSE_FRAMES, lo_deg: 0.0, hi_deg: 90.0 }),
    ("fuel, under floor", 700.0, MassSite::Ring { frames: FUEL_FRAMES, lo_deg: 0.0, hi_deg: 59.0 }),
    ("engines, roof", 440.0, MassSite::Ring { frames: ENGINE_FRAMES, lo_deg: 150.0, hi_deg: 180.0 }),
    ("cabin payload and interior", 800.0, MassSite::Floor { frames: CABIN_FLOOR_FRAMES }),
    ("landing gear", 120.0, MassSite::Ring { frames: GEAR_FRAMES, lo_deg: 45.0, hi_deg: 45.0 }),
    ("tail rotor, gearbox and fin", 150.0, MassSite::Ring { frames: TAIL_FRAMES, lo_deg: 0.0, hi_deg: 180.0 }),
    ("systems and secondary structure", 1600.0, MassSite::Ring { frames: FORWARD_FRAMES, lo_deg: 0.0, hi_deg: 180.0 }),
];

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Grid {
    pub id: u32,
    pub xyz_m: [f64; 3],
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Shell {
    pub eid: u32,
    pub property: ShellProperty,
    pub grids: Vec<u32>,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Bar {
    pub eid: u32,
    pub pid: u32,
    pub ends: [u32; 2],
    pub orientation: [f64; 3],
    /// Mass per length (kg/m), for the summary.
    pub mass_per_length_kg_per_m: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Rod {
    pub eid: u32,
    pub ends: [u32; 2],
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PointMass {
    pub eid: u32,
    pub grid: u32,
    pub mass_kg: f64,
    pub inertia_kg_m2: Option<[f64; 3]>,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Spring {
    pub eid: u32,
    pub stiffness: f64,
    pub grids: [u32; 2],
    pub component: u8,
}

#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Rigid {
    pub eid: u32,
    pub independent: u32,
    pub dependents: Vec<u32>,
}

/// One group of distributed masses, for the header.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MassGroup {
    pub name: &'static str,
    pub mass_kg: f64,
    pub n_grids: usize,
    pub eids: (u32, u32),
}

/// Ids of one strut.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StrutIds {
    pub eid: u32,
    pub airframe_grid: u32,
    pub gearbox_grid: u32,
}

/// The whole model.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Airframe {
    pub size: MeshSize,
    pub grids: Vec<Grid>,
    pub shells: Vec<Shell>,
    pub bars: Vec<Bar>,
    pub rods: Vec<Rod>,
    pub masses: Vec<PointMass>,
    pub springs: Vec<Spring>,
    pub rigids: Vec<Rigid>,
    pub mass_groups: Vec<MassGroup>,
    pub struts: [StrutIds; 4],
    pub strut_area_m2: f64,
    pub seat_floor_grids: [Vec<u32>; 2],
    pub mesh_grid_range: (u32, u32),
    pub shell_eid_range: (u32, u32),
    pub bar_eid_range: (u32, u32),
    pub floor_z_m: f64,
}

struct Station {
    x_m: f64,
    n_ring: usize,
    first_grid: u32,
    frame: Option<usize>,
}

struct Builder {
    size: MeshSize,
    stations: Vec<Station>,
    grids: Vec<Grid>,
    next_grid: u32,
    next_eid: u32,
    /// Interior floor grid ids per floor station (index relative to the first floor station).
    floor_interior: Vec<Vec<u32>>,
    first_floor_station: usize,
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

fn grid_point(x_m: f64, y_m: f64, z_m: f64) -> [f64; 3] {
    [rounded(x_m), rounded(y_m), rounded(z_m)]
}

impl Builder {
    fn new(size: MeshSize) -> Self {
        let mut stations = Vec::new();
        for bay in 0..N_CABIN_BAYS {
            for sub in 0..size.n_sub_cabin {
                let x = geometry::frame_x_m(bay) + geometry::CABIN_FRAME_PITCH_M * sub as f64 / size.n_sub_cabin as f64;
                stations.push((x, size.n_ring, (sub == 0).then_some(bay)));
            }
        }
        stations.push((geometry::X_BOOM_JOINT_M, size.n_ring, Some(N_CABIN_BAYS)));
        for bay in 0..geometry::N_BOOM_BAYS {
            for sub in 1..=size.n_sub_boom {
                let frame = N_CABIN_BAYS + bay;
                let x = if sub == size.n_sub_boom {
                    geometry::frame_x_m(frame + 1)
                } else {
                    geometry::frame_x_m(frame) + geometry::BOOM_FRAME_PITCH_M * sub as f64 / size.n_sub_boom as f64
                };
                stations.push((x, size.n_ring / 2, (sub == size.n_sub_boom).then_some(frame + 1)));
            }
        }
        let mut b = Builder {
            size,
            stations: Vec::new(),
            grids: Vec::new(),
            next_grid: ids::FIRST_MESH_GRID,
            next_eid: ids::FIRST_MESH_ELEMENT,
            floor_interior: Vec::new(),
            first_floor_station: FLOOR_FIRST_FRAME * size.n_sub_cabin,
        };
        for (x_m, n_ring, frame) in stations {
            let section = geometry::section(x_m);
            let first_grid = b.next_grid;
            for j in 0..n_ring {
                let (y, z) = geometry::ring_point(&section, geometry::ring_theta_rad(j, n_ring));
                b.add_grid(grid_point(x_m, y, z));
            }
            b.stations.push(Station { x_m, n_ring, first_grid, frame });
        }
        b
    }

    fn add_grid(&mut self, xyz_m: [f64; 3]) -> u32 {
        let id = self.next_grid;
        self.next_grid += 1;
        self.grids.push(Grid { id, xyz_m });
        id
    }

    fn eid(&mut self) -> u32 {
        let e = self.next_eid;
        self.next_eid += 1;
        e
    }

    fn skin(&self, s: usize, j: usize) -> u32 {
        let st = &self.stations[s];
        st.first_grid + (j % st.n_ring) as u32
    }

    fn mesh_xyz(&self, id: u32) -> [f64; 3] {
        self.grids[(id - ids::FIRST_MESH_GRID) as usize].xyz_m
    }

    fn frame_station(&self, frame: usize) -> usize {
        if frame <= N_CABIN_BAYS {
            frame * self.size.n_sub_cabin
        } else {
            N_CABIN_BAYS * self.size.n_sub_cabin + (frame - N_CABIN_BAYS) * self.size.n_sub_boom
        }
    }

    fn ring_index(&self, n_ring: usize, theta_deg: f64) -> usize {
        let j = ((theta_deg + 90.0) / 360.0 * n_ring as f64).round() as i64;
        j.rem_euclid(n_ring as i64) as usize
    }

    /// Floor grid `k` (0 = port edge .. n_floor = starboard edge) at station `s`.
    fn floor(&self, s: usize, k: usize) -> u32 {
        let n = self.size.n_ring;
        if k == 0 {
            self.skin(s, self.ring_index(n, 210.0))
        } else if k == self.size.n_floor {
            self.skin(s, self.ring_index(n, FLOOR_EDGE_THETA_RAD.to_degrees()))
        } else {
            self.floor_interior[s - self.first_floor_station][k - 1]
        }
    }

    fn add_floor_grids(&mut self) {
        let n = self.size.n_ring;
        let n_floor = self.size.n_floor;
        for s in self.first_floor_station..=FLOOR_LAST_FRAME * self.size.n_sub_cabin {
            let port = self.mesh_xyz(self.skin(s, self.ring_index(n, 210.0)));
            let star = self.mesh_xyz(self.skin(s, self.ring_index(n, FLOOR_EDGE_THETA_RAD.to_degrees())));
            let mut row = Vec::with_capacity(n_floor - 1);
            for k in 1..n_floor {
                let t = k as f64 / n_floor as f64;
                let y = port[1] + (star[1] - port[1]) * t;
                let z = 0.5 * (port[2] + star[2]);
                row.push(self.add_grid(grid_point(self.stations[s].x_m, y, z)));
            }
            self.floor_interior.push(row);
        }
    }
}

fn bar(eid: u32, p: &BarProperty, a: u32, b: u32, orientation: [f64; 3]) -> Bar {
    Bar {
        eid,
        pid: p.pid,
        ends: [a, b],
        orientation,
        mass_per_length_kg_per_m: p.material.density_kg_per_m3 * p.area_m2,
    }
}

impl Airframe {
    /// Build the airframe for a target node count.
    pub(crate) fn build(n_nodes_target: usize) -> Self {
        let size = MeshSize::for_target(n_nodes_target);
        let mut b = Builder::new(size);
        b.add_floor_grids();
        let mesh_grid_range = (ids::FIRST_MESH_GRID, b.next_grid - 1);
        let n = size.n_ring;
        let n_stations = b.stations.len();
        let joint = N_CABIN_BAYS * size.n_sub_cabin;

        // ---- skin shells
        let mut shells = Vec::new();
        for s in 0..n_stations - 1 {
            let (na, nb) = (b.stations[s].n_ring, b.stations[s + 1].n_ring);
            let property = if s < joint { prop::CABIN_SKIN } else { prop::BOOM_SKIN };
            if na == nb {
                for j in 0..na {
                    let g = vec![b.skin(s, j), b.skin(s, j + 1), b.skin(s + 1, j + 1), b.skin(s + 1, j)];
                    shells.push(Shell { eid: b.eid(), property, grids: g });
                }
            } else {
                for k in 0..nb {
                    let (a0, a1, a2) = (b.skin(s, 2 * k), b.skin(s, 2 * k + 1), b.skin(s, 2 * k + 2));
                    let (d0, d1) = (b.skin(s + 1, k), b.skin(s + 1, k + 1));
                    for g in [vec![a0, a1, d0], vec![a1, d1, d0], vec![a1, a2, d1]] {
                        shells.push(Shell { eid: b.eid(), property, grids: g });
                    }
                }
            }
        }
        // ---- floor shells
        let last_floor_station = FLOOR_LAST_FRAME * size.n_sub_cabin;
        for s in b.first_floor_station..last_floor_station {
            for k in 0..size.n_floor {
                let g = vec![b.floor(s, k), b.floor(s + 1, k), b.floor(s + 1, k + 1), b.floor(s, k + 1)];
                shells.push(Shell { eid: b.eid(), property: prop::FLOOR, grids: g });
            }
        }
        let shell_eid_range = (ids::FIRST_MESH_ELEMENT, b.next_eid - 1);

        // ---- frames
        let mut bars = Vec::new();
        let first_bar = b.next_eid;
        for s in 0..n_stations {
            let Some(frame) = b.stations[s].frame else {
                continue;
            };
            let p = if MAIN_FRAMES.contains(&frame) {
                &prop::MAIN_FRAME
            } else if frame > N_CABIN_BAYS {
                &prop::BOOM_FRAME
            } else {
                &prop::FRAME
            };
            for j in 0..b.stations[s].n_ring {
                let (g0, g1) = (b.skin(s, j), b.skin(s, j + 1));
                let eid = b.eid();
                bars.push(bar(eid, p, g0, g1, [1.0, 0.0, 0.0]));
            }
        }
        // ---- stringers and longerons
        let radial = |b: &Builder, s: usize, g: u32| {
            let p = b.mesh_xyz(g);
            let c = geometry::section(b.stations[s].x_m).centre_z_m;
            unit([0.0, p[1], p[2] - c])
        };
        let cabin_step = n / 24;
        for s in 0..n_stations - 1 {
            if s < joint {
                for j in (0..n).step_by(cabin_step) {
                    let (g0, g1) = (b.skin(s, j), b.skin(s + 1, j));
                    let v = radial(&b, s, g0);
                    let eid = b.eid();
                    bars.push(bar(eid, &prop::STRINGER, g0, g1, v));
                }
            } else {
                let boom_step = (n / 2) / 12;
                for i in (0..n / 2).step_by(boom_step) {
                    let j_here = if s == joint { 2 * i } else { i };
                    let (g0, g1) = (b.skin(s, j_here), b.skin(s + 1, i));
                    let v = radial(&b, s, g0);
                    let eid = b.eid();
                    bars.push(bar(eid, &prop::LONGERON, g0, g1, v));
                }
            }
        }
        // ---- floor beams
        for frame in FLOOR_FIRST_FRAME..=FLOOR_LAST_FRAME {
            let s = b.frame_station(frame);
            for k in 0..size.n_floor {
                let (g0, g1) = (b.floor(s, k), b.floor(s, k + 1));
                let eid = b.eid();
                bars.push(bar(eid, &prop::FLOOR_BEAM, g0, g1, [0.0, 0.0, 1.0]));
            }
        }
        let bar_eid_range = (first_bar, b.next_eid - 1);

        // ---- landmarks (fixed ids)
        let floor_z_m = b.mesh_xyz(b.floor(b.frame_station(3), 0))[2];
        let landmark = |id: u32, p: [f64; 3]| Grid { id, xyz_m: grid_point(p[0], p[1], p[2]) };
        let mut grids = vec![
            landmark(ids::HUB_GRID, [GEARBOX_X_M, 0.0, HUB_Z_M]),
            landmark(ids::MAST_BASE_GRID, [GEARBOX_X_M, 0.0, MAST_BASE_Z_M]),
            landmark(ids::GEARBOX_GRID, [GEARBOX_X_M, 0.0, GEARBOX_Z_M]),
        ];
        // base feet coincide with the roof centre-line grids of the strut frames, so the springs
        // between them are free of rigid-body strain
        let roof_grids = STRUT_FRAMES.map(|f| b.skin(b.frame_station(f), n / 2));
        for (id, roof) in ids::GEARBOX_BASE_GRIDS.iter().zip(roof_grids) {
            grids.push(Grid { id: *id, xyz_m: b.mesh_xyz(roof) });
        }
        // strut order: fore-starboard, fore-port, aft-starboard, aft-port
        let corners = [(-1.0, 1.0), (-1.0, -1.0), (1.0, 1.0), (1.0, -1.0)];
        for (i, (sx, sy)) in corners.iter().enumerate() {
            grids.push(landmark(
                ids::STRUT_UPPER_GRID0 + i as u32,
                [GEARBOX_X_M + sx * STRUT_UPPER_DX_M, sy * STRUT_UPPER_DY_M, STRUT_UPPER_Z_M],
            ));
        }
        let seat_z = floor_z_m + SEAT_HEIGHT_M;
        grids.push(landmark(ids::PILOT_SEAT_GRID, [SEAT_X_M, SEAT_Y_M, seat_z]));
        grids.push(landmark(ids::COPILOT_SEAT_GRID, [SEAT_X_M, -SEAT_Y_M, seat_z]));

        let mut struts = [StrutIds { eid: 0, airframe_grid: 0, gearbox_grid: 0 }; 4];
        for (i, (sx, sy)) in corners.iter().enumerate() {
            let frame = if *sx < 0.0 { STRUT_FRAMES[0] } else { STRUT_FRAMES[1] };
            let theta = if *sy > 0.0 { STRUT_THETA_RAD.to_degrees() } else { 180.0 - STRUT_THETA_RAD.to_degrees() };
            let s = b.frame_station(frame);
            let j = b.ring_index(n, theta);
            struts[i] = StrutIds {
                eid: ids::STRUT_ELEMENT0 + i as u32,
                airframe_grid: b.skin(s, j),
                gearbox_grid: ids::STRUT_UPPER_GRID0 + i as u32,
            };
        }
        let mean_length_m = struts
            .iter()
            .map(|st| {
                let p = b.mesh_xyz(st.airframe_grid);
                let q = grids.iter().find(|g| g.id == st.gearbox_grid).map_or([0.0; 3], |g| g.xyz_m);
                ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
            })
            .sum::<f64>()
            / 4.0;
        let strut_area_m2 = rounded(prop::STRUT_AXIAL_STIFFNESS_N_PER_M * mean_length_m / prop::STEEL.young_pa);
        let rods = struts.iter().map(|st| Rod { eid: st.eid, ends: [st.airframe_grid, st.gearbox_grid] }).collect();

        // mast
        let mast_mass_per_length = prop::MAST.material.density_kg_per_m3 * prop::MAST.area_m2();
        bars.push(Bar {
            eid: ids::MAST_ELEMENT,
            pid: prop::MAST.pid,
            ends: [ids::MAST_BASE_GRID, ids::HUB_GRID],
            orientation: [1.0, 0.0, 0.0],
            mass_per_length_kg_per_m: mast_mass_per_length,
        });

        // gearbox
        let mut springs = Vec::new();
        for (i, (foot, roof)) in ids::GEARBOX_BASE_GRIDS.iter().zip(roof_grids).enumerate() {
            for (k, component) in [1u8, 2].iter().enumerate() {
                springs.push(Spring {
                    eid: ids::BASE_SPRINGS[2 * i + k],
                    stiffness: prop::BASE_SHEAR_STIFFNESS_N_PER_M,
                    grids: [*foot, roof],
                    component: *component,
                });
            }
        }
        let mut rigids = vec![Rigid {
            eid: ids::GEARBOX_RBE2,
            independent: ids::GEARBOX_GRID,
            dependents: vec![
                ids::MAST_BASE_GRID,
                ids::GEARBOX_BASE_GRIDS[0],
                ids::GEARBOX_BASE_GRIDS[1],
                ids::STRUT_UPPER_GRID0,
                ids::STRUT_UPPER_GRID0 + 1,
                ids::STRUT_UPPER_GRID0 + 2,
                ids::STRUT_UPPER_GRID0 + 3,
            ],
        }];
        let mut masses = vec![PointMass {
            eid: ids::GEARBOX_CONM2,
            grid: ids::GEARBOX_GRID,
            mass_kg: GEARBOX_MASS_KG,
            inertia_kg_m2: Some(GEARBOX_INERTIA_KG_M2),
        }];

        // seats
        let floor_stations = b.first_floor_station..=last_floor_station;
        let mut seat_floor_grids = [Vec::new(), Vec::new()];
        for (i, (seat, sy)) in
            [(ids::PILOT_SEAT_GRID, SEAT_Y_M), (ids::COPILOT_SEAT_GRID, -SEAT_Y_M)].iter().enumerate()
        {
            let mut picked = Vec::new();
            for (dx, dy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let target = [SEAT_X_M + dx * SEAT_HALF_FOOTPRINT_M, sy + dy * SEAT_HALF_FOOTPRINT_M];
                let mut best: Option<(f64, u32)> = None;
                for s in floor_stations.clone() {
                    for k in 0..=size.n_floor {
                        let g = b.floor(s, k);
                        let p = b.mesh_xyz(g);
                        let d = (p[0] - target[0]).powi(2) + (p[1] - target[1]).powi(2);
                        if best.is_none_or(|(bd, _)| d < bd) {
                            best = Some((d, g));
                        }
                    }
                }
                if let Some((_, g)) = best.filter(|(_, g)| !picked.contains(g)) {
                    picked.push(g);
                }
            }
            picked.sort_unstable();
            rigids.push(Rigid { eid: ids::SEAT_RBE2[i], independent: *seat, dependents: picked.clone() });
            masses.push(PointMass {
                eid: ids::SEAT_CONM2[i],
                grid: *seat,
                mass_kg: SEAT_MASS_KG,
                inertia_kg_m2: Some(SEAT_INERTIA_KG_M2),
            });
            seat_floor_grids[i] = picked;
        }

        // distributed masses
        let mut mass_groups = Vec::new();
        for (name, total_kg, site) in DISTRIBUTED_MASSES {
            let mut sites: Vec<u32> = Vec::new();
            match site {
                MassSite::Ring { frames, lo_deg, hi_deg } => {
                    for &frame in frames {
                        let s = b.frame_station(frame);
                        let nr = b.stations[s].n_ring;
                        for j in 0..nr {
                            let from_keel = 360.0 * j as f64 / nr as f64;
                            let psi = from_keel.min(360.0 - from_keel);
                            if psi >= lo_deg - 1e-9 && psi <= hi_deg + 1e-9 {
                                sites.push(b.skin(s, j));
                            }
                        }
                    }
                }
                MassSite::Floor { frames } => {
                    for &frame in frames {
                        let s = b.frame_station(frame);
                        sites.extend(b.floor_interior[s - b.first_floor_station].iter().copied());
                    }
                }
            }
            // rounded as written, so that the documented total is what a reader sums
            let each = rounded(total_kg / sites.len() as f64);
            let first_eid = b.next_eid;
            for &g in &sites {
                let eid = b.eid();
                masses.push(PointMass { eid, grid: g, mass_kg: each, inertia_kg_m2: None });
            }
            mass_groups.push(MassGroup {
                name,
                mass_kg: each * sites.len() as f64,
                n_grids: sites.len(),
                eids: (first_eid, b.next_eid - 1),
            });
        }

        let mut all_grids = grids;
        all_grids.extend(b.grids);
        Airframe {
            size,
            grids: all_grids,
            shells,
            bars,
            rods,
            masses,
            springs,
            rigids,
            mass_groups,
            struts,
            strut_area_m2,
            seat_floor_grids,
            mesh_grid_range,
            shell_eid_range,
            bar_eid_range,
            floor_z_m,
        }
    }

    /// Position of grid `id` (m); `None` if there is no such grid.
    pub(crate) fn grid_xyz(&self, id: u32) -> Option<[f64; 3]> {
        if id >= ids::FIRST_MESH_GRID {
            let i = (id - ids::FIRST_MESH_GRID) as usize + (self.grids.len() - self.n_mesh_grids());
            return self.grids.get(i).filter(|g| g.id == id).map(|g| g.xyz_m);
        }
        self.grids.iter().find(|g| g.id == id).map(|g| g.xyz_m)
    }

    fn n_mesh_grids(&self) -> usize {
        (self.mesh_grid_range.1 - self.mesh_grid_range.0 + 1) as usize
    }
}
