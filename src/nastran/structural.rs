//! Which unsupported cards are structural (fatal) and which are only listed.
//!
//! A card is structural when it can change the stiffness, mass or constraints of a modal
//! solution: elements, properties, structural materials, constraints and constraint sets,
//! coordinate systems, grid/scalar point definitions and their defaults, reduction sets,
//! superelement and direct-matrix structure. Everything else (loads, temperatures, output
//! and plotting requests, tables, optimisation, other eigen methods) is non-structural:
//! nrev lists it and goes on.
//!
//! The rule is an explicit list plus name prefixes, so that an element or material card
//! unknown to the list is still treated as structural:
//! - prefixes `C` + a known element family (`CQUAD`, `CTRIA`, `CBUSH`, `CELAS`, `CDAMP`,
//!   `CMASS`, `CONM`, `CGAP`, `CSHEAR`, `CTUBE`, `CBEND`, `CHEXA`, `CPENTA`, `CTETRA`,
//!   `CPYRAM`, `CWELD`, `CFAST`, `CSEAM`, `CVISC`, `CBAR`, `CBEAM`, `CROD`, `CORD`),
//! - `P` + property family (`PBUSH`, `PCOMP`, `PDAMP`, `PGAP`, `PMASS`, `PSHEAR`, `PTUBE`,
//!   `PBEAM`, `PBAR`, `PBEND`, `PELAS`, `PSOLID`, `PSHELL`, `PROD`, `PVISC`, `PWELD`,
//!   `PFAST`, `PLSOLID`, `PCOMPS`, `PSHL`),
//! - `MAT` except the thermal `MAT4`, `MAT5` and the temperature/nonlinear tables `MATT*`,
//!   `MATS*`,
//! - `RB` and `RROD`, `RSPLINE`, `RJOINT`, `RTRPLT`, `RSSCON`,
//! - exact names: `MPC`, `MPCADD`, `SPCADD`, `SUPORT`, `SUPORT1`, `SPOINT`, `EPOINT`,
//!   `GRDSET`, `BAROR`, `BEAMOR`, `ASET`, `ASET1`, `BSET`, `BSET1`, `CSET`, `CSET1`, `QSET`,
//!   `QSET1`, `OMIT`, `OMIT1`, `SESET`, `SEBULK`, `SECONCT`, `SEELT`, `GENEL`, `CONM1`,
//!   `SPCOFF`, `SPCOFF1`.
//!
//! `DMIG` matrices only act when the case control selects them (`K2GG`, `M2GG`); the reader
//! does not read those commands, so DMIG is listed as non-structural.

const ELEMENT_PREFIXES: &[&str] = &[
    "CQUAD", "CTRIA", "CBUSH", "CELAS", "CDAMP", "CMASS", "CONM", "CGAP", "CSHEAR", "CTUBE", "CBEND", "CHEXA",
    "CPENTA", "CTETRA", "CPYRAM", "CWELD", "CFAST", "CSEAM", "CVISC", "CBAR", "CBEAM", "CROD", "CORD",
];
const PROPERTY_PREFIXES: &[&str] = &[
    "PBUSH", "PCOMP", "PDAMP", "PGAP", "PMASS", "PSHEAR", "PTUBE", "PBEAM", "PBAR", "PBEND", "PELAS", "PSOLID",
    "PSHELL", "PROD", "PVISC", "PWELD", "PFAST", "PLSOLID", "PSHL",
];
const RIGID: &[&str] = &["RROD", "RSPLINE", "RJOINT", "RTRPLT", "RSSCON"];
const EXACT: &[&str] = &[
    "MPC", "MPCADD", "SPCADD", "SUPORT", "SUPORT1", "SPOINT", "EPOINT", "GRDSET", "BAROR", "BEAMOR", "ASET", "ASET1",
    "BSET", "BSET1", "CSET", "CSET1", "QSET", "QSET1", "OMIT", "OMIT1", "SESET", "SEBULK", "SECONCT", "SEELT", "GENEL",
    "SPCOFF", "SPCOFF1",
];

/// Whether an (unsupported) card name is structural: see the module docs.
pub fn is_structural(name: &str) -> bool {
    let material = name.starts_with("MAT")
        && !matches!(name, "MAT4" | "MAT5")
        && !name.starts_with("MATT")
        && !name.starts_with("MATS");
    ELEMENT_PREFIXES.iter().chain(PROPERTY_PREFIXES).any(|p| name.starts_with(p))
        || material
        || name.starts_with("RB")
        || RIGID.contains(&name)
        || EXACT.contains(&name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classification() {
        for s in [
            "CQUAD8", "CBUSH", "MPC", "PCOMP", "MAT2", "MAT8", "RBAR", "CORD1R", "SPOINT", "GRDSET", "CONM1", "ASET1",
            "PBEAML", "CTRIA6",
        ] {
            assert!(is_structural(s), "{s}");
        }
        for s in [
            "FORCE", "PLOAD4", "TEMP", "DMIG", "MAT4", "MATT1", "EIGR", "PLOTEL", "TABLED1", "GRAV", "SPCD", "DESVAR",
            "LOAD",
        ] {
            assert!(!is_structural(s), "{s}");
        }
    }
}
