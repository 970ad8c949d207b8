//! Lines to cards: the three field formats, continuations, comments and tabs.
//!
//! Per physical bulk-data line (after `$` comments are cut and tabs expanded to 8-column
//! stops):
//! - a line containing a comma is **free field**: comma-separated values, the first being the
//!   card name or continuation marker; with a name ending in `*` (or a `*` marker) it carries
//!   4 data fields, otherwise 8, optionally followed by a continuation marker (which must
//!   start with `+` or `*`, so that a misplaced value is never taken for a marker);
//! - otherwise it is **fixed field**, cut at column 80: columns 1-8 are the name or marker;
//!   a name/marker with `*` makes it **large field** (4 fields of 16 columns, 9-72), else
//!   **small field** (8 fields of 8); columns 73-80 hold the continuation marker.
//!
//! A line whose first field is blank or starts with `+` or `*` continues the previous card
//! (within the same file). If the previous line's field 10 and this line's field 1 are both
//! non-blank, their characters after the first must match (NASTRAN marker matching).
//! Large-field lines fill half a logical line (QRG fields 2-5, then 6-9 on the `*`
//! continuation); a small-field line after a half-filled logical line starts a new one.
//! Blank lines are ignored.

use crate::nastran::cards::FileId;
use crate::nastran::field::RawCard;

/// Column width of a fixed-format line.
const LINE_COLUMNS: usize = 80;

/// Expands tabs to 8-column stops.
pub(crate) fn expand_tabs(line: &str) -> String {
    let mut out = String::with_capacity(line.len() + 16);
    let mut col = 0;
    for ch in line.chars() {
        if ch == '\t' {
            let n = 8 - col % 8;
            out.extend(std::iter::repeat_n(' ', n));
            col += n;
        } else {
            out.push(ch);
            col += 1;
        }
    }
    out
}

/// Cuts a `$` comment.
pub(crate) fn strip_comment(line: &str) -> &str {
    match line.find('$') {
        Some(i) => &line[..i],
        None => line,
    }
}

/// A line split into fields.
pub(crate) struct SplitLine<'a> {
    /// Field 1 (name or continuation marker), trimmed.
    pub head: &'a str,
    /// Data fields, trimmed.
    pub data: Vec<&'a str>,
    /// Field 10 (continuation marker), trimmed.
    pub tail: &'a str,
    /// Large field (4 data fields per line).
    pub large: bool,
}

/// Column slice by characters (lines are ASCII in practice; others are sliced per char).
fn col_slice(line: &str, from: usize, to: usize) -> &str {
    if line.is_ascii() {
        let n = line.len();
        &line[from.min(n)..to.min(n)]
    } else {
        let start = line.char_indices().nth(from).map_or(line.len(), |(i, _)| i);
        let end = line.char_indices().nth(to).map_or(line.len(), |(i, _)| i);
        &line[start..end.max(start)]
    }
}

/// Splits one (comment-free, tab-expanded) line. `Err` for a free-field line with too many
/// fields.
pub(crate) fn split_line(line: &str) -> Result<SplitLine<'_>, String> {
    if line.contains(',') {
        let mut parts: Vec<&str> = line.split(',').map(str::trim).collect();
        let head = parts.remove(0);
        let large = head.ends_with('*') || head.starts_with('*');
        let per_line = if large { 4 } else { 8 };
        let tail = if parts.len() > per_line + 1 {
            return Err(format!(
                "free-field line has {} fields; at most {} (name, {per_line} data fields, continuation marker)",
                parts.len() + 1,
                per_line + 2
            ));
        } else if parts.len() == per_line + 1 {
            let tail = parts.pop().unwrap_or("");
            if !(tail.is_empty() || tail.starts_with('+') || tail.starts_with('*')) {
                return Err(format!(
                    "free-field line has {per_line} data fields and then \"{tail}\"; a continuation marker must start with + or *"
                ));
            }
            tail
        } else {
            ""
        };
        Ok(SplitLine { head, data: parts, tail, large })
    } else {
        let head = col_slice(line, 0, 8).trim();
        let large = head.ends_with('*') || head.starts_with('*');
        let (width, n) = if large { (16, 4) } else { (8, 8) };
        let data = (0..n).map(|k| col_slice(line, 8 + k * width, 8 + (k + 1) * width).trim()).collect();
        let tail = col_slice(line, 72, LINE_COLUMNS).trim();
        Ok(SplitLine { head, data, tail, large })
    }
}

/// Whether a split line continues the previous card.
pub(crate) fn is_continuation(head: &str) -> bool {
    head.is_empty() || head.starts_with('+') || head.starts_with('*')
}

/// Whether continuation marker `cont` matches the parent's field-10 marker `parent`
/// (characters after the first; a blank on either side always matches).
pub(crate) fn markers_match(parent: &str, cont: &str) -> bool {
    let strip = |s: &str| -> String { s.chars().skip(1).collect::<String>().to_ascii_uppercase() };
    parent.is_empty() || cont.is_empty() || cont == "+" || cont == "*" || strip(parent) == strip(cont)
}

/// Appends the data fields of one line to `card`, keeping logical-line alignment.
pub(crate) fn append_fields(card: &mut RawCard, split: &SplitLine<'_>, line: u32) {
    let per_line = if split.large { 4 } else { 8 };
    let pos = card.n_data() % 8;
    // A small-field line (or a large first half) after a half-filled logical line: pad.
    if pos != 0 && (per_line == 8 || pos != 4) {
        for k in pos..8 {
            card.push("", line, (k + 2) as u8);
        }
    }
    let start = card.n_data() % 8;
    for k in 0..per_line {
        let v = split.data.get(k).copied().unwrap_or("");
        card.push(v, line, (start + k + 2) as u8);
    }
}

/// Upper-case card name from field 1 (large-field `*` removed); `None` if it does not
/// start with a letter.
pub(crate) fn card_name(head: &str) -> Option<String> {
    let name = head.trim_end_matches('*');
    if crate::nastran::field::is_text(name) && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_') {
        Some(name.to_ascii_uppercase())
    } else {
        None
    }
}

/// Starts a card from a line that is not a continuation.
pub(crate) fn start_card(name: String, split: &SplitLine<'_>, file: FileId, line: u32) -> RawCard {
    let mut card = RawCard::new(name, file, line);
    append_fields(&mut card, split, line);
    card
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(card: &RawCard) -> Vec<&str> {
        card.fields.iter().map(|f| &card.text[f.start as usize..f.end as usize]).collect()
    }

    #[test]
    fn small_field() {
        let l = "GRID           1       0      1.      2.      3.       0                +G1";
        let s = split_line(l).unwrap();
        assert_eq!(s.head, "GRID");
        assert_eq!(s.data, ["1", "0", "1.", "2.", "3.", "0", "", ""]);
        assert_eq!(s.tail, "+G1");
        assert!(!s.large);
    }

    #[test]
    fn large_field_halves() {
        let l1 = "GRID*                  1               0              1.              2.*G1";
        let l2 = "*G1                   3.               0";
        let s1 = split_line(l1).unwrap();
        assert!(s1.large);
        let mut card = start_card(card_name(s1.head).unwrap(), &s1, FileId(0), 1);
        let s2 = split_line(l2).unwrap();
        assert!(is_continuation(s2.head) && markers_match(s1.tail, s2.head));
        append_fields(&mut card, &s2, 2);
        assert_eq!(fields(&card), ["GRID", "1", "0", "1.", "2.", "3.", "0", "", ""]);
        assert_eq!(card.fields[5].field_no, 6);
        assert_eq!(card.fields[5].line, 2);
    }

    #[test]
    fn free_field() {
        let s = split_line("GRID,1,,1.,2.,3.").unwrap();
        assert_eq!(s.head, "GRID");
        assert_eq!(s.data, ["1", "", "1.", "2.", "3."]);
        let s = split_line("CBAR,1,2,3,4,1.,0.,0.,,+C").unwrap();
        assert_eq!(s.tail, "+C");
        assert_eq!(s.data.len(), 8);
        assert!(split_line("CBAR,1,2,3,4,1.,0.,0.,,+C,7").is_err());
        assert!(split_line("GRID*,1,,1.,2.,3.").is_err());
        assert!(split_line("GRID,1,,,,,,,,9").is_err());
        let s = split_line("GRID*,1,,1.,2.,+G").unwrap();
        assert!(s.large);
        assert_eq!(s.tail, "+G");
    }

    #[test]
    fn small_after_large_half_pads() {
        let s1 = split_line("CBAR*                  1               2               3               4").unwrap();
        let mut card = start_card("CBAR".into(), &s1, FileId(0), 1);
        let s2 = split_line("+       1.      0.").unwrap();
        append_fields(&mut card, &s2, 2);
        assert_eq!(card.n_data(), 16);
        assert_eq!(fields(&card)[9], "1.");
    }

    #[test]
    fn tabs_and_comments() {
        assert_eq!(expand_tabs("GRID\t1\t\t1."), "GRID    1               1.");
        assert_eq!(strip_comment("GRID,1 $ note"), "GRID,1 ");
    }

    #[test]
    fn marker_rules() {
        assert!(markers_match("+A1", "+A1"));
        assert!(markers_match("+A1", "*A1"));
        assert!(markers_match("", "+X"));
        assert!(markers_match("+A1", ""));
        assert!(!markers_match("+A1", "+A2"));
        assert!(card_name("1.0").is_none());
        assert_eq!(card_name("grid*").as_deref(), Some("GRID"));
    }

    #[test]
    fn non_ascii_columns() {
        let s = split_line("GRID    é       0").unwrap();
        assert_eq!(s.data[0], "é");
        assert_eq!(s.data[1], "0");
    }
}
