//! `--where` filters: `name op value`, parsed here and turned into SQL whose JSON path
//! and value are bound as parameters. Names must be one of the study's inputs or outputs
//! (or `status`, `sample_index`, `wall_time_s`), and the SQL text itself is built only
//! from fixed fragments, so no user text reaches it.

use std::fmt;

/// A comparison operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// `<`
    Less,
    /// `<=`
    LessEq,
    /// `>`
    Greater,
    /// `>=`
    GreaterEq,
    /// `=` or `==`
    Eq,
    /// `!=`
    NotEq,
}

impl Op {
    fn sql(self) -> &'static str {
        match self {
            Op::Less => "<",
            Op::LessEq => "<=",
            Op::Greater => ">",
            Op::GreaterEq => ">=",
            Op::Eq => "=",
            Op::NotEq => "!=",
        }
    }
}

/// The right-hand side of a filter.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number.
    Number(f64),
    /// A word (only for `status`).
    Word(String),
}

/// One parsed filter.
#[derive(Debug, Clone, PartialEq)]
pub struct Filter {
    /// Field name.
    pub name: String,
    /// Operator.
    pub op: Op,
    /// Right-hand side the field is compared with.
    pub value: Value,
}

/// Why a filter was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("--where '{text}': {reason}")]
pub struct FilterError {
    /// The filter as given.
    pub text: String,
    /// What is wrong.
    pub reason: String,
}

impl fmt::Display for Op {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.sql())
    }
}

impl Filter {
    /// Parse `name op value`, e.g. `friction_n>550` or `status = failed`.
    pub fn parse(text: &str) -> Result<Self, FilterError> {
        let fail = |reason: &str| FilterError { text: text.to_string(), reason: reason.to_string() };
        let start = text
            .find(['<', '>', '=', '!'])
            .ok_or_else(|| fail("expected name, operator and value, e.g. friction_n>550"))?;
        let (name, rest) = (text[..start].trim(), &text[start..]);
        let (op, len) = [
            ("<=", Op::LessEq),
            (">=", Op::GreaterEq),
            ("!=", Op::NotEq),
            ("==", Op::Eq),
            ("<", Op::Less),
            (">", Op::Greater),
            ("=", Op::Eq),
        ]
        .iter()
        .find(|(s, _)| rest.starts_with(s))
        .map(|(s, op)| (*op, s.len()))
        .ok_or_else(|| fail("unknown operator; use < <= > >= = != "))?;
        let raw_value = rest[len..].trim();
        if name.is_empty()
            || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            || name.starts_with(|c: char| c.is_ascii_digit())
        {
            return Err(fail("the name must be an input or output name"));
        }
        if raw_value.is_empty() {
            return Err(fail("missing value"));
        }
        let value = match raw_value.parse::<f64>() {
            Ok(v) if v.is_finite() => Value::Number(v),
            Ok(_) => return Err(fail("the value must be finite")),
            Err(_) if raw_value.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') => {
                Value::Word(raw_value.to_string())
            }
            Err(_) => return Err(fail("the value must be a number (or ok/failed for status)")),
        };
        Ok(Self { name: name.to_string(), op, value })
    }

    /// SQL condition for this filter over `samples s LEFT JOIN results r`, given the study's
    /// inputs and outputs: bind [`Condition::json_path`] (when there is one), then the value.
    pub fn to_sql(&self, inputs: &[String], outputs: &[String]) -> Result<Condition, FilterError> {
        let fail = |reason: String| FilterError { text: format!("{}{}{:?}", self.name, self.op, self.value), reason };
        let json_path = Some(format!("$.\"{}\"", self.name));
        let (column, json_path) = if inputs.contains(&self.name) {
            ("json_extract(s.inputs, ?)", json_path)
        } else if outputs.contains(&self.name) {
            ("json_extract(r.outputs, ?)", json_path)
        } else {
            match self.name.as_str() {
                "status" => ("COALESCE(r.status, 'pending')", None),
                "sample_index" => ("s.sample_index", None),
                "wall_time_s" => ("r.wall_time_s", None),
                other => {
                    return Err(fail(format!(
                        "`{other}` is not a field of this study; inputs: {}; outputs: {}; also status, sample_index, wall_time_s",
                        inputs.join(", "),
                        outputs.join(", ")
                    )));
                }
            }
        };
        match (&self.value, self.name.as_str()) {
            (Value::Word(w), "status") if ["ok", "failed", "pending"].contains(&w.as_str()) => {}
            (Value::Word(_), "status") => return Err(fail("status is ok, failed or pending".into())),
            (Value::Word(_), _) => return Err(fail("the value must be a number".into())),
            (Value::Number(_), "status") => return Err(fail("status is ok, failed or pending".into())),
            (Value::Number(_), _) => {}
        }
        if self.name == "status" && !matches!(self.op, Op::Eq | Op::NotEq) {
            return Err(fail("status takes = or !=".into()));
        }
        Ok(Condition { sql: format!("{column} {} ?", self.op.sql()), json_path })
    }
}

/// A filter as SQL: fixed text with `?` for the JSON path (if any) and the value.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// The condition, e.g. `json_extract(s.inputs, ?) > ?`.
    pub sql: String,
    /// The JSON path to bind first, e.g. `$."friction_n"`.
    pub json_path: Option<String>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn parses_the_documented_forms() {
        let f = Filter::parse("friction_n>550").unwrap();
        assert_eq!((f.name.as_str(), f.op, f.value), ("friction_n", Op::Greater, Value::Number(550.0)));
        assert_eq!(Filter::parse("ratio_h1 <= 0.5").unwrap().op, Op::LessEq);
        assert_eq!(Filter::parse("status=failed").unwrap().value, Value::Word("failed".into()));
        assert_eq!(Filter::parse("forcing_n == 2e4").unwrap().value, Value::Number(2e4));
    }

    #[test]
    fn refuses_injection_and_nonsense() {
        for bad in
            ["friction_n", "x' OR 1=1 --<3", "friction_n > 1; DROP TABLE results", "friction_n >", "> 3", "a<nan"]
        {
            let parsed = Filter::parse(bad);
            let inputs = ["friction_n".to_string()];
            let sql = parsed.and_then(|f| f.to_sql(&inputs, &[]));
            assert!(sql.is_err(), "{bad} gave {sql:?}");
        }
        let f = Filter::parse("unknown_thing < 3").unwrap();
        assert!(f.to_sql(&["friction_n".into()], &[]).unwrap_err().reason.contains("not a field"));
    }

    proptest! {
        /// Whatever the text, parsing never panics, and SQL is only ever built from a known name.
        #[test]
        fn arbitrary_text_is_safe(text in ".{0,40}") {
            if let Ok(f) = Filter::parse(&text)
                && let Ok(c) = f.to_sql(&["friction_n".into()], &["ratio_h1".into()]) {
                    let fixed = ["json_extract(s.inputs, ?)", "json_extract(r.outputs, ?)", "COALESCE(r.status, 'pending')",
                        "s.sample_index", "r.wall_time_s"];
                    prop_assert!(fixed.iter().any(|column| c.sql == format!("{column} {} ?", f.op)), "{}", c.sql);
                    prop_assert!(c.json_path.is_none_or(|p| p == "$.\"friction_n\"" || p == "$.\"ratio_h1\""));
                }
        }
    }
}
