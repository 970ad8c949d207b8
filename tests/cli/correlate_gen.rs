//! Generator of ground-vibration-test folders for `nrev correlate`, independent of the
//! correlate code path: the truth's modes come from `nrev fem modes --punch` of a (possibly
//! modified) deck, FRFs by modal superposition with 1.2 % damping, complex noise, sensor
//! misalignment, written as UFF dataset 58 by a writer of its own (the SDRC columns).

use std::fmt::Write as _;
use std::path::Path;

/// Modes read from a punch file: eigenvalues and, per grid id, 6 components per mode.
pub struct Modes {
    pub eigenvalues: Vec<f64>,
    pub grids: Vec<u64>,
    /// `shapes[mode][grid index][component]`.
    pub shapes: Vec<Vec<[f64; 6]>>,
}

pub fn read_punch(text: &str) -> Modes {
    let mut eigenvalues = Vec::new();
    let mut shapes: Vec<Vec<[f64; 6]>> = Vec::new();
    let mut grids = Vec::new();
    let mut current: Option<(u64, [f64; 6])> = None;
    for line in text.lines() {
        let body = if line.len() > 72 { &line[..72] } else { line };
        if let Some(rest) = body.strip_prefix("$EIGENVALUE =") {
            let v: f64 = rest.split_whitespace().next().unwrap().parse().unwrap();
            eigenvalues.push(v);
            shapes.push(Vec::new());
        } else if body.starts_with('$') {
        } else if let Some(rest) = body.strip_prefix("-CONT-") {
            let (g, mut v) = current.take().unwrap();
            for (k, t) in rest.split_whitespace().enumerate() {
                v[3 + k] = t.parse().unwrap();
            }
            if shapes.len() == 1 {
                grids.push(g);
            }
            shapes.last_mut().unwrap().push(v);
        } else {
            let t: Vec<&str> = body.split_whitespace().collect();
            let mut v = [0.0; 6];
            for k in 0..3 {
                v[k] = t[2 + k].parse().unwrap();
            }
            current = Some((t[0].parse().unwrap(), v));
        }
    }
    Modes { eigenvalues, grids, shapes }
}

/// A measured DOF of the generator: grid, nominal direction (basic axis 1..3), and the
/// actual (misaligned) unit vector.
#[derive(Clone)]
pub struct Channel {
    pub name: String,
    pub grid: u64,
    pub axis: usize,
    pub actual: [f64; 3],
}

/// Deterministic uniform numbers in [0, 1).
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.next().max(1e-300), self.next());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// Test planning on the modes: `n_sensors` accelerometers, then `n_excitations` excitation
/// points (the first two the fitting shakers, the rest held out), on DOFs (grid, axis) of
/// distinct grids, over the elastic modes between 1 Hz and `max_hz`.
///
/// Sensors by forward D-optimal selection (effective independence, Kammer 1991): each pick
/// maximises the determinant of the Fisher matrix $A = \Phi_s^T\Phi_s$ of the chosen rows,
/// i.e. the row with the largest $\phi^TA^{-1}\phi$ ($A$ regularised by $10^{-8}$ of the mean
/// row norm so that the first picks are defined). Unlike Gram–Schmidt pivoting, whose
/// residuals vanish once as many rows as modes are chosen (the later picks are then decided by
/// round-off), every pick keeps improving the conditioning, so the layout does not hinge on
/// small changes of the FE modes.
///
/// Excitation points by the driving-point criterion: with every mode's shape scaled to unit
/// RMS over the candidate DOFs, the two shakers are the pair that maximises the smallest
/// $\sum_e\hat\phi_r(e)^2$ over the modes (no mode left unexcited); each further point
/// maximises the same minimum alone.
pub fn place(modes: &Modes, n_sensors: usize, n_excitations: usize, max_hz: f64, axes: &[usize]) -> Vec<(u64, usize)> {
    let elastic: Vec<usize> = (0..modes.eigenvalues.len())
        .filter(|&r| {
            let f = modes.eigenvalues[r].max(0.0).sqrt() / std::f64::consts::TAU;
            f > 1.0 && f < max_hz
        })
        .collect();
    let m = elastic.len();
    let mut rows: Vec<(u64, usize, Vec<f64>)> = Vec::new();
    for (gi, &g) in modes.grids.iter().enumerate() {
        for &a in axes {
            rows.push((g, a, elastic.iter().map(|&r| modes.shapes[r][gi][a - 1]).collect()));
        }
    }
    let mean_norm = rows.iter().map(|r| r.2.iter().map(|x| x * x).sum::<f64>()).sum::<f64>() / rows.len() as f64;
    // A⁻¹, starting from (ε I)⁻¹.
    let eps = 1e-8 * mean_norm;
    let mut inv: Vec<Vec<f64>> =
        (0..m).map(|i| (0..m).map(|j| if i == j { 1.0 / eps } else { 0.0 }).collect()).collect();
    let apply = |inv: &Vec<Vec<f64>>, v: &[f64]| -> Vec<f64> {
        inv.iter().map(|row| row.iter().zip(v).map(|(a, b)| a * b).sum()).collect()
    };
    let mut chosen: Vec<(u64, usize)> = Vec::new();
    for _ in 0..n_sensors {
        let best = rows
            .iter()
            .enumerate()
            .filter(|(_, (g, _, _))| !chosen.iter().any(|(c, _)| c == g))
            .map(|(k, (_, _, v))| (k, apply(&inv, v).iter().zip(v).map(|(a, b)| a * b).sum::<f64>()))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap()
            .0;
        // Sherman–Morrison: (A + φφᵀ)⁻¹ = A⁻¹ − A⁻¹φ φᵀA⁻¹ / (1 + φᵀA⁻¹φ).
        let phi = &rows[best].2;
        let u = apply(&inv, phi);
        let d = 1.0 + u.iter().zip(phi).map(|(a, b)| a * b).sum::<f64>();
        for i in 0..m {
            for j in 0..m {
                inv[i][j] -= u[i] * u[j] / d;
            }
        }
        chosen.push((rows[best].0, rows[best].1));
    }
    // Driving points: shapes scaled to unit RMS per mode over the candidates.
    let rms: Vec<f64> =
        (0..m).map(|r| (rows.iter().map(|v| v.2[r] * v.2[r]).sum::<f64>() / rows.len() as f64).sqrt()).collect();
    let free: Vec<(u64, usize, Vec<f64>)> = rows
        .iter()
        .filter(|(g, _, _)| !chosen.iter().any(|(c, _)| c == g))
        .map(|(g, a, v)| (*g, *a, v.iter().zip(&rms).map(|(x, s)| (x / s).powi(2)).collect()))
        .collect();
    let worst = |a: &[f64], b: Option<&[f64]>| -> f64 {
        (0..m).map(|r| a[r] + b.map_or(0.0, |b| b[r])).fold(f64::INFINITY, f64::min)
    };
    let mut excitations: Vec<usize> = Vec::new();
    if n_excitations >= 2 {
        let (mut best, mut score) = ((0, 1), f64::NEG_INFINITY);
        for i in 0..free.len() {
            for j in i + 1..free.len() {
                if free[i].0 == free[j].0 {
                    continue;
                }
                let s = worst(&free[i].2, Some(&free[j].2));
                if s > score {
                    (best, score) = ((i, j), s);
                }
            }
        }
        excitations.extend([best.0, best.1]);
    }
    while excitations.len() < n_excitations {
        let next = (0..free.len())
            .filter(|&k| !excitations.iter().any(|&e| free[e].0 == free[k].0))
            .max_by(|&a, &b| worst(&free[a].2, None).total_cmp(&worst(&free[b].2, None)))
            .unwrap();
        excitations.push(next);
    }
    chosen.extend(excitations.iter().map(|&k| (free[k].0, free[k].1)));
    chosen
}

/// A channel along `axis` misaligned by `angle_deg` about a random perpendicular axis.
pub fn channel(name: &str, grid: u64, axis: usize, angle_deg: f64, rng: &mut Lcg) -> Channel {
    let other = [(axis % 3), ((axis + 1) % 3)];
    let t = angle_deg.to_radians();
    let phi = std::f64::consts::TAU * rng.next();
    let mut actual = [0.0; 3];
    actual[axis - 1] = t.cos();
    actual[other[0]] = t.sin() * phi.cos();
    actual[other[1]] = t.sin() * phi.sin();
    Channel { name: name.into(), grid, axis, actual }
}

fn value(modes: &Modes, r: usize, grid: u64, v: [f64; 3]) -> f64 {
    let gi = modes.grids.iter().position(|g| *g == grid).unwrap();
    (0..3).map(|c| modes.shapes[r][gi][c] * v[c]).sum()
}

/// Accelerance of each (sensor, excitation) pair on `lines`, damping `zeta`, complex noise
/// of `noise` × the FRF's RMS.
pub fn frfs(
    modes: &Modes,
    sensors: &[Channel],
    excitations: &[Channel],
    lines: &[f64],
    zeta: f64,
    noise: f64,
    rng: &mut Lcg,
) -> Vec<(usize, usize, Vec<(f64, f64)>)> {
    let mut out = Vec::new();
    for (s, sc) in sensors.iter().enumerate() {
        for (e, ec) in excitations.iter().enumerate() {
            let mut h: Vec<(f64, f64)> = lines
                .iter()
                .map(|f| {
                    let w = std::f64::consts::TAU * f;
                    let (mut re, mut im) = (0.0, 0.0);
                    for r in 0..modes.eigenvalues.len() {
                        let l = modes.eigenvalues[r].max(0.0);
                        let num = -w * w * value(modes, r, sc.grid, sc.actual) * value(modes, r, ec.grid, ec.actual);
                        let (a, b) = (l - w * w, 2.0 * zeta * l.sqrt() * w);
                        let d = a * a + b * b;
                        re += num * a / d;
                        im += -num * b / d;
                    }
                    (re, im)
                })
                .collect();
            let rms = (h.iter().map(|(a, b)| a * a + b * b).sum::<f64>() / h.len() as f64).sqrt();
            for v in h.iter_mut() {
                v.0 += noise * rms * rng.normal() / 2f64.sqrt();
                v.1 += noise * rms * rng.normal() / 2f64.sqrt();
            }
            out.push((s, e, h));
        }
    }
    out
}

/// UFF dataset 58 text (complex single, even spacing) of FRFs, node = grid, direction = axis.
pub fn uff(
    frfs: &[(usize, usize, Vec<(f64, f64)>)],
    sensors: &[Channel],
    excitations: &[Channel],
    f0: f64,
    df: f64,
) -> String {
    let mut t = String::new();
    for (s, e, h) in frfs {
        let (sc, ec) = (&sensors[*s], &excitations[*e]);
        t.push_str("    -1\n    58\n");
        for id in
            [format!("FRF {} / {}", sc.name, ec.name), "generated".into(), "NONE".into(), "NONE".into(), "NONE".into()]
        {
            let _ = writeln!(t, "{id:<80}");
        }
        let _ = writeln!(
            t,
            "{:>5}{:>10}{:>5}{:>10} {:<10}{:>10}{:>4} {:<10}{:>10}{:>4}",
            4, 1, 1, 0, "NONE", sc.grid, sc.axis, "NONE", ec.grid, ec.axis
        );
        let _ = writeln!(t, "{:>10}{:>10}{:>10}{:>13.5E}{:>13.5E}{:>13.5E}", 5, h.len(), 1, f0, df, 0.0);
        let _ = writeln!(t, "{:>10}{:>5}{:>5}{:>5} {:<20} {:<20}", 18, 0, 0, 0, "Frequency", "Hz");
        let _ = writeln!(t, "{:>10}{:>5}{:>5}{:>5} {:<20} {:<20}", 12, 1, 0, 0, "Acceleration", "m/s^2");
        let _ = writeln!(t, "{:>10}{:>5}{:>5}{:>5} {:<20} {:<20}", 13, 0, 1, 0, "Force", "N");
        let _ = writeln!(t, "{:>10}{:>5}{:>5}{:>5} {:<20} {:<20}", 0, 0, 0, 0, "NONE", "NONE");
        let flat: Vec<f64> = h.iter().flat_map(|(a, b)| [*a, *b]).collect();
        for chunk in flat.chunks(6) {
            for v in chunk {
                let _ = write!(t, "{v:>13.5E}");
            }
            t.push('\n');
        }
        t.push_str("    -1\n");
    }
    t
}

/// test.toml of the channels and datasets `(file, role)`.
pub fn test_toml(
    name: &str,
    sensors: &[Channel],
    excitations: &[Channel],
    datasets: &[(&str, &str)],
    extra: &str,
) -> String {
    let axis = |a: usize| ["+X", "+Y", "+Z"][a - 1];
    let mut t = format!("name = \"{name}\"\n[identification]\nband_hz = [3.0, 30.0]\nmax_order = 40\n"); // max_order: the default
    for s in sensors {
        let _ = writeln!(t, "[[sensor]]\nname = \"{}\"\ngrid = {}\ndirection = \"{}\"", s.name, s.grid, axis(s.axis));
    }
    for e in excitations {
        let _ =
            writeln!(t, "[[excitation]]\nname = \"{}\"\ngrid = {}\ndirection = \"{}\"", e.name, e.grid, axis(e.axis));
    }
    for (file, role) in datasets {
        let _ = writeln!(t, "[[dataset]]\nfile = \"{file}\"\nrole = \"{role}\"");
    }
    t.push_str(extra);
    t
}

/// First spectral line of the test layout (Hz).
pub const FIRST_LINE_HZ: f64 = 3.0;
/// Line spacing of the test layout (Hz).
pub const LINE_STEP_HZ: f64 = 0.04;
/// Number of spectral lines of the test layout.
const LINES: usize = 676;

/// The test layout on `modes`: 20 accelerometers (2° misalignment) and three excitation
/// points placed by [`place`], and the 676 spectral lines from 3 Hz in steps of 0.04 Hz.
pub fn layout(modes: &Modes, rng: &mut Lcg) -> (Vec<Channel>, Vec<Channel>, Vec<f64>) {
    let placed = place(modes, 20, 3, 30.0, &[2, 3]);
    let sensors: Vec<Channel> = placed[..20]
        .iter()
        .enumerate()
        .map(|(k, (g, a))| channel(&format!("A{:02}", k + 1), *g, *a, 2.0, rng))
        .collect();
    let excitations: Vec<Channel> =
        placed[20..].iter().enumerate().map(|(k, (g, a))| channel(&format!("F{}", k + 1), *g, *a, 0.0, rng)).collect();
    let lines: Vec<f64> = (0..LINES).map(|k| FIRST_LINE_HZ + LINE_STEP_HZ * k as f64).collect();
    (sensors, excitations, lines)
}

/// Writes a test folder for the truth modes: 20 accelerometers and three excitation points
/// placed on the modes ([`place`]), two shakers (fit) and a third excitation point held out, 2° misalignment, 1 % noise.
pub fn write_test(dir: &Path, modes: &Modes, seed: u64) -> (Vec<Channel>, Vec<Channel>) {
    std::fs::create_dir_all(dir).unwrap();
    let mut rng = Lcg(seed);
    let (sensors, excitations, lines) = layout(modes, &mut rng);
    let fit = frfs(modes, &sensors, &excitations[..2], &lines, 0.012, 0.01, &mut rng);
    let held = frfs(modes, &sensors, &excitations[2..], &lines, 0.012, 0.01, &mut rng);
    // Excitation indices of the held-out set are relative to its own list: shift them.
    let held: Vec<_> = held.into_iter().map(|(s, e, h)| (s, e + 2, h)).collect();
    std::fs::write(dir.join("shakers.uff"), uff(&fit, &sensors, &excitations, FIRST_LINE_HZ, LINE_STEP_HZ)).unwrap();
    std::fs::write(dir.join("hammer.uff"), uff(&held, &sensors, &excitations, FIRST_LINE_HZ, LINE_STEP_HZ)).unwrap();
    std::fs::write(
        dir.join("test.toml"),
        test_toml("gvt", &sensors, &excitations, &[("shakers.uff", "fit"), ("hammer.uff", "validation")], ""),
    )
    .unwrap();
    (sensors, excitations)
}
