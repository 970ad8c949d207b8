//! [`Deck`]: every supported card of a bulk-data deck, typed, keyed by id, as written.
//!
//! Id spaces follow NASTRAN: elements, mass elements and rigid elements are three separate
//! id spaces (a CQUAD4 1 beside an RBE2 1 is legal); property ids are unique across all
//! property cards, material ids across materials, coordinate system ids across CORD2R/C/S,
//! eigenvalue method ids across EIGRL/EIGR; grid ids across GRID. A second card with a used
//! id is an error naming both places. Set cards (SPC, SPC1, MPC …) are kept in deck order
//! in [`Deck::entries`]: cards with the same SID form one set.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::nastran::cards::*;

/// Case control settings of one level (global or one SUBCASE).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CaseSettings {
    /// `METHOD = n` (EIGRL set id).
    pub method: Option<u32>,
    /// `SPC = n` (SPC/SPC1/SPCADD set id).
    pub spc: Option<u32>,
    /// `MPC = n` (MPC/MPCADD set id).
    pub mpc: Option<u32>,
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

    /// The MPC set in effect for the first subcase (its own, else the global one).
    pub fn mpc(&self) -> Option<u32> {
        self.subcases.first().and_then(|(_, s)| s.mpc).or(self.global.mpc)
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
    /// File and line of the card (or of the lexer problem).
    pub loc: Loc,
    /// Card name (empty for lexer warnings).
    pub card: String,
    /// What is wrong and what the reader did about it.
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
    /// Coordinate systems by id.
    pub coords: BTreeMap<u32, Coord>,
    /// Element cards by id.
    pub elements: BTreeMap<u32, Element>,
    /// Property cards by id.
    pub properties: BTreeMap<u32, Property>,
    /// Material cards by id.
    pub materials: BTreeMap<u32, Material>,
    /// Mass elements (CONM2 …) by id (their own id space).
    pub masses: BTreeMap<u32, Mass>,
    /// Rigid elements (RBE2, RBE3 …) by id (their own id space).
    pub rigids: BTreeMap<u32, Rigid>,
    /// Eigenvalue methods (EIGRL …) by set id.
    pub methods: BTreeMap<u32, Method>,
    /// Cards without a unique id (SPC, SPC1 …), in deck order.
    pub entries: Vec<Entry>,
    /// PARAM cards by name (upper case).
    pub params: BTreeMap<String, Param>,
    /// Unsupported card names with counts.
    pub unsupported: BTreeMap<String, Unsupported>,
    /// Non-fatal diagnostics.
    pub warnings: Vec<Warning>,
    /// FNV-1a 64 hash of the bytes of all files in read order ([`crate::nastran::fnv1a64`]).
    pub content_hash: u64,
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

    /// Scalar point ids (SPOINT), sorted, unique.
    pub fn scalar_points(&self) -> std::collections::BTreeSet<u32> {
        self.entries
            .iter()
            .filter_map(|e| match e {
                Entry::PointList(p) if !p.extra => Some(p.ids.iter().copied()),
                _ => None,
            })
            .flatten()
            .collect()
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

    /// Every card read, by name: (count, first location), supported and unsupported alike
    /// (GRID and PARAM included), for coverage reports.
    pub fn card_counts(&self) -> BTreeMap<String, (usize, Loc)> {
        let mut out: BTreeMap<String, (usize, Loc)> = BTreeMap::new();
        let mut add = |name: &str, loc: Loc| {
            let e = out.entry(name.to_string()).or_insert((0, loc));
            e.0 += 1;
            e.1 = e.1.min(loc);
        };
        self.grids.values().for_each(|g| add("GRID", g.loc));
        self.params.values().for_each(|p| add("PARAM", p.loc));
        self.coords.values().for_each(|c| add(c.card_name(), c.loc()));
        self.elements.values().for_each(|c| add(c.card_name(), c.loc()));
        self.masses.values().for_each(|c| add(c.card_name(), c.loc()));
        self.rigids.values().for_each(|c| add(c.card_name(), c.loc()));
        self.properties.values().for_each(|c| add(c.card_name(), c.loc()));
        self.materials.values().for_each(|c| add(c.card_name(), c.loc()));
        self.methods.values().for_each(|c| add(c.card_name(), c.loc()));
        self.entries.iter().for_each(|c| add(c.card_name(), c.loc()));
        for (name, u) in &self.unsupported {
            let e = out.entry(name.clone()).or_insert((0, u.first));
            e.0 += u.count;
        }
        out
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
