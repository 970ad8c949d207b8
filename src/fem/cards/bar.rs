//! CBAR (PBAR, PBARL) and CBEAM (PBEAM, PBEAML) → the beam kernel ([`crate::fem::element::bar`]).
//!
//! - PBARL sections come from the reader's section formulas (no shear flexibility).
//! - CBEAM uses the average of the end-A and end-B PBEAM (PBEAML) sections (exact for constant
//!   sections, a warning otherwise); warping scalar points SA/SB are ignored (warning).
//! - Orientation: G0, or X1–X3 in the displacement system of GA (OFFT first letter `G`) or in
//!   basic (`B`); offsets in the grids' displacement systems (`G`), basic (`B`) or the element
//!   system (`O`).

use super::{FeCard, Resolver};
use crate::fem::element::bar::{BeamGeometry, BeamSection};
use crate::fem::error::{Error, Result};
use crate::fem::model::ElementKind;
use crate::nastran::Property;
use crate::nastran::cards::{Cbar, Cbeam, Components, Orientation, Pbar, Pbarl, Pbeam, Pbeaml, SectionProperties};
use crate::numeric::vec3::{Vec3, cross, mat_vec, scale, sub, unit};

impl FeCard for Cbar {
    fn resolve(&self, cx: &mut Resolver<'_>) -> Result<()> {
        let (card, id, loc) = ("CBAR", self.eid, self.loc);
        let grids = cx.grids(card, id, loc, &self.nodes)?;
        let (section, material) = match cx.property(card, id, loc, self.pid)? {
            Property::Pbar(p) => (
                BeamSection {
                    area_m2: p.a,
                    i1_m4: p.i1,
                    i2_m4: p.i2,
                    i12_m4: p.i12,
                    torsion_m4: p.j,
                    nsm_kg_per_m: p.nsm,
                    k1_nd: p.k1,
                    k2_nd: p.k2,
                },
                cx.material("PBAR", p.pid, p.loc, p.mid)?,
            ),
            Property::Pbarl(p) => {
                p.section.check().map_err(|what| Error::BadProperty {
                    card,
                    id,
                    at: cx.at(loc),
                    pid: p.pid,
                    problem: what,
                })?;
                (section_of(&p.section.properties(), p.nsm), cx.material("PBARL", p.pid, p.loc, p.mid)?)
            }
            p => return Err(cx.wrong_property(card, id, loc, p, "PBAR or PBARL")),
        };
        let geometry = beam_geometry(cx, card, id, &cx.at(loc), self.line(), &grids)?;
        cx.push(card, id, loc, grids, ElementKind::Beam { geometry, section, material });
        Ok(())
    }
}

impl FeCard for Cbeam {
    fn resolve(&self, cx: &mut Resolver<'_>) -> Result<()> {
        let (card, id, loc) = ("CBEAM", self.eid, self.loc);
        let grids = cx.grids(card, id, loc, &self.nodes)?;
        let p = match cx.property(card, id, loc, self.pid)? {
            Property::Pbeam(p) => p,
            Property::Pbeaml(p) => return self.resolve_pbeaml(cx, p, grids),
            p => return Err(cx.wrong_property(card, id, loc, p, "PBEAM or PBEAML")),
        };
        let (a, bb) = (&p.end_a, p.end_b());
        if !p.is_constant_section() {
            let m = format!(
                "CBEAM {id} ({}): tapered PBEAM {} uses the average of the end-A and end-B sections",
                cx.at(loc),
                p.pid
            );
            cx.warnings.push(m);
        }
        if self.sa.is_some() || self.sb.is_some() {
            let m = format!("CBEAM {id} ({}): warping scalar points SA/SB are ignored", cx.at(loc));
            cx.warnings.push(m);
        }
        let avg = |x: f64, y: f64| 0.5 * (x + y);
        let k = |v: f64| (v > 0.0).then_some(v);
        let section = BeamSection {
            area_m2: avg(a.a, bb.a),
            i1_m4: avg(a.i1, bb.i1),
            i2_m4: avg(a.i2, bb.i2),
            i12_m4: avg(a.i12, bb.i12),
            torsion_m4: avg(a.j, bb.j),
            nsm_kg_per_m: avg(a.nsm, bb.nsm),
            k1_nd: k(p.k[0]),
            k2_nd: k(p.k[1]),
        };
        let material = cx.material("PBEAM", p.pid, p.loc, p.mid)?;
        let geometry = beam_geometry(cx, card, id, &cx.at(loc), self.line(), &grids)?;
        cx.push(card, id, loc, grids, ElementKind::Beam { geometry, section, material });
        Ok(())
    }
}

impl Cbeam {
    /// CBEAM with a PBEAML: the average of the end-A and end-B section properties (the
    /// reader's section formulas), as for a tapered PBEAM.
    fn resolve_pbeaml(&self, cx: &mut Resolver<'_>, p: &Pbeaml, grids: Vec<usize>) -> Result<()> {
        let (card, id, loc) = ("CBEAM", self.eid, self.loc);
        let (a, b) = (p.end_a.section.properties(), p.end_b().section.properties());
        if p.stations.iter().any(|s| s.section != p.end_a.section || s.nsm != p.end_a.nsm) {
            let m = format!(
                "CBEAM {id} ({}): tapered PBEAML {} uses the average of the end-A and end-B sections",
                cx.at(loc),
                p.pid
            );
            cx.warnings.push(m);
        }
        let avg = |x: f64, y: f64| 0.5 * (x + y);
        let props = SectionProperties {
            a: avg(a.a, b.a),
            i1: avg(a.i1, b.i1),
            i2: avg(a.i2, b.i2),
            i12: avg(a.i12, b.i12),
            j: avg(a.j, b.j),
        };
        let section = section_of(&props, avg(p.end_a.nsm, p.end_b().nsm));
        let material = cx.material("PBEAML", p.pid, p.loc, p.mid)?;
        let geometry = beam_geometry(cx, card, id, &cx.at(loc), self.line(), &grids)?;
        cx.push(card, id, loc, grids, ElementKind::Beam { geometry, section, material });
        Ok(())
    }
}

impl FeCard for Pbeaml {}
impl FeCard for Pbar {}
impl FeCard for Pbarl {}
impl FeCard for Pbeam {}

/// A beam section from derived section properties (no shear flexibility).
pub(crate) fn section_of(s: &SectionProperties, nsm: f64) -> BeamSection {
    BeamSection {
        area_m2: s.a,
        i1_m4: s.i1,
        i2_m4: s.i2,
        i12_m4: s.i12,
        torsion_m4: s.j,
        nsm_kg_per_m: nsm,
        k1_nd: None,
        k2_nd: None,
    }
}

/// The geometric fields shared by CBAR and CBEAM.
pub(crate) struct LineFields<'a> {
    orientation: &'a Orientation,
    offt: &'a str,
    offsets: [[f64; 3]; 2],
    pins: [Components; 2],
}

trait Line {
    fn line(&self) -> LineFields<'_>;
}

/// [`Line`] for the line elements (same field names on CBAR and CBEAM).
macro_rules! line_fields {
    ($($t:ty),+) => {
        $(
            impl Line for $t {
                fn line(&self) -> LineFields<'_> {
                    LineFields {
                        orientation: &self.orientation,
                        offt: &self.offt,
                        offsets: [self.wa, self.wb],
                        pins: [self.pa, self.pb],
                    }
                }
            }
        )+
    };
}

line_fields!(Cbar, Cbeam);

/// Orientation vector, offsets (basic) and pin flags of a CBAR/CBEAM.
fn beam_geometry(
    cx: &Resolver<'_>,
    card: &'static str,
    id: u32,
    at: &str,
    line: LineFields<'_>,
    grids: &[usize],
) -> Result<BeamGeometry> {
    let (positions, frames) = (&cx.positions, &cx.frames);
    let (ga, gb) = (grids[0], grids[1]);
    let offt = line.offt;
    let letters: Vec<char> = offt.chars().collect();
    let letter = |i: usize| letters.get(i).copied().unwrap_or('G');
    let v = match line.orientation {
        Orientation::Grid(g0) => {
            let g0 = *cx.index.get(g0).ok_or_else(|| Error::MissingGrid { card, id, at: at.to_string(), grid: *g0 })?;
            sub(positions[g0], positions[ga])
        }
        Orientation::Vector(x) => match letter(0) {
            'B' => *x,
            'G' => mat_vec(&frames[ga], *x),
            _ => {
                return Err(Error::Unsupported {
                    card,
                    id,
                    at: at.to_string(),
                    what: format!("OFFT {offt} (orientation in the element system)"),
                });
            }
        },
    };
    // Element axes from the grids, for offsets in the element system ('O').
    let axes = || -> Option<[Vec3; 3]> {
        let ex = unit(sub(positions[gb], positions[ga]))?;
        let ez = unit(cross(ex, v))?;
        Some([ex, cross(ez, ex), ez])
    };
    let w = line.offsets;
    let mut offsets = [[0.0; 3]; 2];
    for (end, g) in [ga, gb].into_iter().enumerate() {
        offsets[end] = match letter(end + 1) {
            'B' => w[end],
            'G' => mat_vec(&frames[g], w[end]),
            'O' => {
                let e = axes().ok_or(Error::Element {
                    card,
                    id,
                    at: at.to_string(),
                    source: crate::fem::element::GeometryError::Degenerate(
                        "element axes undefined for OFFT 'O' offsets",
                    ),
                })?;
                (0..3).fold([0.0; 3], |acc, k| crate::numeric::vec3::add(acc, scale(e[k], w[end][k])))
            }
            other => {
                return Err(Error::Unsupported { card, id, at: at.to_string(), what: format!("OFFT letter {other}") });
            }
        };
    }
    let pin = |c: Components| std::array::from_fn(|k| c.contains(k as u8 + 1));
    Ok(BeamGeometry {
        xa: positions[ga],
        xb: positions[gb],
        offset_a: offsets[0],
        offset_b: offsets[1],
        orientation: v,
        pin_a: pin(line.pins[0]),
        pin_b: pin(line.pins[1]),
    })
}
