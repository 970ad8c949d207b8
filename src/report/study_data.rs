//! A study read back for reporting: its stored row, its job re-read from the stored
//! text, and every sample with its result.

use crate::store::{ResultRow, StudyRow};
use crate::study::design::{SaltelliRole, saltelli_role};
use crate::study::job::{self, Design, Parameter, StudySpec};
use crate::study::models;
use std::collections::BTreeMap;

/// Everything a report needs about one study.
#[derive(Debug, Clone)]
pub struct StudyData {
    /// The stored study.
    pub study: StudyRow,
    /// Its job, parsed from the stored text.
    pub spec: StudySpec,
    /// Every sample, by index.
    pub rows: Vec<ResultRow>,
    /// Samples per grid cell (Saltelli: base points × (random inputs + 2)).
    per_cell: u64,
    /// Number of random inputs.
    n_random: usize,
}

/// A group of samples sharing the values of the grouping inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// `name = value` pairs, in grouping order.
    pub key: Vec<(String, f64)>,
    /// Row positions in [`StudyData::rows`].
    pub rows: Vec<usize>,
}

impl Group {
    /// Readable label, `friction_n=500, forcing_n=2000` (or `all samples`).
    pub fn label(&self) -> String {
        if self.key.is_empty() {
            return "all samples".into();
        }
        self.key.iter().map(|(n, v)| format!("{n}={v}")).collect::<Vec<_>>().join(", ")
    }
}

impl Group {
    /// Legend label with symbols and units (`f_f = 500 N, f_g = 2 kN`).
    pub fn legend(&self) -> String {
        if self.key.is_empty() {
            return "all samples".into();
        }
        self.key.iter().map(|(n, v)| models::legend_text(n, *v)).collect::<Vec<_>>().join(", ")
    }
}

impl StudyData {
    /// Bundle a stored study with its rows.
    pub fn new(study: StudyRow, rows: Vec<ResultRow>) -> anyhow::Result<Self> {
        let spec = job::parse(&format!("stored job of study {}", study.name), &study.spec_toml)?;
        let n_random = spec.parameters.values().filter(|p| matches!(p, Parameter::Random(_))).count();
        let per_cell = match spec.design {
            Design::Saltelli => spec.samples_per_cell * (n_random as u64 + 2),
            _ => spec.samples_per_cell,
        };
        Ok(Self { study, spec, rows, per_cell, n_random })
    }

    /// Values of input `name` per row, if it is an input.
    pub fn input(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.study.input_names.iter().position(|n| n == name)?;
        Some(self.rows.iter().map(|r| r.inputs[k]).collect())
    }

    /// Values of output `name` per row (`None` for failed or pending samples).
    pub fn output(&self, name: &str) -> Option<Vec<Option<f64>>> {
        let k = self.study.output_names.iter().position(|n| n == name)?;
        Some(self.rows.iter().map(|r| r.outputs.as_ref().map(|o| o[k])).collect())
    }

    /// Whether `name` is a stored output.
    pub fn has_output(&self, name: &str) -> bool {
        self.study.output_names.iter().any(|n| n == name)
    }

    /// Inputs set by a grid of more than one value.
    pub fn grid_inputs(&self) -> Vec<String> {
        self.spec
            .parameters
            .iter()
            .filter(|(_, p)| matches!(p, Parameter::Grid(v) if v.len() > 1))
            .map(|(n, _)| n.clone())
            .collect()
    }

    /// Inputs drawn from a distribution.
    pub fn random_inputs(&self) -> Vec<String> {
        self.spec.parameters.iter().filter(|(_, p)| matches!(p, Parameter::Random(_))).map(|(n, _)| n.clone()).collect()
    }

    /// Split the rows by the values of `inputs` (all rows in one group when empty).
    pub fn groups(&self, inputs: &[String]) -> Vec<Group> {
        let columns: Vec<Vec<f64>> = inputs.iter().filter_map(|n| self.input(n)).collect();
        let mut map: BTreeMap<Vec<u64>, Group> = BTreeMap::new();
        for i in 0..self.rows.len() {
            let values: Vec<f64> = columns.iter().map(|c| c[i]).collect();
            // Order groups by value: map the f64 bits to an order-preserving integer.
            let key: Vec<u64> =
                values.iter().map(|v| v.to_bits() ^ (((v.to_bits() as i64) >> 63) as u64 | 1 << 63)).collect();
            map.entry(key)
                .or_insert_with(|| Group {
                    key: inputs.iter().cloned().zip(values.iter().copied()).collect(),
                    rows: Vec::new(),
                })
                .rows
                .push(i);
        }
        map.into_values().collect()
    }

    /// Whether row `i` is an independent draw of the input distribution: every row,
    /// except for a Saltelli design, where only the A and B points are.
    pub fn is_independent(&self, i: usize) -> bool {
        match self.spec.design {
            Design::Saltelli => {
                let j = self.rows[i].index % self.per_cell;
                matches!(saltelli_role(j, self.n_random).1, SaltelliRole::A | SaltelliRole::B)
            }
            _ => true,
        }
    }

    /// Samples per grid cell.
    pub fn per_cell(&self) -> u64 {
        self.per_cell
    }

    /// Count of rows with each status.
    pub fn status_counts(&self) -> (u64, u64, u64) {
        let count = |s: &str| self.rows.iter().filter(|r| r.status == s).count() as u64;
        (count("ok"), count("failed"), count("pending"))
    }
}
