//! Analytic validation of the whole chain: deck text → reader → resolve → assembly →
//! constraints → eigen solve. Each case's tolerance is 1.5–4× the error the README's
//! validation table documents for it.
//!
//! Decks come from the shared validation set (`decks/*.bdf`, parameters in their headers)
//! or are written here as strings.

use crate::fem::element::MassFormulation;
use crate::fem::{MassChoice, ModalResult, Model, Params, mode_request, modes, resolve};
use std::f64::consts::PI;

pub(crate) fn solve(text: &str, params: Params, default_max_hz: f64) -> (Model, ModalResult) {
    let deck = crate::nastran::parse_deck_str(text, "test.bdf").unwrap_or_else(|e| panic!("{e}"));
    if !deck.warnings.is_empty() {
        eprintln!("reader warnings: {:?}", deck.warnings);
    }
    let model = resolve(&deck, &params).unwrap_or_else(|e| panic!("{e}"));
    let request = mode_request(&deck, default_max_hz).unwrap();
    let result = modes(&model, &request).unwrap_or_else(|e| panic!("{e}"));
    (model, result)
}

fn check(name: &str, got: &[f64], exact: &[f64], tol: f64) {
    assert!(got.len() >= exact.len(), "{name}: {} modes found, {} expected: {got:?}", got.len(), exact.len());
    for (k, (g, e)) in got.iter().zip(exact).enumerate() {
        let err = (g - e) / e;
        eprintln!("{name} mode {}: {g:.4} Hz vs {e:.4} Hz ({:+.3}%)", k + 1, 100.0 * err);
        assert!(err.abs() < tol, "{name} mode {}: {g} vs {e}", k + 1);
    }
}

/// MYSTRAN's frequencies for the validation deck named `deck`.
fn mystran_reference(deck: &str) -> Vec<f64> {
    let all: serde_json::Value =
        serde_json::from_str(include_str!("../../tests/decks/mystran_reference.json")).unwrap();
    let entry = all.as_array().unwrap().iter().find(|r| r["deck"].as_str().unwrap().contains(deck)).unwrap();
    entry["frequencies_hz"].as_array().unwrap().iter().map(|f| f.as_f64().unwrap()).collect()
}

fn elastic(r: &ModalResult, n_rigid: usize) -> Vec<f64> {
    r.frequencies_hz[n_rigid..].to_vec()
}

const ROD: &str = include_str!("../../tests/decks/rod_fixed_free.bdf");
const CANTILEVER: &str = include_str!("../../tests/decks/cantilever_cbar.bdf");
const FREE_FREE: &str = include_str!("../../tests/decks/free_free_cbar.bdf");
const PLATE_Q4: &str = include_str!("../../tests/decks/ss_plate_cquad4.bdf");
const PLATE_T3: &str = include_str!("../../tests/decks/ss_plate_ctria3.bdf");
const HEXA: &str = include_str!("../../tests/decks/solid_cantilever_chexa.bdf");

/// Free-field deck text of `n` CROD (or CBAR when `bar`) elements along x, L = 1 m (rod)
/// or 2 m (bar), clamped at grid 1, with `tail` appended (PARAM, EIGRL).
fn line_deck(n: usize, bar: bool, tail: &str) -> String {
    let l = if bar { 2.0 } else { 1.0 };
    let mut d = String::from("SOL 103\nCEND\nMETHOD = 1\nSPC = 1\nBEGIN BULK\n");
    for i in 0..=n {
        let ps = if bar { "" } else { "23456" };
        d += &format!("GRID,{},,{:?},0.,0.,,{ps}\n", i + 1, l * i as f64 / n as f64);
    }
    for i in 1..=n {
        if bar {
            d += &format!("CBAR,{i},1,{},{},0.,1.,0.\n", i, i + 1);
        } else {
            d += &format!("CROD,{i},1,{},{}\n", i, i + 1);
        }
    }
    if bar {
        d += "PBAR,1,1,.0024,3.2-7,7.2-7,7.5264-7\n";
    } else {
        d += "PROD,1,1,1.-4,1.6-9\n";
    }
    d += "MAT1,1,7.1+10,,.33,2800.\nSPC1,1,123456,1\n";
    d += tail;
    d += "ENDDATA\n";
    d
}

#[test]
fn rod_fixed_free() {
    let c = (71e9f64 / 2800.0).sqrt();
    let exact: Vec<f64> = (1..=3).map(|n| (2 * n - 1) as f64 / 4.0 * c).collect();
    // Shared deck (20 CROD): consistent mass converges from above, lumped from below
    // (-0.64% on mode 3 with 20 elements: O(h²) discretisation error of lumped mass).
    let (_, r) = solve(ROD, Params::default().with_mass(MassChoice::Consistent), 1e4);
    check("CROD 20 el consistent", &r.frequencies_hz, &exact, 1e-2);
    let (_, r) = solve(ROD, Params::default(), 1e4);
    check("CROD 20 el lumped", &r.frequencies_hz, &exact, 1e-2);
    // Refined, lumped (NASTRAN's default), PARAM,COUPMASS,-1 read from the deck.
    let (m, r) = solve(&line_deck(60, false, "PARAM,COUPMASS,-1\nEIGRL,1,,,3\n"), Params::default(), 1e4);
    assert_eq!(m.mass_formulation, MassFormulation::Lumped);
    check("CROD 60 el lumped", &r.frequencies_hz, &exact, 2e-3);
}

fn beam_hz(beta_l: f64, ei: f64) -> f64 {
    let (l, rho_a) = (2.0, 2800.0 * 2.4e-3);
    beta_l * beta_l / (2.0 * PI * l * l) * (ei / rho_a).sqrt()
}

#[test]
fn cantilever_cbar() {
    let (e, i1, i2) = (71e9, 3.2e-7, 7.2e-7);
    let mut exact: Vec<f64> =
        [1.8751, 4.6941, 7.8548].iter().flat_map(|&b| [beam_hz(b, e * i1), beam_hz(b, e * i2)]).collect();
    exact.sort_by(f64::total_cmp);
    let (_, r) = solve(CANTILEVER, Params::default().with_mass(MassChoice::Consistent), 1e3);
    assert_eq!(r.frequencies_hz.len(), 6, "{:?}", r.frequencies_hz);
    check("CBAR cantilever 20 el consistent", &r.frequencies_hz, &exact, 3e-5);
    let (_, r) = solve(CANTILEVER, Params::default(), 1e3);
    check("CBAR cantilever 20 el lumped", &r.frequencies_hz, &exact, 1e-2);
    // PARAM,COUPMASS,1 from the deck selects consistent mass.
    let (m, r) = solve(&line_deck(40, true, "PARAM,COUPMASS,1\nEIGRL,1,,250.\n"), Params::default(), 1e3);
    assert_eq!(m.mass_formulation, MassFormulation::Consistent);
    check("CBAR cantilever 40 el consistent", &r.frequencies_hz, &exact, 3e-5);
    let (_, r) = solve(&line_deck(60, true, "EIGRL,1,,250.\n"), Params::default(), 1e3);
    check("CBAR cantilever 60 el lumped", &r.frequencies_hz, &exact, 2e-3);
}

#[test]
fn free_free_cbar() {
    let (e, i1, i2) = (71e9, 3.2e-7, 7.2e-7);
    let mut exact: Vec<f64> =
        [4.7300, 7.8532, 10.9956].iter().flat_map(|&b| [beam_hz(b, e * i1), beam_hz(b, e * i2)]).collect();
    exact.sort_by(f64::total_cmp);
    let (_, r) = solve(FREE_FREE, Params::default().with_mass(MassChoice::Consistent), 1e3);
    let rigid: Vec<f64> = r.frequencies_hz[..6].to_vec();
    eprintln!("free-free rigid modes (Hz): {rigid:?}");
    assert!(rigid.iter().all(|f| *f < 1e-2), "{rigid:?}");
    check("CBAR free-free consistent", &elastic(&r, 6), &exact, 2e-4);
    // Lumped bar mass has no rotary inertia: the rigid rotation about the bar axis is
    // massless (an infinite eigenvalue), leaving five rigid-body modes, as in MYSTRAN.
    let (_, lumped) = solve(FREE_FREE, Params::default(), 1e3);
    assert!(
        lumped.frequencies_hz[..5].iter().all(|f| *f < 1e-2) && lumped.frequencies_hz[5] > 50.0,
        "{:?}",
        lumped.frequencies_hz
    );
    check("CBAR free-free 20 el lumped", &elastic(&lumped, 5), &exact, 3e-2);
    // The same lumped solve is MYSTRAN's (`tests/decks/mystran_reference.json`) to its digits.
    let mystran = mystran_reference("free_free_cbar");
    check("CBAR free-free 20 el lumped vs MYSTRAN", &lumped.frequencies_hz[5..], &mystran[5..], 1e-5);
    // Effective masses of a free-free model sum to the total mass in each translation.
    let em = &r.effective_mass;
    for k in 0..3 {
        let sum: f64 = em.fraction.iter().map(|f| f[k]).sum();
        assert!((sum - 1.0).abs() < 1e-6, "direction {k}: {sum}");
        assert!((em.total[k] - 2800.0 * 2.4e-3 * 2.0).abs() < 1e-9);
    }
}

fn plate_exact() -> Vec<f64> {
    let (e, nu, rho, t, a): (f64, f64, f64, f64, f64) = (71e9, 0.33, 2800.0, 0.01, 1.0);
    let d = e * t.powi(3) / (12.0 * (1.0 - nu * nu));
    let mut f: Vec<f64> = (1..=3)
        .flat_map(|m| (1..=3).map(move |n| (m, n)))
        .map(|(m, n)| PI / 2.0 * ((m * m) as f64 / (a * a) + (n * n) as f64 / (a * a)) * (d / (rho * t)).sqrt())
        .collect();
    f.sort_by(f64::total_cmp);
    f.truncate(6);
    f
}

/// Free-field deck of a simply supported 1 m square plate, t = 0.01 m, n × n CQUAD4 (or
/// 2 n² CTRIA3), boundary conditions as the shared decks: GRID PS 126, SPC 34 on x = 0, a,
/// 35 on y = 0, b.
fn plate_deck(n: usize, tria: bool) -> String {
    let mut d = String::from("SOL 103\nCEND\nMETHOD = 1\nSPC = 1\nBEGIN BULK\n");
    let id = |i: usize, j: usize| j * (n + 1) + i + 1;
    for j in 0..=n {
        for i in 0..=n {
            d += &format!("GRID,{},,{:?},{:?},0.,,126\n", id(i, j), i as f64 / n as f64, j as f64 / n as f64);
            let on_x = i == 0 || i == n;
            let on_y = j == 0 || j == n;
            let c = match (on_x, on_y) {
                (true, true) => "345",
                (true, false) => "34",
                (false, true) => "35",
                _ => "",
            };
            if !c.is_empty() {
                d += &format!("SPC1,1,{c},{}\n", id(i, j));
            }
        }
    }
    let mut eid = 0;
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, e) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if tria {
                eid += 1;
                d += &format!("CTRIA3,{eid},1,{a},{b},{c}\n");
                eid += 1;
                d += &format!("CTRIA3,{eid},1,{a},{c},{e}\n");
            } else {
                eid += 1;
                d += &format!("CQUAD4,{eid},1,{a},{b},{c},{e}\n");
            }
        }
    }
    d += "PSHELL,1,1,.01,1,,1\nMAT1,1,7.1+10,,.33,2800.\nEIGRL,1,,250.\nENDDATA\n";
    d
}

#[test]
fn simply_supported_plate_cquad4() {
    let exact = plate_exact();
    let (_, r) = solve(PLATE_Q4, Params::default().with_mass(MassChoice::Consistent), 1e3);
    check("CQUAD4 SS plate 20x20 consistent", &r.frequencies_hz, &exact, 3e-2);
    let (_, r) = solve(PLATE_Q4, Params::default(), 1e3);
    check("CQUAD4 SS plate 20x20 lumped", &r.frequencies_hz, &exact, 1e-2);
    let (_, r) = solve(&plate_deck(40, false), Params::default(), 1e3);
    check("CQUAD4 SS plate 40x40 lumped", &r.frequencies_hz, &exact, 5e-3);
}

#[test]
fn simply_supported_plate_ctria3() {
    let exact = plate_exact();
    let (_, r) = solve(PLATE_T3, Params::default(), 1e3);
    check("CTRIA3 SS plate shared deck lumped", &r.frequencies_hz, &exact, 5e-3);
    let (_, r) = solve(PLATE_T3, Params::default().with_mass(MassChoice::Consistent), 1e3);
    check("CTRIA3 SS plate shared deck consistent", &r.frequencies_hz, &exact, 2e-2);
    let (_, r) = solve(&plate_deck(40, true), Params::default().with_mass(MassChoice::Consistent), 1e3);
    check("CTRIA3 SS plate 40x40x2 consistent", &r.frequencies_hz, &exact, 5e-3);
}

/// Leissa's clamped square plate, ν = 0.3 (Leissa, A. W. (1969), *Vibration of Plates*,
/// NASA SP-160, Table 4.23): λ = ω a² √(ρt/D) of the first six modes.
const LEISSA_CLAMPED: [f64; 6] = [35.985, 73.394, 73.394, 108.22, 131.58, 132.20];

/// A clamped 1 m square plate, t = 0.01 m (a/t = 100: shear deformation < 0.5 %), n × n
/// `card` (CQUAD4, CQUADR; CTRIA3: two per square), every edge grid fixed; E = 71 GPa,
/// ν = 0.3, ρ = 2800 kg/m³.
fn clamped_plate_deck(n: usize, card: &str) -> String {
    let mut d = String::from("SOL 103\nCEND\nMETHOD = 1\nBEGIN BULK\n");
    let id = |i: usize, j: usize| j * (n + 1) + i + 1;
    for j in 0..=n {
        for i in 0..=n {
            let edge = i == 0 || i == n || j == 0 || j == n;
            let ps = if edge { "123456" } else { "" };
            d += &format!("GRID,{},,{:?},{:?},0.,,{ps}\n", id(i, j), i as f64 / n as f64, j as f64 / n as f64);
        }
    }
    let mut eid = 0;
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, e) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if card == "CTRIA3" {
                d += &format!("CTRIA3,{},1,{a},{b},{c}\nCTRIA3,{},1,{a},{c},{e}\n", eid + 1, eid + 2);
                eid += 2;
            } else {
                eid += 1;
                d += &format!("{card},{eid},1,{a},{b},{c},{e}\n");
            }
        }
    }
    d += "PSHELL,1,1,.01,1,,1\nMAT1,1,7.1+10,,.3,2800.\nEIGRL,1,,,6\nENDDATA\n";
    d
}

/// Coarse clamped plates against Leissa: the error of the first six modes per element, mesh
/// and mass (README "Shell benchmarks"; tolerance a few times the error measured there).
#[test]
fn clamped_plate_coarse_meshes_vs_leissa() {
    let (e, nu, rho, t): (f64, f64, f64, f64) = (71e9, 0.3, 2800.0, 0.01);
    let d = e * t.powi(3) / (12.0 * (1.0 - nu * nu));
    let exact: Vec<f64> = LEISSA_CLAMPED.iter().map(|l| l / (2.0 * PI) * (d / (rho * t)).sqrt()).collect();
    for (card, n, mass, tol) in [
        // Measured: +0.77 … +10.5 % (consistent mass converges from above).
        ("CQUAD4", 8, MassChoice::Consistent, 0.16),
        // −2.2 … −6.7 % (lumped: from below; MITC4 before issue 18: +0.9 … +11.3 %).
        ("CQUAD4", 8, MassChoice::Lumped, 0.10),
        // The same bending kernel as CQUAD4.
        ("CQUADR", 8, MassChoice::Consistent, 0.16),
        // +1.4 … +11.0 %.
        ("CTRIA3", 8, MassChoice::Consistent, 0.17),
        // −0.65 … −1.94 % (MITC4 before: +0.12 … +1.87 %).
        ("CQUAD4", 16, MassChoice::Lumped, 0.03),
    ] {
        let (_, r) = solve(&clamped_plate_deck(n, card), Params::default().with_mass(mass), 1e3);
        check(&format!("clamped plate {card} {n}x{n} {mass:?}"), &r.frequencies_hz, &exact, tol);
    }
}

/// Free–free cylinder R = 1 m, L = 4 m, t = 2 mm (E 71 GPa, ν 0.33, ρ 2800 kg/m³), 24r × 8r
/// CQUAD4, with CBAR ring frames (20 × 60 mm, in the skin surface) every 0.5 m: the
/// `cyl_framed_r<r>` deck of `tests/shells/make_shell_decks.py`.
fn framed_cylinder_deck(r: usize) -> String {
    let (n_around, n_along) = (24 * r, 16 * r);
    let mut d = String::from("SOL 103\nCEND\nMETHOD = 1\nBEGIN BULK\n");
    let skin = |k: usize, j: usize| 1 + k * n_around + j % n_around;
    for k in 0..=n_along {
        for j in 0..n_around {
            let phi = 2.0 * PI * j as f64 / n_around as f64;
            let x = 4.0 * k as f64 / n_along as f64;
            d += &format!("GRID,{},,{x:?},{:?},{:?}\n", skin(k, j), phi.sin(), phi.cos());
        }
    }
    let mut e = 0;
    for k in 0..n_along {
        for j in 0..n_around {
            e += 1;
            d += &format!("CQUAD4,{e},1,{},{},{},{}\n", skin(k, j), skin(k + 1, j), skin(k + 1, j + 1), skin(k, j + 1));
        }
    }
    let (a, i1, i2, j) =
        (0.02 * 0.06, 0.02 * 0.06f64.powi(3) / 12.0, 0.06 * 0.02f64.powi(3) / 12.0, 0.263 * 0.02f64.powi(3) * 0.06);
    d += &format!("PBAR,3,1,{a:?},{i1:?},{i2:?},{j:?}\n");
    for k in (0..=n_along).step_by(2 * r) {
        for jj in 0..n_around {
            e += 1;
            let phi = 2.0 * PI * (jj as f64 + 0.5) / n_around as f64;
            d += &format!("CBAR,{e},3,{},{},0.,{:?},{:?}\n", skin(k, jj), skin(k, jj + 1), phi.sin(), phi.cos());
        }
    }
    d += "PSHELL,1,1,.002,1,,1\nMAT1,1,7.1+10,,.33,2800.\nEIGRL,1,,,26\nENDDATA\n";
    d
}

/// The first 20 elastic modes (Hz) of the 4× refined deck, `framed_cylinder_deck(4)` (37 000
/// DOF, CQUAD4 with DKMQ; `python3 tests/shells/make_shell_decks.py DIR cyl_framed_r4` then
/// `nrev fem modes DIR/cyl_framed_r4.bdf`).
const FRAMED_CYLINDER_R4_HZ: [f64; 20] = [
    28.230, 28.230, 29.137, 29.137, 79.163, 79.163, 82.754, 82.754, 105.564, 105.564, 123.214, 123.214, 147.599,
    147.599, 154.180, 154.180, 164.999, 164.999, 166.822, 166.822,
];

/// The coarse framed cylinder (two elements per bay, 24 around) against the 4× refined mesh
/// of the same deck: +0.13 … +1.67 % (MITC4 before: +0.63 … +5.88 %; README "Shell
/// formulation and benchmarks"); tolerance 2.5 %.
#[test]
fn framed_cylinder_coarse_mesh_matches_the_refined_one() {
    let (_, res) = solve(&framed_cylinder_deck(1), Params::default(), 1e3);
    let coarse: Vec<f64> = res.frequencies_hz.into_iter().filter(|f| *f > 0.1).take(20).collect();
    check("framed cylinder r1 vs r4", &coarse, &FRAMED_CYLINDER_R4_HZ, 0.025);
}

#[test]
fn solid_cantilever_chexa() {
    let (model, r) = solve(HEXA, Params::default().with_mass(MassChoice::Consistent), 1e4);
    assert_eq!(model.mass_formulation, MassFormulation::Consistent);
    eprintln!("CHEXA cantilever: {:?}", r.frequencies_hz);
    // Axial mode: the mode with the largest x effective mass.
    let axial = (0..r.frequencies_hz.len())
        .max_by(|&a, &b| r.effective_mass.fraction[a][0].total_cmp(&r.effective_mass.fraction[b][0]))
        .unwrap();
    let exact_axial = (71e9f64 / 2800.0).sqrt() / 4.0;
    check("CHEXA axial", &[r.frequencies_hz[axial]], &[exact_axial], 1e-3);
    // First bending pair vs beam theory: Euler–Bernoulli 81.34 Hz; Timoshenko (shear and
    // rotary inertia, the deck header) about 0.5% lower. A locking hexa mesh would be stiffer
    // than Euler–Bernoulli.
    let eb = 81.34491686903357;
    eprintln!(
        "CHEXA bending: {:.3} {:.3} Hz (Euler–Bernoulli {eb:.3}, Timoshenko ≈ 0.5% lower)",
        r.frequencies_hz[0], r.frequencies_hz[1]
    );
    for f in &r.frequencies_hz[..2] {
        assert!((f - eb) / eb < 0.0 && (f - eb) / eb > -0.015, "{f}");
    }
}

/// Solids: a 1 × 0.1 × 0.1 m bar along x (ν = 0), `nx × 2 × 2` cells, clamped at x = 0,
/// meshed with CHEXA, CPENTA (2 per cell) or CTETRA (6 per cell).
fn solid_bar_deck(nx: usize, kind: &str) -> String {
    let (ny, nz) = (2, 2);
    let mut d = String::from("SOL 103\nCEND\nMETHOD = 1\nSPC = 1\nBEGIN BULK\n");
    let id = |i: usize, j: usize, k: usize| (k * (ny + 1) + j) * (nx + 1) + i + 1;
    for k in 0..=nz {
        for j in 0..=ny {
            for i in 0..=nx {
                let (x, y, z) =
                    (i as f64 / nx as f64, 0.1 * j as f64 / ny as f64 - 0.05, 0.1 * k as f64 / nz as f64 - 0.05);
                d += &format!("GRID,{},,{x:?},{y:?},{z:?}\n", id(i, j, k));
                if i == 0 {
                    d += &format!("SPC1,1,123,{}\n", id(i, j, k));
                }
            }
        }
    }
    let mut eid = 0;
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let c = [
                    id(i, j, k),
                    id(i + 1, j, k),
                    id(i + 1, j + 1, k),
                    id(i, j + 1, k),
                    id(i, j, k + 1),
                    id(i + 1, j, k + 1),
                    id(i + 1, j + 1, k + 1),
                    id(i, j + 1, k + 1),
                ];
                let cells: Vec<Vec<usize>> = match kind {
                    "CHEXA" => vec![c.to_vec()],
                    // Prisms along z: triangles in the x-y plane.
                    "CPENTA" => {
                        vec![vec![c[0], c[1], c[2], c[4], c[5], c[6]], vec![c[0], c[2], c[3], c[4], c[6], c[7]]]
                    }
                    // Six tetrahedra around the diagonal 0-6.
                    _ => [[1, 2], [2, 3], [3, 7], [7, 4], [4, 5], [5, 1]]
                        .iter()
                        .map(|[a, b]| vec![c[0], c[*a], c[*b], c[6]])
                        .collect(),
                };
                for cell in cells {
                    eid += 1;
                    let nodes: Vec<String> = cell.iter().map(|n| n.to_string()).collect();
                    let (first, rest) = nodes.split_at(nodes.len().min(6));
                    d += &format!("{kind},{eid},1,{}\n", first.join(","));
                    if !rest.is_empty() {
                        d += &format!(",{}\n", rest.join(","));
                    }
                }
            }
        }
    }
    d += "PSOLID,1,1\nMAT1,1,7.1+10,3.55+10,0.,2800.\nEIGRL,1,,1400.\nENDDATA\n";
    d
}

/// The mode with the largest effective-mass fraction in direction `k`.
fn dominant(r: &ModalResult, k: usize) -> usize {
    (0..r.frequencies_hz.len())
        .max_by(|&a, &b| r.effective_mass.fraction[a][k].total_cmp(&r.effective_mass.fraction[b][k]))
        .unwrap()
}

#[test]
fn solid_axial_modes_penta_tetra_and_converged_hexa_bending() {
    let exact_axial = (71e9f64 / 2800.0).sqrt() / 4.0;
    for kind in ["CHEXA", "CPENTA", "CTETRA"] {
        let (model, r) = solve(&solid_bar_deck(40, kind), Params::default(), 1e4);
        let axial = dominant(&r, 0);
        check(&format!("{kind} 40x2x2 axial (lumped)"), &[r.frequencies_hz[axial]], &[exact_axial], 3e-4);
        // Rotations of solid grids have no stiffness: AUTOSPC removes all of them.
        assert_eq!(r.autospc.len(), 3 * model.n_grids(), "{kind}");
        assert!(r.autospc.iter().all(|&(_, c)| c >= 4));
        eprintln!("{kind} 40x2x2 first bending: {:.3} Hz", r.frequencies_hz[0]);
    }
    // CHEXA bending converged: the shared 20x4x4 mesh against 40x8x8 (incompatible modes:
    // no shear locking, so the coarse mesh is already within 0.5%).
    let (_, coarse) = solve(HEXA, Params::default(), 1e4);
    let fine_deck = {
        // 40 × 8 × 8 CHEXA, same bar.
        let mut d = String::from("SOL 103\nCEND\nMETHOD = 1\nSPC = 1\nBEGIN BULK\n");
        let (nx, ny, nz) = (40, 8, 8);
        let id = |i: usize, j: usize, k: usize| (k * (ny + 1) + j) * (nx + 1) + i + 1;
        for k in 0..=nz {
            for j in 0..=ny {
                for i in 0..=nx {
                    let (x, y, z) =
                        (i as f64 / nx as f64, 0.1 * j as f64 / ny as f64 - 0.05, 0.1 * k as f64 / nz as f64 - 0.05);
                    d += &format!("GRID,{},,{x:?},{y:?},{z:?}\n", id(i, j, k));
                    if i == 0 {
                        d += &format!("SPC1,1,123,{}\n", id(i, j, k));
                    }
                }
            }
        }
        let mut eid = 0;
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    eid += 1;
                    d += &format!(
                        "CHEXA,{eid},1,{},{},{},{},{},{}\n,{},{}\n",
                        id(i, j, k),
                        id(i + 1, j, k),
                        id(i + 1, j + 1, k),
                        id(i, j + 1, k),
                        id(i, j, k + 1),
                        id(i + 1, j, k + 1),
                        id(i + 1, j + 1, k + 1),
                        id(i, j + 1, k + 1)
                    );
                }
            }
        }
        d += "PSOLID,1,1\nMAT1,1,7.1+10,3.55+10,0.,2800.\nEIGRL,1,,600.\nENDDATA\n";
        d
    };
    let (_, fine) = solve(&fine_deck, Params::default(), 1e4);
    check("CHEXA bending 20x4x4 vs 40x8x8 (lumped)", &coarse.frequencies_hz[..4], &fine.frequencies_hz[..4], 2e-3);
    eprintln!("CHEXA 40x8x8 bending: {:?} (Euler–Bernoulli 81.34, 509.78 Hz)", &fine.frequencies_hz[..4]);
}

#[test]
fn conm2_on_celas2_in_rotated_frame_with_wtmass() {
    // Grid 1 with CD = a frame rotated 30° about z; springs along CD x (800 N/m) and CD y
    // (3200 N/m); all else fixed by PS. (Two DOFs: the eigen crate returns no mode for a
    // 1-DOF pencil, see the report.)
    let deck = "SOL 103\nCEND\nBEGIN BULK\n\
        CORD2R,5,,0.,0.,0.,0.,0.,1.,\n,.8660254,.5,0.\n\
        GRID,1,,1.,2.,3.,5,3456\n\
        CONM2,10,1,,2.0\n\
        CELAS2,20,800.,1,1\nCELAS2,21,3200.,1,2\n\
        PARAM,WTMASS,0.5\n\
        ENDDATA\n";
    let (_, r) = solve(deck, Params::default(), 100.0);
    let exact = [800.0f64.sqrt() / (2.0 * PI), 3200.0f64.sqrt() / (2.0 * PI)];
    check("CONM2 on CELAS2 (WTMASS 0.5)", &r.frequencies_hz, &exact, 1e-9);
    // The mode moves along CD x, i.e. basic (cos 30°, sin 30°, 0): participation in both.
    let f = &r.effective_mass.fraction[0];
    assert!((f[0] - 0.75).abs() < 1e-7 && (f[1] - 0.25).abs() < 1e-7, "{f:?}");
    // Mass-normalised: φ² m_eff = 1 → |φ| = 1/√(WTMASS·m).
    assert!((r.shapes[(0, 0)].abs() - 1.0).abs() < 1e-9);
    // Rotational effective masses about the origin: the mass at (1, 2, 3) moving along
    // (cos 30°, sin 30°, 0) has moment arm r × d; about GRDPNT = grid 1 itself, none.
    assert!(r.effective_mass.effective_mass[0][5] > 0.0);
    let (_, r) = solve(&deck.replace("PARAM,WTMASS,0.5", "PARAM,WTMASS,0.5\nPARAM,GRDPNT,1"), Params::default(), 100.0);
    assert_eq!(r.effective_mass.reference_m, [1.0, 2.0, 3.0]);
    assert!(r.effective_mass.effective_mass[0][3..].iter().all(|m| m.abs() < 1e-12));
}

#[test]
fn rbe2_arm_gives_parallel_axis_inertia() {
    // Independent grid 1 at the origin, R3 free with a torsion spring (and T3 with a stiff
    // spring, decoupled); a 3 kg CONM2 (I33 = 0.02 kg·m² about its cg) at grid 2, 0.5 m
    // away, tied by RBE2.
    let deck = "SOL 103\nCEND\nBEGIN BULK\n\
        GRID,1,,0.,0.,0.,,1245\n\
        CELAS2,21,30000.,1,3\n\
        GRID,2,,0.,.5,0.\n\
        RBE2,100,1,123456,2\n\
        CONM2,10,2,,3.0,,,,,\n,0.,0.,0.,0.,0.,0.02\n\
        CELAS2,20,1000.,1,6\n\
        ENDDATA\n";
    let (_, r) = solve(deck, Params::default(), 100.0);
    let inertia = 0.02 + 3.0 * 0.25;
    let exact = [(1000.0f64 / inertia).sqrt() / (2.0 * PI), (30000.0f64 / 3.0).sqrt() / (2.0 * PI)];
    check("RBE2 arm, parallel axis", &r.frequencies_hz, &exact, 1e-9);
    // The dependent grid moves rigidly: u_x(2) = −0.5 θz(1).
    let (th, ux) = (r.shapes[(5, 0)], r.shapes[(6, 0)]);
    assert!((ux + 0.5 * th).abs() < 1e-12 * th.abs(), "{ux} {th}");
}

/// A free plate of a doubly curved (warped-quad) surface z = 0.2 x y with a CBAR, an RBE2
/// spider with a CONM2, and an RBE3: rigid elements must keep exactly six rigid-body modes.
fn free_structure_deck() -> String {
    let n = 6;
    let mut d = String::from("SOL 103\nCEND\nMETHOD = 1\nBEGIN BULK\n");
    let id = |i: usize, j: usize| j * (n + 1) + i + 1;
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64 / n as f64, j as f64 / n as f64);
            d += &format!("GRID,{},,{x:?},{y:?},{:?}\n", id(i, j), 0.2 * x * y);
        }
    }
    let mut eid = 0;
    for j in 0..n {
        for i in 0..n {
            eid += 1;
            d += &format!("CQUAD4,{eid},1,{},{},{},{}\n", id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
        }
    }
    d += "PSHELL,1,1,.002,1,,1\nMAT1,1,7.1+10,,.33,2800.\n";
    // Stiffener along y = 0 with offsets, a mass on an RBE2 arm, an RBE3 reference.
    for i in 0..n {
        eid += 1;
        d += &format!("CBAR,{eid},2,{},{},0.,0.,1.,\n,,,0.,0.,.01,0.,0.,.01\n", id(i, 0), id(i + 1, 0));
    }
    d += "PBAR,2,1,1.-4,1.-9,1.-9,2.-9\n";
    d += "GRID,900,,.5,.5,.3\nRBE2,901,900,123456,24,25,31,32\nCONM2,902,900,,5.,,,,,\n,.1,,.1,,,.1\n";
    d += "GRID,910,,.2,.8,.1\nRBE3,911,,910,123456,1.,123,36,37,\n,43,44,2.,123,38\n";
    d += "EIGRL,1,,,12\nENDDATA\n";
    d
}

#[test]
fn free_structure_with_rigid_elements_keeps_six_rigid_modes() {
    for mass in [MassChoice::Lumped, MassChoice::Consistent] {
        let (model, r) = solve(&free_structure_deck(), Params::default().with_mass(mass), 100.0);
        eprintln!("free warped plate + RBE2 + RBE3 ({mass:?}): {:?}", &r.frequencies_hz[..8]);
        let first_elastic = r.frequencies_hz[6];
        assert!(r.frequencies_hz[..6].iter().all(|f| *f < 1e-4 * first_elastic), "{:?}", r.frequencies_hz);
        assert!(first_elastic > 1.0);
        assert!(r.autospc.is_empty(), "{:?}", r.autospc);
        // Total mass seen by rigid translation = structure + CONM2 (x, y, z alike).
        let m = 2800.0 * 0.002 * shell_area(&model) + 2800.0 * 1e-4 * 1.0 + 5.0;
        for k in 0..3 {
            assert!((r.effective_mass.total[k] - m).abs() < 1e-6 * m, "{} vs {m}", r.effective_mass.total[k]);
        }
    }
}

fn shell_area(model: &Model) -> f64 {
    use crate::numeric::vec3::{cross, norm, sub};
    model
        .elements
        .iter()
        .filter(|e| e.card == "CQUAD4")
        .map(|e| {
            let x: Vec<_> = e.grids.iter().map(|&g| model.positions_m[g]).collect();
            // Projected (mean-plane) area, as the element integrates.
            0.5 * norm(cross(sub(x[2], x[0]), sub(x[3], x[1])))
        })
        .sum()
}

#[test]
fn rbe3_reference_is_the_weighted_average() {
    // Reference 100 at the origin, REFC 123; weighted grids at (±1, 0) (WT 1) and (0, ±1)
    // (WT 3), each with only T3 free and a grounded spring k; mass m at the reference.
    let deck = "SOL 103\nCEND\nBEGIN BULK\n\
        GRID,100,,0.,0.,0.,,456\n\
        GRID,1,,1.,0.,0.,,12456\nGRID,2,,-1.,0.,0.,,12456\n\
        GRID,3,,0.,1.,0.,,12456\nGRID,4,,0.,-1.,0.,,12456\n\
        RBE3,50,,100,123,1.,123,1,2,\n,3.,123,3,4\n\
        CONM2,60,100,,2.\n\
        CELAS2,71,500.,1,3\nCELAS2,72,500.,2,3\nCELAS2,73,500.,3,3\nCELAS2,74,500.,4,3\n\
        ENDDATA\n";
    let parsed = crate::nastran::parse_deck_str(deck, "rbe3.bdf").unwrap();
    let model = resolve(&parsed, &Params::default()).unwrap();
    let map = crate::fem::constraints::dof_map(&model).unwrap();
    let reference_z = 6 * model.grid_index(100).unwrap() + 2;
    let mut weights: Vec<(u32, f64)> = map
        .terms(reference_z)
        .iter()
        .map(|&(r, c)| (model.grid_ids[map.reduced_to_global()[r as usize] / 6], c))
        .collect();
    weights.sort_by_key(|w| w.0);
    let expect = [(1, 0.125), (2, 0.125), (3, 0.375), (4, 0.375)];
    assert_eq!(weights.len(), 4, "{weights:?}");
    for ((g, c), (eg, ec)) in weights.iter().zip(expect) {
        assert!(*g == eg && (c - ec).abs() < 1e-12, "{weights:?}");
    }
    // Motion averaging → one massive mode: ω² = k / (m Σ a_i²), a = (1, 1, 3, 3)/8.
    let (_, r) = solve(deck, Params::default(), 100.0);
    let exact = (500.0f64 / (2.0 * (20.0 / 64.0))).sqrt() / (2.0 * PI);
    check("RBE3 weighted average", &r.frequencies_hz, &[exact], 1e-9);
    // Collinear weighted grids cannot fix the rotation about their line: REFC 4 is an error.
    let bad = "SOL 103\nCEND\nBEGIN BULK\nGRID,100,,0.,0.,0.\nGRID,1,,1.,0.,0.\nGRID,2,,-1.,0.,0.\n\
        RBE3,50,,100,1234,1.,123,1,2\nENDDATA\n";
    let model = resolve(&crate::nastran::parse_deck_str(bad, "bad.bdf").unwrap(), &Params::default()).unwrap();
    let e = crate::fem::constraints::dof_map(&model).unwrap_err();
    assert!(e.to_string().contains("RBE3 50"), "{e}");
}

#[test]
fn autospc_counts_and_param_no() {
    // Flat plate, no PS: drilling DOFs get the K6ROT penalty (none removed) unless K6ROT = 0.
    let plate = plate_deck(4, false).replace(",,126\n", "\n");
    let deck = crate::nastran::parse_deck_str(&plate, "p.bdf").unwrap();
    let model = resolve(&deck, &Params::default()).unwrap();
    assert!(crate::fem::assemble(&model).unwrap().autospc.is_empty());
    let model = resolve(&deck, &Params::default().with_k6rot(0.0).unwrap()).unwrap();
    let s = crate::fem::assemble(&model).unwrap();
    assert_eq!(s.autospc.len(), model.n_grids());
    assert!(s.autospc.iter().all(|&(_, c)| c == 6));
    // Straight rods (no PS): lateral translations and bending rotations are singular at the
    // free grids: 4 per grid (grid 1 is clamped).
    let rods = line_deck(5, false, "EIGRL,1,,,2\n").replace(",23456\n", "\n");
    let model = resolve(&crate::nastran::parse_deck_str(&rods, "r.bdf").unwrap(), &Params::default()).unwrap();
    let s = crate::fem::assemble(&model).unwrap();
    assert_eq!(s.autospc.len(), 4 * 5, "{:?}", s.autospc);
    assert!(s.autospc.iter().all(|&(_, c)| [2, 3, 5, 6].contains(&c)));
    // PARAM,AUTOSPC,NO: nothing removed.
    let no = rods.replace("BEGIN BULK\n", "BEGIN BULK\nPARAM,AUTOSPC,NO\n");
    let model = resolve(&crate::nastran::parse_deck_str(&no, "r.bdf").unwrap(), &Params::default()).unwrap();
    assert!(!model.autospc);
    let s = crate::fem::assemble(&model).unwrap();
    assert!(s.autospc.is_empty());
    assert_eq!(s.dofs.n_reduced(), 5 * 6);
}

#[test]
fn displacement_frames_do_not_change_frequencies() {
    // The 20-CBAR cantilever with every grid in a CD frame rotated 30° about basic y
    // (the orientation vector (0, 1, 0) in CD is still basic y), clamped in CD.
    let rotated = CANTILEVER
        .lines()
        .map(|l| if l.starts_with("GRID") { format!("{:<48}9", &format!("{l:<40}")[..40]) } else { l.to_string() })
        .collect::<Vec<_>>()
        .join("\n")
        .replace("BEGIN BULK", "BEGIN BULK\nCORD2R,9,,0.,0.,0.,.5,0.,.8660254,\n,.8660254,0.,-.5");
    let (base_model, base) = solve(CANTILEVER, Params::default(), 1e3);
    let (model, r) = solve(&rotated, Params::default(), 1e3);
    assert!(model.displacement_frames.iter().all(|t| (t[0][0] - 0.8660254).abs() < 1e-6));
    assert_eq!(base_model.n_grids(), model.n_grids());
    check("CBAR cantilever, rotated CD frames", &r.frequencies_hz, &base.frequencies_hz, 1e-9);
}

#[test]
fn deck_errors_name_card_and_id() {
    let cases = [
        ("GRID,1\nCROD,7,1,1,2\nPROD,1,1,1.\nMAT1,1,1.,,.3\n", "CROD 7"),
        ("GRID,1\nGRID,2,,1.\nCROD,7,3,1,2\nMAT1,1,1.,,.3\n", "property 3"),
        ("GRID,1\nGRID,2,,1.\nCROD,7,1,1,2\nPSHELL,1,1,.1\nMAT1,1,1.,,.3\n", "expected PROD"),
        ("GRID,1\nGRID,2,,1.\nCROD,7,1,1,2\nPROD,1,4,1.\n", "material 4"),
        ("GRID,1\nGRID,2\nCBAR,8,1,1,2,0.,1.,0.\nPBAR,1,1,1.,1.,1.,1.\nMAT1,1,1.,,.3\n", "CBAR 8"),
        (
            "GRID,1\nGRID,2,,1.\nGRID,3,,2.\nGRID,4,,3.\nCQUAD4,9,1,1,2,3,4\nPSHELL,1,1,.1,1\nMAT1,1,1.,,.3\n",
            "CQUAD4 9",
        ),
    ];
    for (bulk, needle) in cases {
        let text = format!("BEGIN BULK\n{bulk}ENDDATA\n");
        let deck = crate::nastran::parse_deck_str(&text, "bad.bdf").unwrap_or_else(|e| panic!("{e}"));
        let err = resolve(&deck, &Params::default()).and_then(|m| crate::fem::assemble(&m).map(|_| ()));
        let msg = err.expect_err(needle).to_string();
        eprintln!("{msg}");
        assert!(msg.contains(needle), "{msg} lacks {needle}");
    }
}

#[test]
fn method_selects_eigrl_and_missing_eigrl_is_an_error() {
    let deck =
        crate::nastran::parse_deck_str(&line_deck(4, false, "EIGRL,1,,,2\nEIGRL,2,100.,5000.,3\n"), "m.bdf").unwrap();
    let r = mode_request(&deck, 50.0).unwrap();
    assert_eq!((r.f_min_hz, r.f_max_hz, r.n_modes), (None, None, Some(2)));
    let other = line_deck(4, false, "EIGRL,2,100.,5000.,3\n").replace("METHOD = 1", "METHOD = 2");
    let deck = crate::nastran::parse_deck_str(&other, "m.bdf").unwrap();
    let r = mode_request(&deck, 50.0).unwrap();
    assert_eq!((r.f_min_hz, r.f_max_hz, r.n_modes), (Some(100.0), Some(5000.0), Some(3)));
    let missing = line_deck(4, false, "").replace("METHOD = 1", "METHOD = 7");
    let deck = crate::nastran::parse_deck_str(&missing, "m.bdf").unwrap();
    assert!(mode_request(&deck, 50.0).unwrap_err().to_string().contains("METHOD = 7"));
    let none = line_deck(4, false, "").replace("METHOD = 1\n", "");
    let deck = crate::nastran::parse_deck_str(&none, "m.bdf").unwrap();
    assert_eq!(mode_request(&deck, 50.0).unwrap().f_max_hz, Some(50.0));
}

const MIXED: &str = include_str!("../../tests/decks/mixed_constrained.bdf");

#[test]
fn mixed_deck_and_mangled_variants_never_panic() {
    let (_, r) = solve(MIXED, Params::default(), 400.0);
    eprintln!(
        "mixed deck: {} modes, first {:?}",
        r.frequencies_hz.len(),
        &r.frequencies_hz[..4.min(r.frequencies_hz.len())]
    );
    assert!(r.frequencies_hz[0] > 1.0);
    // Mangled decks: each must give Ok or an Error, never a panic.
    let mangle: [(&str, &str); 6] = [
        ("PSHELL  1       1       .003", "PSHELL  1       1       -.003"),
        ("MAT1    1       7.1+10", "MAT1    1       0.    "),
        ("RBE2    4001    2001    123456  51", "RBE2    4001    51      123456  2001"),
        ("CONM2   3001    2001", "CONM2   3001    9999"),
        ("PBAR    2       1       .0002", "PBAR    2       1       -.0002"),
        ("CELAS2  5001    20000.  121     3       2002    3", "CELAS2  5001    20000.  121     3       121     3"),
    ];
    for (from, to) in mangle {
        assert!(MIXED.contains(from), "{from}");
        let text = MIXED.replace(from, to);
        let Ok(deck) = crate::nastran::parse_deck_str(&text, "mangled.bdf") else { continue };
        let outcome =
            resolve(&deck, &Params::default()).and_then(|m| crate::fem::assemble(&m).map(|s| s.dofs.n_reduced()));
        eprintln!("{to:?}: {:?}", outcome.as_ref().map_err(|e| e.to_string()));
    }
}

#[test]
fn rigid_element_chains_and_cycles() {
    // RBE2 10: 1 → 2; RBE2 11: 2 → 3 (2 is dependent of 10 and independent of 11).
    let chain = "SOL 103\nCEND\nBEGIN BULK\nGRID,1,,0.,0.,0.,,12345\nGRID,2,,1.,0.,0.\nGRID,3,,1.,1.,0.\n\
        RBE2,10,1,123456,2\nRBE2,11,2,123456,3\nCONM2,20,3,,2.\nCELAS2,30,100.,1,6\nCELAS2,31,100.,1,4\nCELAS2,32,100.,1,5\nENDDATA\n";
    let model = resolve(&crate::nastran::parse_deck_str(chain, "c.bdf").unwrap(), &Params::default()).unwrap();
    let map = crate::fem::constraints::dof_map(&model).unwrap();
    // u_x(3) = u_x(1) − (y3 − y1) θz(1) = −θz(1): everything expressed on grid 1.
    let ux3 = map.terms(6 * model.grid_index(3).unwrap());
    assert_eq!(ux3.len(), 1, "{ux3:?}");
    assert_eq!(map.reduced_to_global()[ux3[0].0 as usize], 5);
    assert!((ux3[0].1 + 1.0).abs() < 1e-12);
    // A cycle of rigid elements is an error naming one of them.
    let cycle = "BEGIN BULK\nGRID,1\nGRID,2,,1.\nRBE2,10,1,1,2\nRBE2,11,2,1,1\nENDDATA\n";
    let model = resolve(&crate::nastran::parse_deck_str(cycle, "c.bdf").unwrap(), &Params::default()).unwrap();
    let e = crate::fem::constraints::dof_map(&model).unwrap_err().to_string();
    assert!(e.contains("RBE2 1"), "{e}");
    // A DOF dependent twice, or SPC'd and dependent.
    let twice = "BEGIN BULK\nGRID,1\nGRID,2,,1.\nGRID,3,,2.\nRBE2,10,1,1,2\nRBE2,11,3,1,2\nENDDATA\n";
    let model = resolve(&crate::nastran::parse_deck_str(twice, "c.bdf").unwrap(), &Params::default()).unwrap();
    assert!(crate::fem::constraints::dof_map(&model).unwrap_err().to_string().contains("already dependent"));
    let spc = "BEGIN BULK\nGRID,1\nGRID,2,,1.,,,,1\nRBE2,10,1,1,2\nENDDATA\n";
    let model = resolve(&crate::nastran::parse_deck_str(spc, "c.bdf").unwrap(), &Params::default()).unwrap();
    assert!(crate::fem::constraints::dof_map(&model).unwrap_err().to_string().contains("SPC"));
}

#[test]
fn small_example_airframe_free_free() {
    let mut text = Vec::new();
    let summary = crate::example_airframe::write_example_airframe(2_000, &mut text).unwrap();
    let (_, r) = solve(std::str::from_utf8(&text).unwrap(), Params::default(), 50.0);
    eprintln!("example airframe 2k: {} DOF, modes {:?}", r.n_dof, r.frequencies_hz);
    let elastic = r.frequencies_hz[6];
    assert!(r.frequencies_hz[..6].iter().all(|f| *f < 1e-3 * elastic), "{:?}", r.frequencies_hz);
    assert!((3.0..50.0).contains(&elastic), "{elastic}");
    // Rigid-body mass = the generator's total mass (structural + point masses).
    for k in 0..3 {
        let m = r.effective_mass.total[k];
        assert!((m - summary.total_mass_kg).abs() < 1e-6 * m, "{m} vs {}", summary.total_mass_kg);
    }
    // Free–free: the six rigid-body modes carry all of the effective mass; the elastic modes,
    // M-orthogonal to them, carry none.
    for k in 0..6 {
        let rigid: f64 = r.effective_mass.fraction[..6].iter().map(|f| f[k]).sum();
        assert!((rigid - 1.0).abs() < 1e-6, "direction {k}: {rigid}");
        assert!(r.effective_mass.fraction[6..].iter().all(|f| f[k] < 1e-6));
    }
}
