//! Typed bulk-data cards, as written in the deck (after QRG defaults are applied).
//!
//! One file per card family. Every struct documents the Quick Reference Guide (QRG) field table
//! of its card; field names follow the QRG in lower case. Values are in the deck's own units
//! (the reader does not know them; conversion to SI happens in the FE resolve step).
//!
//! Conventions shared by all cards:
//! - ids are `u32` (NASTRAN ids are positive integers below 10^8);
//! - `loc` is the file and line of the card's first line ([`Loc`]);
//! - blank fields take the QRG default; a field whose default depends on another card or on
//!   the solution (for example a blank CTRIA3 corner thickness, taken from PSHELL T) is an
//!   `Option`.

pub mod bar;
pub mod beam;
pub mod constraint;
pub mod coord;
pub mod eigrl;
pub mod grid;
pub mod mass;
pub mod material;
pub mod param;
pub mod rigid;
pub mod rod;
pub mod shell;
pub mod solid;
pub mod spring;

pub use bar::{Cbar, Orientation, Pbar, Pbarl, PbarlSection, SectionProperties};
pub use beam::{Cbeam, Pbeam, PbeamStation, StressOutput};
pub use constraint::{Spc, Spc1, Spc1Grids, SpcPoint};
pub use coord::{CoordKind, Cord2};
pub use eigrl::{EigenNorm, Eigrl};
pub use grid::Grid;
pub use mass::Conm2;
pub use material::Mat1;
pub use param::{Param, ParamValue};
pub use rigid::{Rbe2, Rbe3, Rbe3Group, Rbe3Um, Rigid};
pub use rod::{Conrod, Crod, Prod};
pub use shell::{Cquad4, Ctria3, MaterialOrientation, Pshell};
pub use solid::{Chexa, Cpenta, Ctetra, Psolid};
pub use spring::{Celas1, Celas2, DofRef, Pelas};

/// Index of a file in [`crate::nastran::Deck::files`] (0 is the main deck).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct FileId(pub u32);

/// Where a card starts: file and 1-based line number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Loc {
    /// File the card was read from.
    pub file: FileId,
    /// 1-based line number of the card's first line in that file.
    pub line: u32,
}

/// A set of degree-of-freedom components as written in a NASTRAN component field
/// (for example `123456`, `13`, or `0` for a scalar point).
///
/// Bit `i` is set when component `i` (0..=6) is present; component 0 means "scalar point".
/// The QRG requires "any unique combination of the integers 1 through 6 with no embedded blanks"
/// (or 0/blank for scalar points); repeated digits are an error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Components(pub u8);

impl Components {
    /// No component (a blank field where blank is allowed).
    pub const NONE: Components = Components(0);
    /// All six grid components `123456`.
    pub const ALL: Components = Components(0b111_1110);

    /// Whether component `c` (0..=6) is in the set.
    pub fn contains(self, c: u8) -> bool {
        c <= 6 && self.0 & (1 << c) != 0
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The components in ascending order (0..=6).
    pub fn iter(self) -> impl Iterator<Item = u8> {
        (0..=6u8).filter(move |&c| self.contains(c))
    }

    /// Parses the digits of a component field (`"123"`, `"0"`); `None` on a repeated digit,
    /// a digit above 6 or any other character, or if `0` is combined with other digits.
    pub fn from_digits(text: &str) -> Option<Components> {
        let mut bits = 0u8;
        for ch in text.bytes() {
            let d = ch.wrapping_sub(b'0');
            if d > 6 || bits & (1 << d) != 0 {
                return None;
            }
            bits |= 1 << d;
        }
        if text.is_empty() || (bits & 1 != 0 && bits != 1) {
            return None;
        }
        Some(Components(bits))
    }

    /// The digits in ascending order, as NASTRAN writes them (`""` for the empty set).
    pub fn to_digits(self) -> String {
        self.iter().map(|c| char::from(b'0' + c)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_digits() {
        assert_eq!(Components::from_digits("123456"), Some(Components::ALL));
        assert_eq!(Components::from_digits("31").unwrap().to_digits(), "13");
        assert_eq!(Components::from_digits("0"), Some(Components(1)));
        assert_eq!(Components::from_digits("11"), None);
        assert_eq!(Components::from_digits("7"), None);
        assert_eq!(Components::from_digits("01"), None);
        assert_eq!(Components::from_digits(""), None);
        assert_eq!(Components::from_digits("1a"), None);
    }
}
