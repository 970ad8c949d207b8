//! `nrev correlate` (issue 17) on generated ground vibration tests of the example airframe.

use super::correlate_gen::{read_punch, write_test};
use super::{json, results, run_in, stderr};
use std::path::Path;

/// The 2 000-grid example airframe, its modes to 60 Hz as a punch file, and a test folder
/// generated from them (the truth is the deck itself).
fn setup(dir: &Path) -> super::correlate_gen::Modes {
    let out = run_in(dir, &["fem", "example-airframe", "deck.bdf", "--nodes", "2000"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let out =
        run_in(dir, &["fem", "modes", "deck.bdf", "--max-hz", "60", "--punch", "truth.pch", "--cache-dir", "cache"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let modes = read_punch(&std::fs::read_to_string(dir.join("truth.pch")).unwrap());
    write_test(&dir.join("gvt"), &modes, 17);
    modes
}

/// On the unchanged deck the FE modes of the band are identified (all but an unresolved
/// close pair) within 0.2 % and paired with MAC > 0.9, and the location finds nothing to explain; the report is written.
#[test]
fn r17_identifies_and_pairs_the_modes_of_an_unchanged_deck() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let modes = setup(dir);
    let out = run_in(dir, &["correlate", "deck.bdf", "gvt", "--json", "--out", "report", "--cache-dir", "cache"]);
    // NREV_R17_KEEP=DIR keeps the generated test and its report for a look.
    if let Ok(keep) = std::env::var("NREV_R17_KEEP") {
        let _ = std::process::Command::new("cp").args(["-r", &dir.display().to_string(), &keep]).status();
    }
    let v = json(&out);
    let fe: Vec<f64> = modes.eigenvalues.iter().map(|l| l.max(0.0).sqrt() / std::f64::consts::TAU).collect();
    let in_band: Vec<f64> = fe.iter().copied().filter(|f| *f > 3.5 && *f < 29.5).collect();
    let test: Vec<f64> =
        v["test_modes"].as_array().unwrap().iter().map(|m| m["frequency_hz"].as_f64().unwrap()).collect();
    eprintln!("FE modes in band {in_band:?}\ntest modes {test:?}");
    let pairs = v["pairs"].as_array().unwrap();
    // Modes closer than the half-power bandwidth (24.65 and 24.66 Hz here, 0.05% apart at
    // 1.2% damping) come out as one (MAC 0.92 with either); every identified mode pairs
    // within 0.2% and MAC > 0.9.
    assert_eq!(pairs.len(), test.len(), "{pairs:?}");
    // Within 5% of the band's top edge (28.8 Hz of 30) the modes above the band, seen
    // only through the upper residual, leave errors up to 1%.
    for p in pairs {
        assert!(p["mac"].as_f64().unwrap() > 0.9, "{p}");
        let tolerance = if p["fe_frequency_hz"].as_f64().unwrap() > 28.5 { 1.0 } else { 0.2 };
        assert!(p["frequency_error_pct"].as_f64().unwrap().abs() < tolerance, "{p}");
    }
    let matched = in_band.iter().filter(|f| test.iter().any(|t| ((t - *f) / *f).abs() < 2e-3)).count();
    assert!(matched as f64 >= 0.8 * in_band.len() as f64, "{matched} of {} FE modes identified", in_band.len());
    for m in v["test_modes"].as_array().unwrap() {
        let ci = m["ci95"]["frequency_hz"].as_array().unwrap();
        assert!(ci[0].as_f64().unwrap() <= m["frequency_hz"].as_f64().unwrap());
        // Modes merged with an unresolved neighbour (24.68 and 25.40 Hz) come out with
        // 1.4-1.9% damping and a complex shape (phase scatter > 0.1 rad): the others within 0.1%.
        if m["complexity_rad"].as_f64().unwrap() < 0.1 {
            assert!((m["damping_ratio"].as_f64().unwrap() - 0.012).abs() < 0.001, "{m}");
        }
    }
    let mut zetas: Vec<f64> =
        v["test_modes"].as_array().unwrap().iter().map(|m| m["damping_ratio"].as_f64().unwrap()).collect();
    zetas.sort_by(f64::total_cmp);
    assert!((zetas[zetas.len() / 2] - 0.012).abs() < 6e-4, "median damping {}", zetas[zetas.len() / 2]);
    assert!(v["location"]["off_pairs"].as_array().unwrap().is_empty(), "{}", v["location"]);
    assert!(v["location"]["summary"][0].as_str().unwrap().contains("no mismatch to locate"), "{}", v["location"]);
    assert!(v["fit"]["frf_nrmse_nominal_validation"].as_f64().unwrap() < 0.2, "{}", v["fit"]);
    for f in [
        "correlate.html",
        "correlate.md",
        "correlate.json",
        "stabilisation.png",
        "mac_nominal.png",
        "location_3d.png",
        "frf_worst1.png",
    ] {
        assert!(dir.join("report").join(f).exists(), "{f}");
    }
}

/// Bad data gets the bench contract's treatment: exit 2 and a message naming file,
/// dataset and field.
#[test]
fn r17_bad_test_data_names_file_dataset_and_field() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    setup(dir);
    let uff = std::fs::read_to_string(dir.join("gvt/shakers.uff")).unwrap();
    let toml = std::fs::read_to_string(dir.join("gvt/test.toml")).unwrap();
    let first_grid: String = toml.lines().find(|l| l.starts_with("grid = ")).unwrap().to_string();
    let nth_data_line = uff.lines().nth(13).unwrap().to_string();
    // Record 7 of the first dataset with a negative abscissa increment.
    let record7 = uff.lines().nth(8).unwrap().to_string();
    let decreasing = uff.replacen(&record7, &format!("{}{:>13.5E}{}", &record7[..43], -0.04, &record7[56..]), 1);
    let cases: Vec<(&str, String, String, &[&str])> = vec![
        (
            "NaN value",
            uff.replacen(&nth_data_line, &format!("{:>13}{}", "NaN", &nth_data_line[13..]), 1),
            toml.clone(),
            &["shakers.uff", "dataset 1", "record 12"],
        ),
        (
            "mismatched units",
            uff.replace("Acceleration         m/s^2", "Acceleration         g    "),
            toml.clone(),
            &["shakers.uff", "record 9 field 6", "mismatched units"],
        ),
        (
            "grid not in the deck",
            uff.clone(),
            toml.replacen(&first_grid, "grid = 987654", 1),
            &["test.toml", "987654", "not in the deck"],
        ),
        (
            "missing channel",
            uff.clone(),
            format!("{toml}\n[[sensor]]\nname = \"A99\"\n{first_grid}\ndirection = \"+X\"\nnode = 424242\n"),
            &["A99", "missing channel"],
        ),
        ("non-monotonic frequency", decreasing, toml.clone(), &["shakers.uff", "dataset 1", "record 7 field 5"]),
    ];
    for (what, bad_uff, bad_toml, needles) in cases {
        std::fs::write(dir.join("gvt/shakers.uff"), &bad_uff).unwrap();
        std::fs::write(dir.join("gvt/test.toml"), &bad_toml).unwrap();
        let out = run_in(dir, &["correlate", "deck.bdf", "gvt", "--out", "bad", "--cache-dir", "cache"]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{what}: {err}");
        for n in needles {
            assert!(err.contains(n), "{what}: `{n}` not in {err}");
        }
    }
}

/// A 60 kg mass the deck lacks (on the tail boom): `nrev correlate` names it as a
/// concentrated mass near its grid, the updated model (re-solved) fits the test better than
/// the nominal on the held-out data, and `nrev fem modes` reads the deck with the include
/// (`updated_model.bdf`) and finds the updated model's frequencies.
#[test]
fn r17_names_a_missing_mass_and_fem_modes_reads_the_updated_include() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let out = run_in(dir, &["fem", "example-airframe", "deck.bdf", "--nodes", "2000"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let deck = std::fs::read_to_string(dir.join("deck.bdf")).unwrap();
    // The highest grid near x = 10 m (GRID lines: id, cp, x, y, z in small fields).
    let field = |l: &str, k: usize| l.get(8 * k..(8 * k + 8).min(l.len())).unwrap_or("").trim().to_string();
    let (grid, at) = deck
        .lines()
        .filter(|l| l.starts_with("GRID "))
        .map(|l| {
            let id: u32 = field(l, 1).parse().unwrap();
            (id, [3, 4, 5].map(|k| nrev::nastran::parse_real(&field(l, k)).unwrap_or(0.0)))
        })
        .filter(|(id, x)| *id >= 1001 && (x[0] - 10.0).abs() < 0.3)
        .max_by(|a, b| a.1[2].total_cmp(&b.1[2]))
        .unwrap();
    std::fs::write(
        dir.join("truth.bdf"),
        deck.replacen("ENDDATA", &format!("CONM2   90001   {grid:<8}        60.\nENDDATA"), 1),
    )
    .unwrap();
    let out =
        run_in(dir, &["fem", "modes", "truth.bdf", "--max-hz", "60", "--punch", "truth.pch", "--cache-dir", "cache"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let modes = read_punch(&std::fs::read_to_string(dir.join("truth.pch")).unwrap());
    write_test(&dir.join("gvt"), &modes, 23);
    let out = run_in(dir, &["correlate", "deck.bdf", "gvt", "--json", "--out", "report", "--cache-dir", "cache"]);
    let v = json(&out);
    if let Ok(keep) = std::env::var("NREV_R17_KEEP") {
        let _ = std::process::Command::new("cp").args(["-r", &dir.display().to_string(), &keep]).status();
    }
    let changes = v["changes"].as_array().unwrap();
    eprintln!("changes {changes:?}\nfit {}", v["fit"]);
    let first = &changes[0];
    assert_eq!(first["name"], "concentrated_mass", "{changes:?}");
    let named: u32 = first["where"].as_str().unwrap().trim_start_matches("grid ").parse().unwrap();
    let named_at = deck
        .lines()
        .find(|l| l.starts_with("GRID ") && field(l, 1).parse::<u32>().ok() == Some(named))
        .map(|l| [3, 4, 5].map(|k| nrev::nastran::parse_real(&field(l, k)).unwrap_or(0.0)))
        .unwrap();
    let distance = (0..3).map(|i| (named_at[i] - at[i]).powi(2)).sum::<f64>().sqrt();
    assert!(distance < 0.6, "named grid {named} is {distance:.2} m from grid {grid}");
    let mass = first["params"]["mass_kg"].as_f64().unwrap();
    assert!((mass - 60.0).abs() < 18.0, "{first}");
    for key in ["name", "where", "params", "ci95", "evidence"] {
        assert!(!first[key].is_null(), "{key}");
    }
    let fit = &v["fit"];
    for key in [
        "frequency_rms_error_pct_nominal",
        "frequency_rms_error_pct_updated",
        "mean_mac_nominal",
        "mean_mac_updated",
        "frf_nrmse_nominal_validation",
        "frf_nrmse_updated_validation",
    ] {
        assert!(fit[key].is_number(), "{key}: {fit}");
    }
    let f = |k: &str| fit[k].as_f64().unwrap();
    assert!(f("frequency_rms_error_pct_updated") < 0.5 * f("frequency_rms_error_pct_nominal"), "{fit}");
    assert!(f("mean_mac_updated") >= f("mean_mac_nominal") - 1e-3, "{fit}");
    assert!(f("frf_nrmse_updated_fit") < f("frf_nrmse_nominal_fit"), "{fit}");
    assert!(f("frf_nrmse_updated_validation") < f("frf_nrmse_nominal_validation"), "{fit}");
    // Per accepted step of the selection: χ² and the held-out FRF error go down.
    let accepted: Vec<&serde_json::Value> =
        v["updating"]["steps"].as_array().unwrap().iter().filter(|s| s["accepted"] == true).collect();
    assert!(accepted.len() >= 2, "{}", v["updating"]["steps"]);
    for w in accepted.windows(2) {
        let g = |s: &serde_json::Value, k: &str| s[k].as_f64().unwrap();
        assert!(g(w[1], "chi2") < g(w[0], "chi2"), "{} then {}", w[0], w[1]);
        assert!(g(w[1], "frf_nrmse_validation") < g(w[0], "frf_nrmse_validation"), "{} then {}", w[0], w[1]);
        assert!(g(w[1], "frf_nrmse_fit") < g(w[0], "frf_nrmse_fit"), "{} then {}", w[0], w[1]);
    }
    // The include beside the original deck (`--include`), or INCLUDEd by the deck, or the
    // standalone updated deck: nrev fem modes finds the updated model's frequencies.
    let include = std::fs::read_to_string(dir.join("report/updated.bdf")).unwrap();
    assert!(include.starts_with("$NREV UPDATE") && include.contains("CONM2"), "{include}");
    std::fs::write(dir.join("with_update.bdf"), deck.replacen("ENDDATA", "INCLUDE 'report/updated.bdf'\nENDDATA", 1))
        .unwrap();
    let updated_hz = |deck: &[&str]| -> Vec<f64> {
        let mut args = vec!["fem", "modes"];
        args.extend_from_slice(deck);
        args.extend_from_slice(&["--max-hz", "75", "--json", "--cache-dir", "cache"]);
        json(&run_in(dir, &args))["frequencies_hz"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
    };
    let nominal_hz = updated_hz(&["deck.bdf"]);
    let pairs_updated = v["updating"]["pairs_updated"].as_array().unwrap();
    assert!(!pairs_updated.is_empty());
    for deck in
        [&["deck.bdf", "--include", "report/updated.bdf"][..], &["with_update.bdf"], &["report/updated_model.bdf"]]
    {
        let solved = updated_hz(deck);
        for p in pairs_updated {
            let fe = p["fe"].as_u64().unwrap() as usize;
            let hz = p["fe_frequency_hz"].as_f64().unwrap();
            assert!((solved[fe - 1] - hz).abs() < 1e-6 * hz, "{deck:?} mode {fe}: {} vs {hz}", solved[fe - 1]);
        }
    }
    // … and they are not the nominal ones (a 60 kg mass moves the boom modes).
    let moved = pairs_updated.iter().any(|p| {
        let fe = p["fe"].as_u64().unwrap() as usize;
        (nominal_hz[fe - 1] - p["fe_frequency_hz"].as_f64().unwrap()).abs() > 1e-3 * nominal_hz[fe - 1]
    });
    assert!(moved, "the updated modes equal the nominal ones");
    // A missing include file is a clear input error.
    let out = run_in(dir, &["fem", "modes", "deck.bdf", "--include", "nowhere.bdf", "--max-hz", "20"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("nowhere.bdf"), "{}", stderr(&out));
    assert!(dir.join("report/mac_updated.png").exists());
    // nrev airframe reads the include beside the deck: the added mass on the boom moves its
    // response, and reading it INCLUDEd by a deck gives the same numbers.
    let airframe = |args: &[&str]| {
        let mut a = vec!["airframe", "--deck"];
        a.extend_from_slice(args);
        a.push("--json");
        json(&run_in(dir, &a))
    };
    let key = "seat_accel_baseline_mps2";
    let nominal = airframe(&["deck.bdf"])[key].as_f64().unwrap();
    let with_include = airframe(&["deck.bdf", "--include", "report/updated.bdf"]);
    let updated = with_include[key].as_f64().unwrap();
    assert!(updated.is_finite() && (updated - nominal).abs() > 1e-6 * nominal, "{nominal} vs {updated}");
    let included = airframe(&["with_update.bdf"])[key].as_f64().unwrap();
    assert!((included - updated).abs() <= 1e-9 * updated, "{included} vs {updated}");
    // An airframe study with `[airframe] include`: one factorial sample at nrev airframe's
    // defaults stores the same response.
    let job = "[study]\nname = \"upd\"\nmodel = \"airframe\"\ndesign = \"factorial\"\nseed = 1\n\n[airframe]\ndeck = \"deck.bdf\"\ninclude = [\"report/updated.bdf\"]\n\n[parameters]\nforcing_n = { grid = [20000.0] }\nfriction_n = 500.0\n";
    std::fs::write(dir.join("upd.toml"), job).unwrap();
    let out = run_in(dir, &["run", "upd.toml", "--db", "upd.sqlite"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let rows = results(dir, "upd.sqlite", "upd");
    assert_eq!(rows.len(), 1, "{rows:?}");
    let stored = rows[0]["outputs"][key].as_f64().unwrap();
    assert!((stored - updated).abs() <= 1e-9 * updated, "study {stored} vs nrev airframe --include {updated}");
}
