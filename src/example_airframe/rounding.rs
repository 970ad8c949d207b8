//! The values of the example airframe as an 8-column (small-field) NASTRAN field holds them.
//!
//! Every real of the model is rounded here before it enters the [`crate::nastran::Deck`]:
//! to the most significant digits whose shortest text, always with a decimal point and
//! with NASTRAN's exponent shorthand (`2.5-3` for 2.5e-3, `7.1+10`), fits in 8 columns.
//! The writer then writes each value exactly, so a reader of the deck gets the very
//! numbers the generator computed with (the documented masses and strut lengths are exact).
//! This is the rounding the generator has always used; keeping it keeps the model the same.

/// A real as text of at most 8 columns (see the module docs). Non-finite values never reach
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
}
