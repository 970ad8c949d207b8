//! Raw cards to typed cards, inserted into the [`Deck`] with id-space checks.

use std::collections::BTreeMap;
use std::collections::btree_map::Entry;
use std::path::PathBuf;

use crate::nastran::cards::*;
use crate::nastran::deck::{Deck, Element, Property, Unsupported, Warning};
use crate::nastran::field::{Fields, RawCard};
use crate::nastran::{Error, MAX_ERRORS};

/// A parsed card, before insertion.
enum Parsed {
    Grid(Grid),
    Coord(Cord2),
    Element(Element),
    Properties(Vec<Property>),
    Material(Mat1, Option<String>),
    Mass(Conm2),
    Rigid(Rigid),
    Spc(Spc),
    Spc1(Spc1),
    Eigrl(Eigrl),
    Param(Param),
    Unsupported,
}

fn parse(f: &Fields<'_>) -> Result<Parsed, Error> {
    use Parsed as P;
    Ok(match f.card.name.as_str() {
        "GRID" => P::Grid(Grid::parse(f)?),
        "CORD2R" => P::Coord(Cord2::parse(f, CoordKind::Rectangular)?),
        "CORD2C" => P::Coord(Cord2::parse(f, CoordKind::Cylindrical)?),
        "CORD2S" => P::Coord(Cord2::parse(f, CoordKind::Spherical)?),
        "CROD" => P::Element(Element::Crod(Crod::parse(f)?)),
        "CONROD" => P::Element(Element::Conrod(Conrod::parse(f)?)),
        "CBAR" => P::Element(Element::Cbar(Cbar::parse(f)?)),
        "CBEAM" => P::Element(Element::Cbeam(Cbeam::parse(f)?)),
        "CQUAD4" => P::Element(Element::Cquad4(Cquad4::parse(f)?)),
        "CTRIA3" => P::Element(Element::Ctria3(Ctria3::parse(f)?)),
        "CHEXA" => P::Element(Element::Chexa(Chexa::parse(f)?)),
        "CPENTA" => P::Element(Element::Cpenta(Cpenta::parse(f)?)),
        "CTETRA" => P::Element(Element::Ctetra(Ctetra::parse(f)?)),
        "CELAS1" => P::Element(Element::Celas1(Celas1::parse(f)?)),
        "CELAS2" => P::Element(Element::Celas2(Celas2::parse(f)?)),
        "PROD" => P::Properties(vec![Property::Prod(Prod::parse(f)?)]),
        "PBAR" => P::Properties(vec![Property::Pbar(Pbar::parse(f)?)]),
        "PBARL" => P::Properties(vec![Property::Pbarl(Pbarl::parse(f)?)]),
        "PBEAM" => P::Properties(vec![Property::Pbeam(Pbeam::parse(f)?)]),
        "PSHELL" => P::Properties(vec![Property::Pshell(Pshell::parse(f)?)]),
        "PSOLID" => P::Properties(vec![Property::Psolid(Psolid::parse(f)?)]),
        "PELAS" => P::Properties(Pelas::parse(f)?.into_iter().map(Property::Pelas).collect()),
        "MAT1" => {
            let (m, w) = Mat1::parse(f)?;
            P::Material(m, w)
        }
        "CONM2" => P::Mass(Conm2::parse(f)?),
        "RBE2" => P::Rigid(Rigid::Rbe2(Rbe2::parse(f)?)),
        "RBE3" => P::Rigid(Rigid::Rbe3(Rbe3::parse(f)?)),
        "SPC" => P::Spc(Spc::parse(f)?),
        "SPC1" => P::Spc1(Spc1::parse(f)?),
        "EIGRL" => P::Eigrl(Eigrl::parse(f)?),
        "PARAM" => P::Param(Param::parse(f)?),
        _ => P::Unsupported,
    })
}

/// Builds a [`Deck`] card by card, collecting errors.
#[derive(Default)]
pub(crate) struct DeckBuilder {
    pub deck: Deck,
    pub errors: Vec<Error>,
    pub truncated: bool,
}

impl DeckBuilder {
    pub fn path(&self, file: FileId) -> PathBuf {
        self.deck.files.get(file.0 as usize).cloned().unwrap_or_default()
    }

    /// Whether the error limit is reached.
    pub fn full(&self) -> bool {
        self.truncated
    }

    pub fn error(&mut self, e: Error) {
        if self.errors.len() >= MAX_ERRORS {
            self.truncated = true;
        } else {
            self.errors.push(e);
            if self.errors.len() >= MAX_ERRORS {
                self.truncated = true;
            }
        }
    }

    fn duplicate(&self, card: &RawCard, id: u32, space: &'static str, first: Loc) -> Error {
        Error::Duplicate {
            file: self.path(card.file),
            line: card.line,
            card: card.name.clone(),
            id,
            space,
            first: self.deck.describe(first),
        }
    }

    /// Parses and inserts one card.
    pub fn add(&mut self, card: &RawCard) {
        let parsed = {
            let Some(path) = self.deck.files.get(card.file.0 as usize) else { return };
            parse(&Fields::new(card, path))
        };
        match parsed {
            Ok(p) => self.insert(card, p),
            Err(e) => self.error(e),
        }
    }

    fn insert(&mut self, card: &RawCard, parsed: Parsed) {
        let d = &mut self.deck;
        let dup: Option<(u32, &'static str, Loc)> = match parsed {
            Parsed::Grid(g) => insert_unique(&mut d.grids, g.id, g, |g| g.loc).map(|l| (card_id(card), "grid", l)),
            Parsed::Coord(c) => {
                insert_unique(&mut d.coords, c.cid, c, |c| c.loc).map(|l| (card_id(card), "coordinate system", l))
            }
            Parsed::Element(e) => {
                let eid = e.eid();
                match element_space_loc(d, eid) {
                    Some(l) => Some((eid, "element", l)),
                    None => insert_unique(&mut d.elements, eid, e, Element::loc).map(|l| (eid, "element", l)),
                }
            }
            Parsed::Mass(m) => {
                let eid = m.eid;
                match element_space_loc(d, eid) {
                    Some(l) => Some((eid, "element", l)),
                    None => insert_unique(&mut d.masses, eid, m, |m| m.loc).map(|l| (eid, "element", l)),
                }
            }
            Parsed::Rigid(r) => {
                let eid = r.eid();
                match element_space_loc(d, eid) {
                    Some(l) => Some((eid, "element", l)),
                    None => insert_unique(&mut d.rigids, eid, r, Rigid::loc).map(|l| (eid, "element", l)),
                }
            }
            Parsed::Properties(ps) => {
                let mut dup = None;
                for p in ps {
                    let pid = p.pid();
                    if let Some(l) = insert_unique(&mut d.properties, pid, p, Property::loc) {
                        dup = Some((pid, "property", l));
                    }
                }
                dup
            }
            Parsed::Material(m, w) => {
                if let Some(w) = w {
                    d.warnings.push(Warning { loc: m.loc, card: "MAT1".into(), message: w });
                }
                insert_unique(&mut d.materials, m.mid, m, |m| m.loc).map(|l| (card_id(card), "material", l))
            }
            Parsed::Eigrl(e) => {
                insert_unique(&mut d.eigrls, e.sid, e, |e| e.loc).map(|l| (card_id(card), "EIGRL set", l))
            }
            Parsed::Spc(s) => {
                d.spcs.push(s);
                None
            }
            Parsed::Spc1(s) => {
                d.spc1s.push(s);
                None
            }
            Parsed::Param(p) => {
                let loc = p.loc;
                if let Some(old) = d.params.insert(p.name.clone(), p) {
                    let message = format!(
                        "PARAM {} given again (first at {}); the last one is used",
                        old.name,
                        d.describe(old.loc)
                    );
                    d.warnings.push(Warning { loc, card: "PARAM".into(), message });
                }
                None
            }
            Parsed::Unsupported => {
                let structural = crate::nastran::is_structural(&card.name);
                d.unsupported.entry(card.name.clone()).and_modify(|u| u.count += 1).or_insert(Unsupported {
                    count: 1,
                    first: card.loc(),
                    structural,
                });
                None
            }
        };
        if let Some((id, space, first)) = dup {
            let e = self.duplicate(card, id, space, first);
            self.error(e);
        }
    }
}

/// The first id field of a card, for duplicate messages (0 if unreadable).
fn card_id(card: &RawCard) -> u32 {
    card.fields.get(1).and_then(|f| card.text[f.start as usize..f.end as usize].parse().ok()).unwrap_or(0)
}

/// Inserts unless the id is taken; returns the location of the existing card if it is.
fn insert_unique<T>(map: &mut BTreeMap<u32, T>, id: u32, value: T, loc: impl Fn(&T) -> Loc) -> Option<Loc> {
    match map.entry(id) {
        Entry::Occupied(e) => Some(loc(e.get())),
        Entry::Vacant(e) => {
            e.insert(value);
            None
        }
    }
}

/// Location of a card already using element id `eid` in another map of the element space.
fn element_space_loc(d: &Deck, eid: u32) -> Option<Loc> {
    d.elements
        .get(&eid)
        .map(Element::loc)
        .or_else(|| d.masses.get(&eid).map(|m| m.loc))
        .or_else(|| d.rigids.get(&eid).map(Rigid::loc))
}
