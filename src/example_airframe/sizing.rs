//! Mesh density of the example airframe from a target node count.
//!
//! The skin mesh is structured: `n_ring` grids around every ring from the nose to the boom
//! joint and `n_ring / 2` in the boom; each cabin frame bay (0.5 m) is split into
//! `n_sub_cabin` station intervals and each boom bay (0.55 m) into `n_sub_boom`. The floor
//! has `n_floor` intervals across. With $S_c = 13 n_{sc} + 1$ cabin stations,
//! $S_b = 10 n_{sb}$ boom stations and $S_f = 8 n_{sc} + 1$ floor stations the node count is
//!
//! $$ N = S_c\, n + S_b\, n/2 + S_f (n_f - 1) + N_{\text{special}}. $$
//!
//! `for_target` searches $n \in \{24, 48, \dots\}$ and $n_{sc}, n_{sb} \ge 1$: among the
//! candidates within 5% of the target (or, if none is, the closest ones) it takes the one
//! whose shells are closest to square in the cabin and at mid-boom. The search is exhaustive
//! over a bounded range and uses strict comparisons, so the result is deterministic.

use crate::example_airframe::geometry::{self, FLOOR_FIRST_FRAME, FLOOR_LAST_FRAME, N_BOOM_BAYS, N_CABIN_BAYS};

/// Grids that are not part of the skin or floor mesh (hub, mast base, gearbox centre, two
/// gearbox feet, four strut upper terminals, two seats).
pub(crate) const N_SPECIAL_GRIDS: usize = 11;

/// Ring node counts must be multiples of this (15° landmarks on every mesh).
pub(crate) const RING_MULTIPLE: usize = 24;

/// Mesh density parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct MeshSize {
    /// Grids around a cabin ring (multiple of 24); the boom has half as many.
    pub n_ring: usize,
    /// Station intervals per 0.5 m cabin frame bay.
    pub n_sub_cabin: usize,
    /// Station intervals per 0.55 m boom frame bay.
    pub n_sub_boom: usize,
    /// Shell intervals across the floor.
    pub n_floor: usize,
}

const MAX_SUBDIVISIONS: usize = 200;
const MAX_RING_MULTIPLES: usize = 200;

impl MeshSize {
    /// Mesh whose node count is closest to `n_nodes_target` with near-square shells.
    /// Targets below the coarsest mesh (about 1,000 nodes) give the coarsest mesh.
    pub(crate) fn for_target(n_nodes_target: usize) -> Self {
        let target = n_nodes_target.max(1) as f64;
        let cabin_perimeter_m = geometry::perimeter_m(&geometry::section(3.0), 240);
        let boom_perimeter_m = geometry::perimeter_m(&geometry::section(9.25), 240);
        let mut candidates = Vec::new();
        // Rings beyond the square-shell size of the target cannot help: bound the search.
        let n_ring_max = {
            let h_m = (60.0 / target).sqrt();
            let n = (cabin_perimeter_m / h_m / RING_MULTIPLE as f64).ceil() as usize + 2;
            n.clamp(2, MAX_RING_MULTIPLES)
        };
        for m in 1..=n_ring_max {
            let n_ring = m * RING_MULTIPLE;
            let n_floor = floor_intervals(n_ring, cabin_perimeter_m);
            for n_sub_cabin in 1..=MAX_SUBDIVISIONS {
                for n_sub_boom in 1..=MAX_SUBDIVISIONS {
                    let size = MeshSize { n_ring, n_sub_cabin, n_sub_boom, n_floor };
                    let n = size.n_nodes() as f64;
                    if n > 1.5 * target && n_sub_boom > 1 {
                        break;
                    }
                    let count_error = (n / target).ln().abs();
                    let h_ring_cabin = cabin_perimeter_m / n_ring as f64;
                    let h_ring_boom = boom_perimeter_m / (n_ring / 2) as f64;
                    let aspect_cabin = (geometry::CABIN_FRAME_PITCH_M / n_sub_cabin as f64) / h_ring_cabin;
                    let aspect_boom = (geometry::BOOM_FRAME_PITCH_M / n_sub_boom as f64) / h_ring_boom;
                    let shape = aspect_cabin.ln().powi(2) + aspect_boom.ln().powi(2);
                    candidates.push((count_error, shape, size));
                }
            }
        }
        let best_error = candidates.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
        let allowed = best_error.max(0.05_f64.ln_1p());
        let mut best: Option<(f64, f64, MeshSize)> = None;
        for c in candidates.into_iter().filter(|c| c.0 <= allowed) {
            let better = match &best {
                None => true,
                Some(b) => c.1 + c.0 < b.1 + b.0,
            };
            if better {
                best = Some(c);
            }
        }
        // `candidates` always holds the coarsest mesh, so `best` is set.
        best.map(|b| b.2).unwrap_or(MeshSize { n_ring: RING_MULTIPLE, n_sub_cabin: 1, n_sub_boom: 1, n_floor: 2 })
    }

    /// Stations from the nose to the boom joint (full rings).
    pub(crate) fn n_cabin_stations(&self) -> usize {
        N_CABIN_BAYS * self.n_sub_cabin + 1
    }

    /// Stations aft of the boom joint (half rings).
    pub(crate) fn n_boom_stations(&self) -> usize {
        N_BOOM_BAYS * self.n_sub_boom
    }

    /// Stations carrying the floor.
    pub(crate) fn n_floor_stations(&self) -> usize {
        (FLOOR_LAST_FRAME - FLOOR_FIRST_FRAME) * self.n_sub_cabin + 1
    }

    /// Total grid count of the deck.
    pub(crate) fn n_nodes(&self) -> usize {
        self.n_cabin_stations() * self.n_ring
            + self.n_boom_stations() * (self.n_ring / 2)
            + self.n_floor_stations() * (self.n_floor - 1)
            + N_SPECIAL_GRIDS
    }
}

/// Floor intervals across, matching the cabin ring spacing (at least 2).
fn floor_intervals(n_ring: usize, cabin_perimeter_m: f64) -> usize {
    let section = geometry::section(3.0);
    let (y_edge, _) = geometry::ring_point(&section, geometry::FLOOR_EDGE_THETA_RAD);
    let width_m = 2.0 * y_edge;
    let h_m = cabin_perimeter_m / n_ring as f64;
    ((width_m / h_m).round() as usize).max(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_hit_targets_within_ten_percent() {
        for target in [2_000usize, 5_000, 10_000, 30_000, 60_000] {
            let size = MeshSize::for_target(target);
            let n = size.n_nodes() as f64;
            assert!((n / target as f64 - 1.0).abs() < 0.10, "target {target}: {size:?} gives {n}");
            assert_eq!(size.n_ring % RING_MULTIPLE, 0);
        }
    }

    #[test]
    fn tiny_target_gives_the_coarsest_mesh() {
        let size = MeshSize::for_target(0);
        assert_eq!(size.n_ring, RING_MULTIPLE);
        assert_eq!((size.n_sub_cabin, size.n_sub_boom), (1, 1));
    }

    #[test]
    fn search_is_deterministic() {
        assert_eq!(MeshSize::for_target(30_000), MeshSize::for_target(30_000));
    }
}
