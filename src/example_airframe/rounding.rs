//! Small-field (8-column) NASTRAN card writer.
//!
//! A card is its name in field 1 and up to eight data fields per line; longer cards continue
//! on lines whose field 1 is blank (no continuation markers). Reals are written in the
//! shortest form that keeps the most significant digits within 8 columns, always with a
//! decimal point, using NASTRAN's exponent shorthand (`2.5-3` for 2.5e-3, `7.1+10`).

use std::fmt::Write as _;

/// One data field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Field<'a> {
    Int(i64),
    Real(f64),
    Text(&'a str),
    Blank,
}

impl From<u32> for Field<'_> {
    fn from(v: u32) -> Self {
        Field::Int(i64::from(v))
    }
}

impl From<f64> for Field<'_> {
    fn from(v: f64) -> Self {
        Field::Real(v)
    }
}

/// Format a real in at most 8 columns (see the module docs). Non-finite values never reach
/// here: the generator only produces finite geometry.
pub(crate) fn format_real(x: f64) -> String {
    if x == 0.0 {
        return "0.".to_string();
    }
    for significant in (1..=8usize).rev() {
        let fixed = fixed_form(x, significant);
        let exp = exponent_form(x, significant);
        // both carry the same digits: take the shorter that fits (fixed on a tie)
        let best = if exp.len() < fixed.len() { exp } else { fixed };
        if best.len() <= 8 {
            return best;
        }
    }
    exponent_form(x, 1)
}

/// The value a reader gets back from [`format_real`].
pub(crate) fn rounded(x: f64) -> f64 {
    parse_real(&format_real(x))
}

fn parse_real(s: &str) -> f64 {
    // Undo the shorthand: the exponent sign is the last '+' or '-' that is not leading.
    let bytes = s.as_bytes();
    let split = (1..bytes.len()).rev().find(|&i| (bytes[i] == b'+' || bytes[i] == b'-') && bytes[i - 1] != b'e');
    let text = match split {
        Some(i) => format!("{}e{}", &s[..i], &s[i..]),
        None => s.to_string(),
    };
    text.parse().unwrap_or(f64::NAN)
}

fn decimal_exponent(x: f64) -> i32 {
    // `{:e}` is exact about the exponent after rounding to the shown digits.
    let s = format!("{:e}", x.abs());
    s.split('e').nth(1).and_then(|e| e.parse().ok()).unwrap_or(0)
}

fn fixed_form(x: f64, significant: usize) -> String {
    let e = decimal_exponent(x);
    let decimals = (significant as i32 - 1 - e).max(0) as usize;
    let mut s = format!("{x:.decimals$}");
    if !s.contains('.') {
        s.push('.');
    }
    let s = trim_zeros(&s);
    if let Some(rest) = s.strip_prefix("0.") {
        format!(".{rest}")
    } else if let Some(rest) = s.strip_prefix("-0.") {
        format!("-.{rest}")
    } else {
        s
    }
}

fn exponent_form(x: f64, significant: usize) -> String {
    let s = format!("{:.*e}", significant - 1, x);
    let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
    let mut mantissa = mantissa.to_string();
    if !mantissa.contains('.') {
        mantissa.push('.');
    }
    let mantissa = trim_zeros(&mantissa);
    let e: i32 = exponent.parse().unwrap_or(0);
    let sign = if e < 0 { '-' } else { '+' };
    format!("{mantissa}{sign}{}", e.abs())
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') { s.trim_end_matches('0').to_string() } else { s.to_string() }
}

fn format_field(f: &Field) -> String {
    match *f {
        Field::Int(v) => v.to_string(),
        Field::Real(v) => format_real(v),
        Field::Text(t) => t.to_string(),
        Field::Blank => String::new(),
    }
}

/// Append one card (with continuation lines as needed) to `out`.
pub(crate) fn push_card(out: &mut String, name: &str, fields: &[Field]) {
    let _ = write!(out, "{name:<8}");
    let mut line = String::new();
    for (i, f) in fields.iter().enumerate() {
        if i > 0 && i % 8 == 0 {
            out.push_str(line.trim_end());
            out.push('\n');
            line.clear();
            out.push_str("        ");
        }
        let _ = write!(line, "{:<8}", format_field(f));
    }
    out.push_str(line.trim_end());
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_fit_eight_columns_and_round_trip() {
        for x in [0.1, -0.587123456, 71.0e9, 2.5e-3, 1.2e-7, 3.0, 12.0, 123456789.0, -1.0e-12, 0.9999999999] {
            let s = format_real(x);
            assert!(s.len() <= 8 && s.contains('.'), "{x} -> {s}");
            let back = parse_real(&s);
            assert!((back - x).abs() <= 5e-5 * x.abs(), "{x} -> {s} -> {back}");
        }
    }

    #[test]
    fn shorthand_forms() {
        assert_eq!(format_real(71.0e9), "7.1+10");
        assert_eq!(format_real(2.5e-3), ".0025");
        assert_eq!(format_real(3.0e-7), "3.-7");
        assert_eq!(format_real(1.2e-7), "1.2-7");
        assert_eq!(format_real(-0.5), "-.5");
        assert_eq!(format_real(3.0), "3.");
        assert_eq!(format_real(0.0), "0.");
    }

    #[test]
    fn long_cards_continue_with_blank_field_one() {
        let mut s = String::new();
        let ids: Vec<Field> = (1..=10u32).map(Field::from).collect();
        push_card(&mut s, "RBE2", &ids);
        assert_eq!(s, "RBE2    1       2       3       4       5       6       7       8\n        9       10\n");
    }
}
