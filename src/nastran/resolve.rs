//! Coordinate systems and grid positions in the basic frame.
//!
//! Each CORD2R/C/S is defined by points A, B, C given in its reference system RID (which may
//! itself be defined relative to another system; chains are followed to the basic system 0,
//! and a circular chain is an error). With `A`, `B`, `C` converted to basic:
//!
//! $$ e_z = \frac{B - A}{|B - A|}, \quad e_y = \frac{e_z \times (C - A)}{|e_z \times (C - A)|},
//!    \quad e_x = e_y \times e_z, \quad R = [e_x\ e_y\ e_z] $$
//!
//! so a point with rectangular local coordinates `x_l` is at `x_b = A + R x_l` (R's columns
//! are the local axes in basic). Curvilinear coordinates are first converted to rectangular
//! local ones (angles in degrees): cylindrical `(r, θ, z) → (r cos θ, r sin θ, z)`,
//! spherical `(r, θ, φ) → (r sin θ cos φ, r sin θ sin φ, r cos θ)`.
//!
//! The displacement frame of a grid with output system CD is the local frame of CD *at the
//! grid's position*: `R` for a rectangular CD; `R [e_r e_θ e_z]` for cylindrical, with
//! `e_r = (cos θ, sin θ, 0)`, `e_θ = (−sin θ, cos θ, 0)`; `R [e_r e_θ e_φ]` for spherical,
//! with `e_r = (sin θ cos φ, sin θ sin φ, cos θ)`, `e_θ = (cos θ cos φ, cos θ sin φ, −sin θ)`,
//! `e_φ = (−sin φ, cos φ, 0)`. On the axis (r = 0) the angles are taken as 0, as NASTRAN
//! does. A displacement vector `u_cd` in that frame is `u_b = T u_cd` in basic.

use std::collections::BTreeMap;

use crate::nastran::cards::{CoordKind, Cord2};
use crate::nastran::{Coord, Deck, Error, Errors};
use crate::numeric::vec3::{IDENTITY, Mat3, cross, mat_mul, mat_vec, norm, scale, sub};

/// A resolved coordinate system: origin and axes in the basic frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoordSystem {
    /// Rectangular, cylindrical or spherical.
    pub kind: CoordKind,
    /// Origin A in basic.
    pub origin: [f64; 3],
    /// Columns are the local axes e_x, e_y, e_z in basic.
    pub rotation: Mat3,
}

/// Position and displacement frame of a grid in the basic system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridGeometry {
    /// Position in basic.
    pub position: [f64; 3],
    /// Displacement coordinate system id (CD) as written.
    pub cd: u32,
    /// Displacement frame T (columns = the CD directions at the grid, in basic):
    /// `u_basic = T u_cd`.
    pub displacement_frame: Mat3,
}

/// All coordinate systems and grids resolved to basic.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Geometry {
    /// Coordinate systems by id (the basic system 0 is not stored).
    pub coords: BTreeMap<u32, CoordSystem>,
    /// Grids by id.
    pub grids: BTreeMap<u32, GridGeometry>,
}

/// Columns `a`, `b`, `c`.
fn columns(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> Mat3 {
    [[a[0], b[0], c[0]], [a[1], b[1], c[1]], [a[2], b[2], c[2]]]
}

impl CoordSystem {
    /// The basic system.
    pub const BASIC: CoordSystem = CoordSystem { kind: CoordKind::Rectangular, origin: [0.0; 3], rotation: IDENTITY };

    /// Rectangular local coordinates of a point given in this system's own coordinates.
    pub fn to_rectangular(&self, x: [f64; 3]) -> [f64; 3] {
        match self.kind {
            CoordKind::Rectangular => x,
            CoordKind::Cylindrical => {
                let t = x[1].to_radians();
                [x[0] * t.cos(), x[0] * t.sin(), x[2]]
            }
            CoordKind::Spherical => {
                let (t, p) = (x[1].to_radians(), x[2].to_radians());
                [x[0] * t.sin() * p.cos(), x[0] * t.sin() * p.sin(), x[0] * t.cos()]
            }
        }
    }

    /// Basic coordinates of a point given in this system (angles in degrees).
    pub fn to_basic(&self, x: [f64; 3]) -> [f64; 3] {
        let r = mat_vec(&self.rotation, self.to_rectangular(x));
        [self.origin[0] + r[0], self.origin[1] + r[1], self.origin[2] + r[2]]
    }

    /// The local displacement frame at a basic point (see the module docs).
    pub fn frame_at(&self, basic: [f64; 3]) -> Mat3 {
        let d = sub(basic, self.origin);
        // Local rectangular coordinates: R^T d.
        let l: [f64; 3] = std::array::from_fn(|j| (0..3).map(|i| self.rotation[i][j] * d[i]).sum());
        let local = match self.kind {
            CoordKind::Rectangular => return self.rotation,
            CoordKind::Cylindrical => {
                let t = if l[0] == 0.0 && l[1] == 0.0 { 0.0 } else { l[1].atan2(l[0]) };
                columns([t.cos(), t.sin(), 0.0], [-t.sin(), t.cos(), 0.0], [0.0, 0.0, 1.0])
            }
            CoordKind::Spherical => {
                let r = norm(l);
                let t = if r == 0.0 { 0.0 } else { (l[2] / r).clamp(-1.0, 1.0).acos() };
                let p = if l[0] == 0.0 && l[1] == 0.0 { 0.0 } else { l[1].atan2(l[0]) };
                columns(
                    [t.sin() * p.cos(), t.sin() * p.sin(), t.cos()],
                    [t.cos() * p.cos(), t.cos() * p.sin(), -t.sin()],
                    [-p.sin(), p.cos(), 0.0],
                )
            }
        };
        mat_mul(&self.rotation, &local)
    }

    /// Builds a system from a CORD2 card whose reference system is `reference`.
    /// `Err` with a message when the points are degenerate.
    pub fn from_cord2(card: &Cord2, reference: &CoordSystem) -> Result<CoordSystem, String> {
        let (a, b, c) = (reference.to_basic(card.a), reference.to_basic(card.b), reference.to_basic(card.c));
        let z = sub(b, a);
        let lz = norm(z);
        if lz.is_nan() || lz <= 0.0 || !lz.is_finite() {
            return Err("points A and B coincide (no z axis)".into());
        }
        let ez = scale(z, 1.0 / lz);
        let v = sub(c, a);
        let y = cross(ez, v);
        let ly = norm(y);
        if ly.is_nan() || ly <= 1e-12 * norm(v) || !ly.is_finite() {
            return Err("point C lies on the z axis through A and B (no x-z plane)".into());
        }
        let ey = scale(y, 1.0 / ly);
        let ex = cross(ey, ez);
        Ok(CoordSystem { kind: card.kind, origin: a, rotation: columns(ex, ey, ez) })
    }
}

/// The CORD2R/C/S card of a coordinate system entry.
fn cord2(c: &Coord) -> &Cord2 {
    match c {
        Coord::Cord2(c) => c,
    }
}

fn reference_error(deck: &Deck, card: &Cord2, message: String) -> Error {
    Error::Reference {
        file: deck.files.get(card.loc.file.0 as usize).cloned().unwrap_or_default(),
        line: card.loc.line,
        card: card.kind.card_name().to_string(),
        id: card.cid,
        message,
    }
}

/// Resolves every coordinate system to basic.
///
/// # Errors
/// Missing reference systems, circular references, degenerate definitions (all collected).
pub fn resolve_coords(deck: &Deck) -> Result<BTreeMap<u32, CoordSystem>, Errors> {
    let mut done: BTreeMap<u32, CoordSystem> = BTreeMap::new();
    let mut failed: std::collections::BTreeSet<u32> = Default::default();
    let mut errors = Vec::new();
    for &cid in deck.coords.keys() {
        if done.contains_key(&cid) || failed.contains(&cid) {
            continue;
        }
        // Walk the RID chain down to a known system.
        let mut chain = Vec::new();
        let mut cur = cid;
        let base = loop {
            if cur == 0 {
                break Ok(CoordSystem::BASIC);
            }
            if let Some(s) = done.get(&cur) {
                break Ok(*s);
            }
            if failed.contains(&cur) {
                break Err(format!("references coordinate system {cur}, which could not be resolved"));
            }
            if chain.contains(&cur) {
                let ids: Vec<String> = chain.iter().map(u32::to_string).chain([cur.to_string()]).collect();
                break Err(format!("circular coordinate system references: {}", ids.join(" -> ")));
            }
            let Some(card) = deck.coords.get(&cur).map(cord2) else {
                break Err(format!("reference system RID {cur} is not defined"));
            };
            chain.push(cur);
            cur = card.rid;
        };
        match base {
            Ok(mut reference) => {
                for &id in chain.iter().rev() {
                    let card = cord2(&deck.coords[&id]);
                    match CoordSystem::from_cord2(card, &reference) {
                        Ok(s) => {
                            done.insert(id, s);
                            reference = s;
                        }
                        Err(m) => {
                            errors.push(reference_error(deck, card, m));
                            failed.extend(chain.iter().copied());
                            break;
                        }
                    }
                }
            }
            Err(m) => {
                errors.push(reference_error(deck, cord2(&deck.coords[&cid]), m));
                failed.extend(chain.iter().copied());
            }
        }
    }
    if errors.is_empty() { Ok(done) } else { Err(Errors { errors, truncated: false }) }
}

/// Resolves coordinate systems, then every GRID's basic position and displacement frame.
///
/// # Errors
/// Coordinate system errors, and grids whose CP or CD is not defined.
pub fn resolve_geometry(deck: &Deck) -> Result<Geometry, Errors> {
    let coords = resolve_coords(deck)?;
    let mut grids = BTreeMap::new();
    let mut errors = Vec::new();
    let system = |id: u32| if id == 0 { Some(&CoordSystem::BASIC) } else { coords.get(&id) };
    for g in deck.grids.values() {
        let (Some(cp), Some(cd)) = (system(g.cp), system(g.cd)) else {
            let (field, id) = if system(g.cp).is_none() { ("CP", g.cp) } else { ("CD", g.cd) };
            errors.push(Error::Reference {
                file: deck.files.get(g.loc.file.0 as usize).cloned().unwrap_or_default(),
                line: g.loc.line,
                card: "GRID".into(),
                id: g.id,
                message: format!("{field} = {id}: coordinate system not defined"),
            });
            continue;
        };
        let position = cp.to_basic(g.x);
        grids.insert(g.id, GridGeometry { position, cd: g.cd, displacement_frame: cd.frame_at(position) });
    }
    if errors.is_empty() { Ok(Geometry { coords, grids }) } else { Err(Errors { errors, truncated: false }) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nastran::parse_deck_str;

    fn close(a: [f64; 3], b: [f64; 3]) {
        assert!((0..3).all(|i| (a[i] - b[i]).abs() < 1e-12), "{a:?} != {b:?}");
    }

    fn col(m: &Mat3, j: usize) -> [f64; 3] {
        [m[0][j], m[1][j], m[2][j]]
    }

    #[test]
    fn chain_of_systems() {
        // 1: rectangular, origin (1,0,0), rotated 90° about z (x1 = basic y).
        // 2: cylindrical defined in 1, origin at 1's (0,0,1).
        // 3: spherical defined in 2 with points given in cylindrical coordinates.
        let text = "CORD2R,1,,1.,0.,0.,1.,0.,1.\n,1.,1.,0.\n\
                    CORD2C,2,1,0.,0.,1.,0.,0.,2.\n,1.,0.,1.\n\
                    CORD2S,3,2,0.,0.,0.,0.,0.,1.\n,1.,90.,0.\n\
                    GRID,1,1,1.,2.,3.\nGRID,2,2,2.,90.,1.,2\nGRID,3,3,1.,90.,90.,3\n";
        let d = parse_deck_str(text, "c.bdf").unwrap();
        let g = resolve_geometry(&d).unwrap();
        // Grid 1: local (1,2,3) in system 1 -> basic (1 - 2, 1, 3).
        close(g.grids[&1].position, [-1.0, 1.0, 3.0]);
        // Grid 2: r = 2, θ = 90° in 2 (axes of 1, origin 1's (0,0,1)) -> local1 (0,2,2)
        // -> basic (1 - 2, 0, 2).
        close(g.grids[&2].position, [-1.0, 0.0, 2.0]);
        // Its CD = 2 frame: e_r along local1 y = basic -x, e_θ along local1 -x = basic -y.
        let t = g.grids[&2].displacement_frame;
        close(col(&t, 0), [-1.0, 0.0, 0.0]);
        close(col(&t, 1), [0.0, -1.0, 0.0]);
        close(col(&t, 2), [0.0, 0.0, 1.0]);
        // System 3: origin = 2's origin, z = 2's z, x towards cylindrical (1, 90°, 0) of 2
        // = local1 y = basic -x.
        let s3 = g.coords[&3];
        close(s3.origin, [1.0, 0.0, 1.0]);
        close(col(&s3.rotation, 0), [-1.0, 0.0, 0.0]);
        // Grid 3: r = 1, θ = 90° (from z), φ = 90° -> local3 y = basic -y.
        close(g.grids[&3].position, [1.0, -1.0, 1.0]);
        // Spherical frame there: e_r = -y, e_θ = -z (θ = 90°), e_φ = +x... check e_r.
        close(col(&g.grids[&3].displacement_frame, 0), [0.0, -1.0, 0.0]);
        close(col(&g.grids[&3].displacement_frame, 1), [0.0, 0.0, -1.0]);
    }

    #[test]
    fn frames_are_orthonormal() {
        let d = parse_deck_str("CORD2S,1,,1.,2.,3.,1.5,2.5,4.\n,3.,1.,1.\nGRID,1,,5.,-2.,7.,1\n", "c.bdf").unwrap();
        let g = resolve_geometry(&d).unwrap();
        let t = g.grids[&1].displacement_frame;
        for i in 0..3 {
            for j in 0..3 {
                let dot: f64 = (0..3).map(|k| t[k][i] * t[k][j]).sum();
                assert!((dot - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
        // e_r points from the origin to the grid.
        let p = g.grids[&1].position;
        let r = sub(p, g.coords[&1].origin);
        let n = norm(r);
        close(col(&t, 0), scale(r, 1.0 / n));
    }

    #[test]
    fn cycles_missing_and_degenerate() {
        let d = parse_deck_str(
            "CORD2R,1,2,,,,,,1.\n,1.\nCORD2R,2,1,,,,,,1.\n,1.\nCORD2R,3,9,,,,,,1.\n,1.\nCORD2R,4\n",
            "c.bdf",
        )
        .unwrap();
        let e = resolve_coords(&d).unwrap_err().to_string();
        assert!(e.contains("c.bdf:1: CORD2R 1: circular coordinate system references: 1 -> 2 -> 1"), "{e}");
        assert!(e.contains("c.bdf:5: CORD2R 3: reference system RID 9 is not defined"), "{e}");
        assert!(e.contains("c.bdf:7: CORD2R 4: points A and B coincide"), "{e}");
        let d = parse_deck_str("CORD2R,1,,,,,,,1.\n,,,2.\n", "c.bdf").unwrap();
        assert!(resolve_coords(&d).unwrap_err().to_string().contains("point C lies on the z axis"));
        let d = parse_deck_str("GRID,1,5\n", "c.bdf").unwrap();
        assert!(
            resolve_geometry(&d)
                .unwrap_err()
                .to_string()
                .contains("c.bdf:1: GRID 1: CP = 5: coordinate system not defined")
        );
    }
}
