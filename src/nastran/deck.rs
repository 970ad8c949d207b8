//! [`Deck`]: every supported card of a bulk-data deck, typed, keyed by id, as written.
//!
//! Id spaces follow NASTRAN: element ids are unique across elements, CONM2 masses and rigid
//! elements; property ids across all property cards; material ids across materials;
//! coordinate system ids across CORD2R/C/S; grid ids across GRID. A second card with a used
//! id is an error naming both places. SPC/SPC1 cards with the same SID form one set, so they
//! are kept as lists.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::nastran::cards::*;

/// An element card (elements share one id space with masses and rigid elements).
#[derive(Debug, Clone, PartialEq)]
pub enum Element {
    /// CROD.
    Crod(Crod),
    /// CONROD.
    Conrod(Conrod),
    /// CBAR.
    Cbar(Cbar),
    /// CBEAM.
    Cbeam(Cbeam),
    /// CQUAD4.
    Cquad4(Cquad4),
    /// CTRIA3.
    Ctria3(Ctria3),
    /// CHEXA (8 nodes).
    Chexa(Chexa),
    /// CPENTA (6 nodes).
    Cpenta(Cpenta),
    /// CTETRA (4 nodes).
    Ctetra(Ctetra),
    /// CELAS1.
    Celas1(Celas1),
    /// CELAS2.
    Celas2(Celas2),
}

/// A property card.
#[derive(Debug, Clone, PartialEq)]
pub enum Property {
    /// PROD.
    Prod(Prod),
    /// PBAR.
    Pbar(Pbar),
    /// PBARL.
    Pbarl(Pbarl),
    /// PBEAM.
    Pbeam(Pbeam),
    /// PSHELL.
    Pshell(Pshell),
    /// PSOLID.
    Psolid(Psolid),
    /// PELAS (one of the up to two properties of a PELAS card).
    Pelas(Pelas),
}

/// Case control settings of one level (global or one SUBCASE).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CaseSettings {
    /// `METHOD = n` (EIGRL set id).
    pub method: Option<u32>,
    /// `SPC = n` (SPC/SPC1 set id).
    pub spc: Option<u32>,
}

/// What the reader takes from the executive and case control sections.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CaseControl {
    /// `SOL` statement value as written (`103`, `SEMODES`), if any.
    pub sol: Option<String>,
    /// Settings above the first SUBCASE.
    pub global: CaseSettings,
    /// `SUBCASE id` blocks in order, with their own settings (not merged with `global`).
    pub subcases: Vec<(u32, CaseSettings)>,
}

impl CaseControl {
    /// The METHOD in effect for the first subcase (its own, else the global one).
    pub fn method(&self) -> Option<u32> {
        self.subcases.first().and_then(|(_, s)| s.method).or(self.global.method)
    }

    /// The SPC set in effect for the first subcase (its own, else the global one).
    pub fn spc(&self) -> Option<u32> {
        self.subcases.first().and_then(|(_, s)| s.spc).or(self.global.spc)
    }
}

/// An unsupported card name: how many there were and where the first one is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Unsupported {
    /// Number of cards with this name.
    pub count: usize,
    /// The first one.
    pub first: Loc,
    /// Whether the card changes stiffness, mass or constraints ([`crate::nastran::is_structural`]).
    pub structural: bool,
}

/// A non-fatal diagnostic.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// Where.
    pub loc: Loc,
    /// Card name (empty for lexer warnings).
    pub card: String,
    /// What.
    pub message: String,
}

/// A bulk-data deck: typed cards as written (defaults applied), keyed by id.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Deck {
    /// Files in read order (0 = main deck, then INCLUDEs); [`Loc::file`] indexes this.
    pub files: Vec<PathBuf>,
    /// Executive and case control information (METHOD, SPC, SOL).
    pub case_control: CaseControl,
    /// GRID cards by id.
    pub grids: BTreeMap<u32, Grid>,
    /// CORD2R/C/S cards by id.
    pub coords: BTreeMap<u32, Cord2>,
    /// Element cards by id.
    pub elements: BTreeMap<u32, Element>,
    /// Property cards by id.
    pub properties: BTreeMap<u32, Property>,
    /// MAT1 cards by id.
    pub materials: BTreeMap<u32, Mat1>,
    /// CONM2 cards by element id.
    pub masses: BTreeMap<u32, Conm2>,
    /// RBE2/RBE3 cards by element id.
    pub rigids: BTreeMap<u32, Rigid>,
    /// SPC cards in deck order.
    pub spcs: Vec<Spc>,
    /// SPC1 cards in deck order.
    pub spc1s: Vec<Spc1>,
    /// EIGRL cards by set id.
    pub eigrls: BTreeMap<u32, Eigrl>,
    /// PARAM cards by name (upper case).
    pub params: BTreeMap<String, Param>,
    /// Unsupported card names with counts.
    pub unsupported: BTreeMap<String, Unsupported>,
    /// Non-fatal diagnostics.
    pub warnings: Vec<Warning>,
    /// FNV-1a 64 hash of the bytes of all files in read order ([`crate::nastran::fnv1a64`]).
    pub content_hash: u64,
}

impl Element {
    /// Element id.
    pub fn eid(&self) -> u32 {
        match self {
            Element::Crod(e) => e.eid,
            Element::Conrod(e) => e.eid,
            Element::Cbar(e) => e.eid,
            Element::Cbeam(e) => e.eid,
            Element::Cquad4(e) => e.eid,
            Element::Ctria3(e) => e.eid,
            Element::Chexa(e) => e.eid,
            Element::Cpenta(e) => e.eid,
            Element::Ctetra(e) => e.eid,
            Element::Celas1(e) => e.eid,
            Element::Celas2(e) => e.eid,
        }
    }

    /// Card name.
    pub fn card_name(&self) -> &'static str {
        match self {
            Element::Crod(_) => "CROD",
            Element::Conrod(_) => "CONROD",
            Element::Cbar(_) => "CBAR",
            Element::Cbeam(_) => "CBEAM",
            Element::Cquad4(_) => "CQUAD4",
            Element::Ctria3(_) => "CTRIA3",
            Element::Chexa(_) => "CHEXA",
            Element::Cpenta(_) => "CPENTA",
            Element::Ctetra(_) => "CTETRA",
            Element::Celas1(_) => "CELAS1",
            Element::Celas2(_) => "CELAS2",
        }
    }

    /// Property id, if the element references one (CONROD and CELAS2 do not).
    pub fn pid(&self) -> Option<u32> {
        match self {
            Element::Crod(e) => Some(e.pid),
            Element::Cbar(e) => Some(e.pid),
            Element::Cbeam(e) => Some(e.pid),
            Element::Cquad4(e) => Some(e.pid),
            Element::Ctria3(e) => Some(e.pid),
            Element::Chexa(e) => Some(e.pid),
            Element::Cpenta(e) => Some(e.pid),
            Element::Ctetra(e) => Some(e.pid),
            Element::Celas1(e) => Some(e.pid),
            Element::Conrod(_) | Element::Celas2(_) => None,
        }
    }

    /// Grid (or scalar point) ids the element connects, in card order (grounded spring ends
    /// are left out).
    pub fn nodes(&self) -> Vec<u32> {
        match self {
            Element::Crod(e) => e.nodes.to_vec(),
            Element::Conrod(e) => e.nodes.to_vec(),
            Element::Cbar(e) => e.nodes.to_vec(),
            Element::Cbeam(e) => e.nodes.to_vec(),
            Element::Cquad4(e) => e.nodes.to_vec(),
            Element::Ctria3(e) => e.nodes.to_vec(),
            Element::Chexa(e) => e.nodes.to_vec(),
            Element::Cpenta(e) => e.nodes.to_vec(),
            Element::Ctetra(e) => e.nodes.to_vec(),
            Element::Celas1(e) => e.dofs.iter().flatten().map(|d| d.id).collect(),
            Element::Celas2(e) => e.dofs.iter().flatten().map(|d| d.id).collect(),
        }
    }

    /// Where the card starts.
    pub fn loc(&self) -> Loc {
        match self {
            Element::Crod(e) => e.loc,
            Element::Conrod(e) => e.loc,
            Element::Cbar(e) => e.loc,
            Element::Cbeam(e) => e.loc,
            Element::Cquad4(e) => e.loc,
            Element::Ctria3(e) => e.loc,
            Element::Chexa(e) => e.loc,
            Element::Cpenta(e) => e.loc,
            Element::Ctetra(e) => e.loc,
            Element::Celas1(e) => e.loc,
            Element::Celas2(e) => e.loc,
        }
    }
}

impl Property {
    /// Property id.
    pub fn pid(&self) -> u32 {
        match self {
            Property::Prod(p) => p.pid,
            Property::Pbar(p) => p.pid,
            Property::Pbarl(p) => p.pid,
            Property::Pbeam(p) => p.pid,
            Property::Pshell(p) => p.pid,
            Property::Psolid(p) => p.pid,
            Property::Pelas(p) => p.pid,
        }
    }

    /// Card name.
    pub fn card_name(&self) -> &'static str {
        match self {
            Property::Prod(_) => "PROD",
            Property::Pbar(_) => "PBAR",
            Property::Pbarl(_) => "PBARL",
            Property::Pbeam(_) => "PBEAM",
            Property::Pshell(_) => "PSHELL",
            Property::Psolid(_) => "PSOLID",
            Property::Pelas(_) => "PELAS",
        }
    }

    /// Where the card starts.
    pub fn loc(&self) -> Loc {
        match self {
            Property::Prod(p) => p.loc,
            Property::Pbar(p) => p.loc,
            Property::Pbarl(p) => p.loc,
            Property::Pbeam(p) => p.loc,
            Property::Pshell(p) => p.loc,
            Property::Psolid(p) => p.loc,
            Property::Pelas(p) => p.loc,
        }
    }
}

impl Deck {
    /// `file:line` text for a location.
    pub fn describe(&self, loc: Loc) -> String {
        let file = self.files.get(loc.file.0 as usize).map(|p| p.display().to_string()).unwrap_or_default();
        format!("{file}:{}", loc.line)
    }

    /// The METHOD in effect (first subcase's, else global).
    pub fn method(&self) -> Option<u32> {
        self.case_control.method()
    }

    /// `PARAM,WTMASS` (default 1.0; a non-real value falls back to 1.0 with a warning at read).
    pub fn wtmass(&self) -> f64 {
        match self.params.get("WTMASS").and_then(|p| p.values.first()) {
            Some(ParamValue::Real(v)) => *v,
            _ => 1.0,
        }
    }

    /// `PARAM,AUTOSPC` (default YES).
    pub fn autospc(&self) -> bool {
        !matches!(self.params.get("AUTOSPC").and_then(|p| p.values.first()), Some(ParamValue::Text(t)) if t == "NO")
    }

    /// One line per unsupported card name, structural ones first:
    /// `CQUAD8 x3 (structural, first at deck.bdf:12)`.
    pub fn unsupported_summary(&self) -> Vec<String> {
        let mut v: Vec<(&String, &Unsupported)> = self.unsupported.iter().collect();
        v.sort_by_key(|(name, u)| (!u.structural, name.as_str()));
        v.into_iter()
            .map(|(name, u)| {
                let kind = if u.structural { "structural" } else { "not structural" };
                format!("{name} x{} ({kind}, first at {})", u.count, self.describe(u.first))
            })
            .collect()
    }

    /// Unsupported card counts by name.
    pub fn unsupported_counts(&self) -> BTreeMap<String, usize> {
        self.unsupported.iter().map(|(k, v)| (k.clone(), v.count)).collect()
    }
}

impl Deck {
    /// Fails when the deck holds unsupported structural cards (elements, properties,
    /// materials, constraints... that nrev cannot model, see [`crate::nastran::is_structural`]); one
    /// error per card name with the count and the first location. Non-structural unsupported
    /// cards (loads, output requests) pass; list them with [`Deck::unsupported_counts`].
    ///
    /// # Errors
    /// [`crate::nastran::Error::UnsupportedStructural`] for each structural card name.
    pub fn check_structural(&self) -> Result<(), crate::nastran::Errors> {
        let errors: Vec<crate::nastran::Error> = self
            .unsupported
            .iter()
            .filter(|(_, u)| u.structural)
            .map(|(name, u)| crate::nastran::Error::UnsupportedStructural {
                file: self.files.get(u.first.file.0 as usize).cloned().unwrap_or_default(),
                line: u.first.line,
                card: name.clone(),
                count: u.count,
            })
            .collect();
        if errors.is_empty() { Ok(()) } else { Err(crate::nastran::Errors { errors, truncated: false }) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deck_crosses_threads() {
        fn send_sync<T: Send + Sync>() {}
        send_sync::<Deck>();
        send_sync::<crate::nastran::Errors>();
    }
}
