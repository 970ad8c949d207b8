//! Deterministic expansion of a study into samples.
//!
//! Grid parameters span the **cells** (full factorial, the last parameter in name order
//! varying fastest). Sampling designs draw `samples` points per cell for the random
//! parameters; every cell reuses the same points (common random numbers, so that cells
//! differ only by their grid values). Sample $i$ is cell $\lfloor i/n\rfloor$, point
//! $j = i \bmod n$, and its inputs are a pure function of (spec, seed, $i$): thread count
//! and shard split cannot change them.
//!
//! Points $u \in (0,1)^d$:
//! - `monte_carlo`: ChaCha8 seeded from a SplitMix64 hash of (seed, $j$);
//! - `latin_hypercube`: $u_{jd} = (\pi_d(j) + \xi_{jd})/n$ with a seeded permutation
//!   $\pi_d$ per dimension and a seeded jitter $\xi$;
//! - `sobol`: Owen-scrambled Sobol (sobol_burley, up to $2^{16}$ points and 256
//!   dimensions), taken at the centre of its $2^{-24}$ cell so that $u$ is never 0 or 1.
//! - `saltelli`: base point $k$ of a $2d$-dimensional scrambled Sobol sequence gives
//!   $A_k$ (its first $d$ coordinates) and $B_k$ (the last $d$); the $d + 2$ consecutive
//!   points $j = k(d+2) + r$ are $A_k$ ($r = 0$), $B_k$ ($r = 1$) and $A_B^{(i)}$, $A_k$
//!   with coordinate $i$ taken from $B_k$ ($r = 2 + i$), as Saltelli et al. (2010) use for
//!   first-order and total indices ([`saltelli_role`]).
//!
//! Each $u$ is mapped through the parameter's quantile function
//! ([`super::distribution`]).

use super::job::{Design, Parameter, StudySpec};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The expanded design: how to compute the inputs of any sample.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Input names, in the order of [`Plan::inputs`].
    pub names: Vec<String>,
    parameters: Vec<Parameter>,
    grid_sizes: Vec<usize>,
    random_dims: Vec<Option<usize>>,
    design: Design,
    seed: u64,
    samples_per_cell: u64,
    n_cells: u64,
    /// Per random dimension, the Latin-hypercube stratum of each point.
    strata: Vec<Vec<u32>>,
}

/// What point `j` of a Saltelli cell is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SaltelliRole {
    /// Matrix $A$.
    A,
    /// Matrix $B$.
    B,
    /// $A_B^{(i)}$: $A$ with column $i$ from $B$.
    Mixed(usize),
}

/// Base point and role of point `j` of a Saltelli cell with `n_random` random inputs.
pub fn saltelli_role(j: u64, n_random: usize) -> (u64, SaltelliRole) {
    let block = n_random as u64 + 2;
    let role = match j % block {
        0 => SaltelliRole::A,
        1 => SaltelliRole::B,
        r => SaltelliRole::Mixed(r as usize - 2),
    };
    (j / block, role)
}

/// SplitMix64 finaliser: a well-mixed 64-bit hash of `x`.
fn mix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

fn rng(seed: u64, stream: u64, index: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(mix(mix(seed ^ mix(stream)) ^ index))
}

/// A uniform draw in the open interval (0, 1), 53 bits.
fn open_unit(rng: &mut ChaCha8Rng) -> f64 {
    ((rng.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// Samples one study may have (each is a row of the database, created up front).
pub const MAX_SAMPLES: u64 = 100_000_000;

const STREAM_MONTE_CARLO: u64 = 1;
const STREAM_LHS_PERMUTATION: u64 = 2;
const STREAM_LHS_JITTER: u64 = 3;

impl Plan {
    /// Expand `spec`.
    pub fn new(spec: &StudySpec) -> Result<Self, String> {
        let names: Vec<String> = spec.parameters.keys().cloned().collect();
        let parameters: Vec<Parameter> = spec.parameters.values().cloned().collect();
        let grid_sizes: Vec<usize> =
            parameters.iter().map(|p| if let Parameter::Grid(v) = p { v.len() } else { 1 }).collect();
        let mut n_random = 0;
        let random_dims = parameters
            .iter()
            .map(|p| {
                matches!(p, Parameter::Random(_)).then(|| {
                    n_random += 1;
                    n_random - 1
                })
            })
            .collect();
        let n_cells =
            grid_sizes.iter().try_fold(1u64, |acc, &n| acc.checked_mul(n as u64)).ok_or("too many grid cells")?;
        let n = match spec.design {
            Design::Saltelli => spec.samples_per_cell * (n_random as u64 + 2),
            _ => spec.samples_per_cell,
        };
        if n_cells.checked_mul(n).is_none_or(|total| total > MAX_SAMPLES) {
            return Err(format!(
                "{n_cells} grid cells × {n} samples is more than {MAX_SAMPLES} samples: split the study (shards do not change this limit)"
            ));
        }
        if matches!(spec.design, Design::Sobol | Design::Saltelli) {
            let dims = if spec.design == Design::Saltelli { 2 * n_random } else { n_random };
            if spec.samples_per_cell > 1 << 16 {
                return Err(format!(
                    "{} designs support at most 65536 points per cell, got {}",
                    spec.design.name(),
                    spec.samples_per_cell
                ));
            }
            if dims > sobol_burley::NUM_DIMENSIONS as usize {
                return Err(format!(
                    "{} designs support at most {} Sobol dimensions",
                    spec.design.name(),
                    sobol_burley::NUM_DIMENSIONS
                ));
            }
        }
        let strata = if spec.design == Design::LatinHypercube {
            if n > u32::MAX as u64 {
                return Err("latin_hypercube supports at most 2^32 samples per cell".into());
            }
            (0..n_random)
                .map(|d| {
                    let mut perm: Vec<u32> = (0..n as u32).collect();
                    let mut r = rng(spec.seed, STREAM_LHS_PERMUTATION, d as u64);
                    for i in (1..perm.len()).rev() {
                        let k = (r.next_u64() % (i as u64 + 1)) as usize;
                        perm.swap(i, k);
                    }
                    perm
                })
                .collect()
        } else {
            Vec::new()
        };
        Ok(Self {
            names,
            parameters,
            grid_sizes,
            random_dims,
            design: spec.design,
            seed: spec.seed,
            samples_per_cell: n,
            n_cells,
            strata,
        })
    }

    /// Total number of samples.
    pub fn len(&self) -> u64 {
        self.n_cells * self.samples_per_cell
    }

    /// Whether the plan has no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of random dimensions.
    fn n_random(&self) -> usize {
        self.random_dims.iter().flatten().count()
    }

    /// Unit point $u_j \in (0,1)^d$ of point `j`.
    fn unit_point(&self, j: u64) -> Vec<f64> {
        let d = self.n_random();
        match self.design {
            Design::Factorial => Vec::new(),
            Design::MonteCarlo => {
                let mut r = rng(self.seed, STREAM_MONTE_CARLO, j);
                (0..d).map(|_| open_unit(&mut r)).collect()
            }
            Design::LatinHypercube => (0..d)
                .map(|dim| {
                    let mut r = rng(self.seed ^ mix(dim as u64), STREAM_LHS_JITTER, j);
                    (self.strata[dim][j as usize] as f64 + open_unit(&mut r)) / self.samples_per_cell as f64
                })
                .collect(),
            Design::Sobol => (0..d).map(|dim| self.sobol(j, dim)).collect(),
            Design::Saltelli => {
                let (base, role) = saltelli_role(j, d);
                (0..d)
                    .map(|dim| {
                        let from_b = role == SaltelliRole::B || role == SaltelliRole::Mixed(dim);
                        self.sobol(base, if from_b { d + dim } else { dim })
                    })
                    .collect()
            }
        }
    }

    /// Coordinate `dim` of scrambled Sobol point `j`, at the centre of its $2^{-24}$ cell.
    fn sobol(&self, j: u64, dim: usize) -> f64 {
        let scramble = (mix(self.seed) >> 32) as u32;
        let u = sobol_burley::sample(j as u32, dim as u32, scramble) as f64;
        let cell = 1.0 / (1u64 << 24) as f64;
        ((u / cell).floor() + 0.5) * cell
    }

    /// Inputs of sample `index` (< [`Plan::len`]), in the order of [`Plan::names`].
    pub fn inputs(&self, index: u64) -> Vec<f64> {
        let (mut cell, j) = (index / self.samples_per_cell, index % self.samples_per_cell);
        let u = self.unit_point(j);
        let mut grid_index = vec![0; self.parameters.len()];
        for (slot, &size) in grid_index.iter_mut().zip(&self.grid_sizes).rev() {
            *slot = (cell % size as u64) as usize;
            cell /= size as u64;
        }
        self.parameters
            .iter()
            .zip(&grid_index)
            .zip(&self.random_dims)
            .map(|((p, &g), dim)| match p {
                Parameter::Fixed(v) => *v,
                Parameter::Grid(values) => values[g],
                Parameter::Random(dist) => dist.quantile(u[dim.expect("random parameters have a dimension")]),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::job::parse;

    fn plan(text: &str) -> Plan {
        Plan::new(&parse("test.toml", text).unwrap()).unwrap()
    }

    const HEAD: &str = "[study]\nname = \"t\"\nmodel = \"quarter\"\nseed = 7\n";

    #[test]
    fn factorial_crosses_grids_last_fastest() {
        let p = plan(&format!(
            "{HEAD}design = \"factorial\"\n[parameters]\nforcing_n = {{ grid = [1, 2] }}\nfriction_n = {{ grid = [10, 20, 30] }}\nexcitation_hz = 20\n"
        ));
        assert_eq!(p.names, ["excitation_hz", "forcing_n", "friction_n"]);
        assert_eq!(p.len(), 6);
        assert_eq!(p.inputs(0), [20.0, 1.0, 10.0]);
        assert_eq!(p.inputs(1), [20.0, 1.0, 20.0]);
        assert_eq!(p.inputs(5), [20.0, 2.0, 30.0]);
    }

    #[test]
    fn latin_hypercube_puts_one_point_per_stratum() {
        let p = plan(&format!(
            "{HEAD}design = \"latin_hypercube\"\nsamples = 50\n[parameters]\nfriction_n = {{ distribution = \"uniform\", low = 0.0, high = 1.0 }}\nforcing_n = {{ distribution = \"uniform\", low = 0.0, high = 1.0 }}\n"
        ));
        for dim in 0..2 {
            let mut strata: Vec<usize> = (0..50).map(|i| (p.inputs(i)[dim] * 50.0) as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..50).collect::<Vec<_>>());
        }
    }

    #[test]
    fn samples_are_reproducible_and_seed_dependent() {
        for design in ["monte_carlo", "latin_hypercube", "sobol"] {
            let text = format!(
                "{HEAD}design = \"{design}\"\nsamples = 64\n[parameters]\nfriction_n = {{ distribution = \"normal\", mean = 500.0, std = 50.0 }}\n"
            );
            let (a, b) = (plan(&text), plan(&text));
            let other = plan(&text.replace("seed = 7", "seed = 8"));
            let draws: Vec<f64> = (0..64).map(|i| a.inputs(i)[0]).collect();
            assert_eq!(draws, (0..64).map(|i| b.inputs(i)[0]).collect::<Vec<_>>());
            assert_ne!(draws, (0..64).map(|i| other.inputs(i)[0]).collect::<Vec<_>>());
            let mean = draws.iter().sum::<f64>() / 64.0;
            assert!((mean - 500.0).abs() < 25.0, "{design}: mean {mean}");
            assert!(draws.iter().all(|x| x.is_finite()));
        }
    }

    #[test]
    fn saltelli_blocks_mix_one_column_each() {
        let p = plan(&format!(
            "{HEAD}design = \"saltelli\"\nsamples = 8\n[parameters]\nfriction_n = {{ distribution = \"uniform\", low = 0.0, high = 1.0 }}\nforcing_n = {{ distribution = \"uniform\", low = 0.0, high = 1.0 }}\n"
        ));
        assert_eq!(p.len(), 8 * 4);
        for k in 0..8 {
            let (a, b) = (p.inputs(4 * k), p.inputs(4 * k + 1));
            assert_ne!(a, b);
            // names are sorted: forcing_n (0), friction_n (1)
            assert_eq!(p.inputs(4 * k + 2), vec![b[0], a[1]]);
            assert_eq!(p.inputs(4 * k + 3), vec![a[0], b[1]]);
        }
    }

    #[test]
    fn sobol_is_balanced_on_powers_of_two() {
        let p = plan(&format!(
            "{HEAD}design = \"sobol\"\nsamples = 256\n[parameters]\nfriction_n = {{ distribution = \"uniform\", low = 0.0, high = 1.0 }}\n"
        ));
        let below = (0..256).filter(|&i| p.inputs(i)[0] < 0.5).count();
        assert_eq!(below, 128);
    }
}
