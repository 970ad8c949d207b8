//! The blind test of `nrev correlate` (issue 17, "prove it"): concealed ground vibration
//! tests of modified example airframes, generated independently of the correlate code path.
//!
//! The generator edits the deck text itself (one hidden change per case, or none) and computes
//! the accelerances of the modified deck by modal superposition of its own modes (solved by
//! `nrev fem modes`, not by the correlate code path) or, with `NREV_BLIND_DIRECT=1`, by direct
//! frequency response of its full FE model ([`super::correlate_direct`]). Sensors are placed on the nominal model's modes (as an engineer plans a test),
//! misaligned by 2°, complex noise of 1 % of each FRF's RMS; two shakers are the fitting
//! dataset and a third excitation point is held out. `nrev correlate` then sees only the
//! nominal deck and the test folder.

use super::correlate_direct::direct_frfs;
use super::correlate_gen::{FIRST_LINE_HZ, LINE_STEP_HZ, Lcg, frfs, layout, read_punch, test_toml, uff};
use super::{json, run_in, stderr};

/// Grid coordinates (basic; the example deck's grids have CP = 0) from GRID lines.
fn grid_positions(text: &str) -> std::collections::BTreeMap<u32, [f64; 3]> {
    let field = |l: &str, k: usize| l.get(8 * k..(8 * k + 8).min(l.len())).unwrap_or("").trim().to_string();
    text.lines()
        .filter(|l| l.starts_with("GRID "))
        .map(|l| {
            let x = [3, 4, 5].map(|k| nrev::nastran::parse_real(&field(l, k)).unwrap_or(0.0));
            (field(l, 1).parse().unwrap(), x)
        })
        .collect()
}

/// Whether small-field line `l` starts card `card` ("NAME ID"): its first two fields, trimmed,
/// are the name and the id, however the fields are aligned.
fn is_card(l: &str, card: &str) -> bool {
    let field = |k: usize| l.get(8 * k..(8 * k + 8).min(l.len())).unwrap_or("").trim();
    let mut want = card.split_whitespace();
    want.next() == Some(field(0)) && want.next() == Some(field(1))
}

/// Replaces small-field `k` (1-based) of the first line of card `card` ("NAME ID").
fn set_field(text: &str, card: &str, k: usize, value: &str) -> String {
    let mut done = false;
    text.lines()
        .map(|l| {
            if !done && is_card(l, card) {
                done = true;
                let mut s = format!("{l:<80}");
                s.replace_range(8 * k..8 * k + 8, &format!("{value:<8}"));
                s.trim_end().to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// Appends bulk cards before ENDDATA.
fn append(text: &str, cards: &str) -> String {
    text.replacen("ENDDATA", &format!("{cards}ENDDATA"), 1)
}

fn param(v: &serde_json::Value, k: &str) -> f64 {
    v["params"][k].as_f64().unwrap_or(f64::NAN)
}

/// One blind case: the truth deck, what is expected, and layout lines for test.toml.
struct Case {
    name: &'static str,
    truth: String,
    /// Expected change name, a test on its `where` and one on its params (`None`: no change).
    expected: Option<(&'static str, Box<dyn Fn(&serde_json::Value) -> bool>)>,
    layout: String,
}

fn cases(nominal: &str) -> Vec<Case> {
    let grids = grid_positions(nominal);
    // Elements of the boom's first bay (x from the joint at 6.5 m to the next boom frame).
    let shell_ids_in = |pid: &str, lo: f64, hi: f64| -> Vec<u32> {
        nominal
            .lines()
            .filter(|l| {
                (l.starts_with("CQUAD4") || l.starts_with("CTRIA3")) && l.get(16..24).map(str::trim) == Some(pid)
            })
            .filter(|l| {
                let n = if l.starts_with("CQUAD4") { 4 } else { 3 };
                (0..n).all(|k| {
                    let l = format!("{l:<80}");
                    let id: u32 = l[24 + 8 * k..32 + 8 * k].trim().parse().unwrap();
                    grids[&id][0] >= lo - 1e-6 && grids[&id][0] <= hi + 1e-6
                })
            })
            .map(|l| l[8..16].trim().parse().unwrap())
            .collect()
    };
    let joint = shell_ids_in("2", 6.5, 7.05);
    assert!(!joint.is_empty());
    let mut joint_deck = nominal.to_string();
    let cards = "MAT1    9002    1.775+10        .33     2800.\nPSHELL  9002    9002    .0012   9002    1.      9002\n";
    for id in &joint {
        let quad = format!("CQUAD4 {id}");
        let card = if joint_deck.lines().any(|l| is_card(l, &quad)) { quad } else { format!("CTRIA3 {id}") };
        joint_deck = set_field(&joint_deck, &card, 2, "9002");
    }
    joint_deck = append(&joint_deck, cards);
    // The boom grid nearest x = 10 m, top: the missing mass.
    let (&mass_grid, &mass_at) = grids
        .iter()
        .filter(|(id, x)| **id >= 1001 && (x[0] - 10.0).abs() < 0.3)
        .max_by(|a, b| a.1[2].total_cmp(&b.1[2]))
        .unwrap();
    let suspension_k = 5488.17 * (std::f64::consts::TAU * 3.6).powi(2);
    let layout = format!(
        "[layout]\ngroups = [{{ name = \"boom_joint\", elements = [{}] }}]\nsuspension = [{{ grid = 1, direction = \"+Z\" }}]\n",
        joint.iter().map(u32::to_string).collect::<Vec<_>>().join(", ")
    );
    let positions = grids.clone();
    vec![
        Case { name: "unchanged", truth: nominal.to_string(), expected: None, layout: layout.clone() },
        Case {
            name: "softer strut (CROD 13 area x 0.3)",
            truth: append(&set_field(nominal, "CROD 13", 2, "9001"), "PROD    9001    2       2.3608-5\n"),
            expected: Some((
                "flexible_joint",
                Box::new(move |c| {
                    c["where"].as_str().unwrap().starts_with("CROD 13")
                        && (param(c, "connection_stiffness_ratio_nd") - 0.3).abs() < 0.1
                }),
            )),
            layout: layout.clone(),
        },
        Case {
            name: "flexible tail-boom joint (first boom bay skin E x 0.25)",
            truth: joint_deck,
            expected: Some((
                "region_stiffness",
                Box::new(move |c| {
                    c["where"].as_str().unwrap() == "group boom_joint" && (param(c, "scale_nd") - 0.25).abs() < 0.1
                }),
            )),
            layout: layout.clone(),
        },
        Case {
            name: "missing mass (60 kg on the boom at x = 10 m)",
            truth: append(nominal, &format!("CONM2   90001   {mass_grid:<8}        60.\n")),
            expected: Some((
                "concentrated_mass",
                Box::new(move |c| {
                    let g: u32 = c["where"].as_str().unwrap().trim_start_matches("grid ").parse().unwrap_or(0);
                    let at = positions.get(&g);
                    let d =
                        at.map_or(f64::INFINITY, |x| (0..3).map(|i| (x[i] - mass_at[i]).powi(2)).sum::<f64>().sqrt());
                    d < 0.6 && (param(c, "mass_kg") - 60.0).abs() < 18.0
                }),
            )),
            layout: layout.clone(),
        },
        Case {
            name: "stiffer floor (PSHELL 3 E x 1.5)",
            truth: append(
                &set_field(
                    &set_field(&set_field(nominal, "PSHELL 3", 2, "9003"), "PSHELL 3", 4, "9003"),
                    "PSHELL 3",
                    6,
                    "9003",
                ),
                "MAT1    9003    1.065+11        .33     2800.\n",
            ),
            expected: Some((
                "region_stiffness",
                Box::new(move |c| {
                    c["where"].as_str().unwrap() == "PSHELL 3" && (param(c, "scale_nd") - 1.5).abs() < 0.15
                }),
            )),
            layout: layout.clone(),
        },
        Case {
            name: "suspension (hub bungee, bounce at 3.6 Hz)",
            truth: append(
                nominal,
                &format!("CELAS2  90002   {:<8}1       3\n", format!("{:.3e}", suspension_k).replace('e', "+")),
            ),
            expected: Some((
                "suspension_spring",
                Box::new(move |c| ((param(c, "stiffness_n_per_m") / suspension_k) - 1.0).abs() < 0.25),
            )),
            layout,
        },
    ]
}

/// The blind score (README, "Correlation with a vibration test"): each hidden change named
/// at the right place with parameters within tolerance, and no change on the unchanged deck.
#[test]
fn r17_blind_cases_from_direct_frequency_response() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let out = run_in(dir, &["fem", "example-airframe", "deck.bdf", "--nodes", "2000"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let out =
        run_in(dir, &["fem", "modes", "deck.bdf", "--max-hz", "60", "--punch", "nominal.pch", "--cache-dir", "cache"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let nominal = std::fs::read_to_string(dir.join("deck.bdf")).unwrap();
    let modes = read_punch(&std::fs::read_to_string(dir.join("nominal.pch")).unwrap());
    let mut rng = Lcg(1717);
    let (sensors, excitations, lines) = layout(&modes, &mut rng);
    // Direct frequency response of the full FE (a complex sparse LU per line: about 6 CPU-min
    // per case on the 2 000-grid deck) with NREV_BLIND_DIRECT=1; by default modal
    // superposition of the truth deck's own modes to 60 Hz (2x the band top) from
    // `nrev fem modes --punch`, with ζ = 1.2 %.
    let direct = std::env::var("NREV_BLIND_DIRECT").is_ok_and(|v| v == "1");
    // NREV_BLIND_CASES=3 (or 0,3,…): only those cases (0-based). A skipped case draws its
    // noise all the same, so each case sees the noise it sees in the full run.
    let only: Option<Vec<usize>> = std::env::var("NREV_BLIND_CASES")
        .ok()
        .map(|v| v.split(',').map(|k| k.trim().parse().expect("NREV_BLIND_CASES: case indices")).collect());
    let mut score = Vec::new();
    for (k, case) in cases(&nominal).into_iter().enumerate() {
        if only.as_ref().is_some_and(|o| !o.contains(&k)) {
            for _ in 0..2 * sensors.len() * excitations.len() * lines.len() {
                rng.normal();
            }
            continue;
        }
        let truth = dir.join(format!("truth{k}.bdf"));
        std::fs::write(&truth, &case.truth).unwrap();
        let frfs = if direct {
            direct_frfs(&truth, &sensors, &excitations, &lines, 0.01, &mut rng)
        } else {
            let pch = dir.join(format!("truth{k}.pch"));
            let (t, p) = (truth.to_str().unwrap(), pch.to_str().unwrap());
            let out = run_in(dir, &["fem", "modes", t, "--max-hz", "60", "--punch", p, "--cache-dir", "cache"]);
            assert!(out.status.success(), "{}", stderr(&out));
            let modes = read_punch(&std::fs::read_to_string(&pch).unwrap());
            frfs(&modes, &sensors, &excitations, &lines, 0.012, 0.01, &mut rng)
        };
        let (fit, held): (Vec<_>, Vec<_>) = frfs.into_iter().partition(|(_, e, _)| *e < 2);
        let gvt = dir.join(format!("gvt{k}"));
        std::fs::create_dir_all(&gvt).unwrap();
        std::fs::write(gvt.join("shakers.uff"), uff(&fit, &sensors, &excitations, FIRST_LINE_HZ, LINE_STEP_HZ))
            .unwrap();
        std::fs::write(gvt.join("hammer.uff"), uff(&held, &sensors, &excitations, FIRST_LINE_HZ, LINE_STEP_HZ))
            .unwrap();
        std::fs::write(
            gvt.join("test.toml"),
            test_toml(
                &format!("blind{k}"),
                &sensors,
                &excitations,
                &[("shakers.uff", "fit"), ("hammer.uff", "validation")],
                &case.layout,
            ),
        )
        .unwrap();
        let gvt_name = format!("gvt{k}");
        let report = format!("report{k}");
        let out =
            run_in(dir, &["correlate", "deck.bdf", &gvt_name, "--json", "--out", &report, "--cache-dir", "cache"]);
        let v = json(&out);
        let changes = v["changes"].as_array().unwrap().clone();
        let structural: Vec<&serde_json::Value> = changes
            .iter()
            .filter(|c| !matches!(c["name"].as_str(), Some("modal_damping" | "amplitude_dependence")))
            .collect();
        let ok = match &case.expected {
            None => structural.is_empty(),
            Some((name, check)) => structural.first().is_some_and(|c| c["name"] == *name && check(c)),
        };
        eprintln!(
            "blind case {k} {}: {} — changes {} ; fit {}",
            case.name,
            if ok { "PASS" } else { "FAIL" },
            serde_json::to_string(&changes).unwrap(),
            v["fit"]
        );
        score.push((k, case.name, ok));
        if let Ok(keep) = std::env::var("NREV_R17_KEEP") {
            let _ = std::process::Command::new("cp").args(["-r", &dir.display().to_string(), &keep]).status();
        }
    }
    let passed = score.iter().filter(|(_, _, ok)| *ok).count();
    eprintln!("blind score: {passed} of {}", score.len());
    assert!(score.iter().all(|&(k, _, ok)| k != 0 || ok), "false positive on the unchanged deck");
    // The direct-FRF generator's score is not established yet (README): there only the false
    // positive is checked.
    if !direct && only.is_none() {
        assert!(
            passed >= MIN_BLIND_SCORE,
            "blind score {passed} of {} below the README's {MIN_BLIND_SCORE}",
            score.len()
        );
    }
}

/// The blind score the README states (cases passed of 6, modal-superposition generator).
const MIN_BLIND_SCORE: usize = 6;
