use super::*;

/// nrev's reader against pyNastran 1.4.1 (its own venv: it needs numpy < 2) on generated
/// decks in every format, on the validation decks and on the real decks of
/// `../shared/data/nastran-real/`: every value to 1e-9
/// (tests/pynastran/). `.ci/run` installs pyNastran and sets `NREV_PYNASTRAN_PYTHON`;
/// without it the test fails under `CI=true` and prints SKIPPED elsewhere.
#[test]
fn r5_reader_agrees_with_pynastran() {
    let Ok(python) = std::env::var("NREV_PYNASTRAN_PYTHON") else {
        skip("r5_reader_agrees_with_pynastran", "NREV_PYNASTRAN_PYTHON is not set; .ci/run installs pyNastran");
        return;
    };
    let here = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let dir = tempfile::tempdir().unwrap();
    let mut decks: Vec<PathBuf> = Vec::new();
    for seed in 1..=4u64 {
        for (name, style) in [
            ("mixed", nastran_deckgen::Style::Mixed),
            ("small", nastran_deckgen::Style::Small),
            ("large", nastran_deckgen::Style::Large),
            ("free", nastran_deckgen::Style::Free),
        ] {
            let mut rng = nastran_deckgen::Rng(seed);
            let cards =
                nastran_deckgen::gen_deck(&mut rng, &nastran_deckgen::Sizes { grids: 40, elements: 80, coords: true });
            let path = dir.path().join(format!("s{seed}_{name}.bdf"));
            std::fs::write(&path, nastran_deckgen::render_deck(&mut rng, &cards, style)).unwrap();
            decks.push(path);
        }
    }
    for entry in std::fs::read_dir(here.join("decks")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "bdf") {
            decks.push(path);
        }
    }
    // The real third-party decks (issue 18): the same values from the same decks.
    // pyNastran 1.4.1 rejects the MSC deck's `PARAM,EXTOUT,MATRIXPCH` (MSC accepts it), so
    // that case is left out.
    decks
        .extend(super::decks::real_decks().into_iter().filter(|c| c.case != "ekm_test1_grdset_suport").map(|c| c.path));
    for deck in &decks {
        let ours = dir.path().join("ours.json");
        std::fs::write(&ours, nastran_dump::dump(deck).unwrap()).unwrap();
        let theirs = Command::new(&python).arg(here.join("pynastran/check.py")).arg(deck).output().unwrap();
        assert!(theirs.status.success(), "pyNastran failed on {}: {}", deck.display(), stderr(&theirs));
        let theirs_path = dir.path().join("theirs.json");
        std::fs::write(&theirs_path, &theirs.stdout).unwrap();
        let compared = Command::new(&python)
            .arg(here.join("pynastran/compare.py"))
            .arg(&ours)
            .arg(&theirs_path)
            .arg(deck)
            .output()
            .unwrap();
        assert!(compared.status.success(), "{}", stdout(&compared));
        print!("{}", stdout(&compared));
    }
}

fn modes_json(dir: &Path, args: &[&str]) -> Value {
    let mut all = vec!["fem", "modes"];
    all.extend_from_slice(args);
    all.push("--json");
    json(&run_in(dir, &all))
}

/// The example airframe: frequencies ascending with six rigid-body modes, its first elastic
/// modes against MYSTRAN's on the same deck, the cache, and a punch round trip.
#[test]
fn r5_example_airframe_modes_cache_and_punch() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_in(dir.path(), &["fem", "example-airframe", "small.bdf", "--nodes", "2000"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let first = modes_json(dir.path(), &["small.bdf"]);
    assert_eq!(first["source"], "solved");
    let f: Vec<f64> = first["frequencies_hz"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert!(f.windows(2).all(|w| w[0] <= w[1]), "ascending");
    assert!(f[..6].iter().all(|v| *v < 0.05), "six rigid-body modes: {:?}", &f[..6]);
    assert!(f[6] > 0.5 && *f.last().unwrap() < 50.0);
    // MYSTRAN (tests/decks/mystran_reference.json) on the same 2,000-node deck.
    let reference: Value = serde_json::from_str(include_str!("../decks/mystran_reference.json")).unwrap();
    let small = reference
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["deck"].as_str().unwrap().contains("example_airframe_small"))
        .unwrap();
    let mystran: Vec<f64> =
        small["frequencies_hz"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).filter(|f| *f > 0.5).collect();
    for (ours, theirs) in f[6..11].iter().zip(&mystran) {
        assert!((ours - theirs).abs() < 0.02 * theirs, "{ours} Hz vs MYSTRAN {theirs} Hz");
    }
    let (dofs, grids) = (first["dof_count"].as_u64().unwrap(), first["n_grids"].as_u64().unwrap());
    assert!(dofs > 5 * grids && dofs <= 6 * grids, "{dofs} DOF for {grids} grids");
    let again = modes_json(dir.path(), &["small.bdf", "--punch", "small.pch"]);
    assert_eq!(again["source"], "cache");
    let g: Vec<f64> = again["frequencies_hz"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(f.len(), g.len());
    let imported = modes_json(dir.path(), &["small.bdf", "--from-punch", "small.pch"]);
    assert_eq!(imported["source"], "punch");
    for (a, b) in imported["frequencies_hz"].as_array().unwrap().iter().zip(&f) {
        assert!((a.as_f64().unwrap() - b).abs() <= 1e-5 * b.max(1.0));
    }
}

/// The validation decks against MYSTRAN's frequencies (lumped mass on both sides), each to a
/// few times the difference the README documents.
#[test]
fn r5_validation_decks_agree_with_mystran() {
    let reference: Value = serde_json::from_str(include_str!("../decks/mystran_reference.json")).unwrap();
    let decks = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/decks");
    let dir = tempfile::tempdir().unwrap();
    for r in reference.as_array().unwrap() {
        let name = Path::new(r["deck"].as_str().unwrap()).file_name().unwrap().to_str().unwrap().to_string();
        if name.starts_with("example_airframe") {
            continue;
        }
        let mystran: Vec<f64> =
            r["frequencies_hz"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).filter(|f| *f > 0.5).collect();
        // Above MYSTRAN's last mode by more than the largest documented difference.
        let max = mystran.last().unwrap() * 1.05;
        let max = format!("{max}");
        let args = [decks.join(&name).to_str().unwrap().to_string(), "--max-hz".into(), max, "--no-cache".into()];
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let ours = modes_json(dir.path(), &args);
        let f: Vec<f64> = ours["frequencies_hz"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .filter(|f| *f > 0.5)
            .collect();
        // Largest difference to MYSTRAN (%) the README documents per deck, and the tolerance
        // (1.3–3× that): bars identical to MYSTRAN's printed digits (the free–free bar's five
        // rigid modes are below the 0.5 Hz cut); plates against MIN4/MIN3 (≤ 0.49 %); the
        // CHEXA bar's bending and axial modes ≤ 0.80 % and its torsion mode −5.76 % (791.6 Hz
        // vs 840.0 Hz, St-Venant 817.6 Hz: incompatible modes against MYSTRAN's 2×2×2 Gauss
        // with averaged shear strains, errors on opposite sides); the mixed deck's coarse
        // 10×10 CQUAD4 panel (DKMQ, converging from below with lumped mass) −0.89 … −4.44 %
        // in its first six modes.
        let (tolerance_pct, n_compared) = match name.as_str() {
            "rod_fixed_free.bdf" | "cantilever_cbar.bdf" | "free_free_cbar.bdf" => (1e-3, mystran.len()),
            "ss_plate_cquad4.bdf" | "ss_plate_ctria3.bdf" => (1.0, mystran.len()),
            "solid_cantilever_chexa.bdf" => (2.0, mystran.len()),
            "mixed_constrained.bdf" => (6.0, 6),
            other => panic!("{other}: no documented agreement with MYSTRAN; add it to the README and here"),
        };
        assert!(f.len() >= n_compared.min(mystran.len()), "{name}: {} modes, MYSTRAN {}", f.len(), mystran.len());
        for (k, (a, b)) in f.iter().zip(&mystran).take(n_compared).enumerate() {
            let difference_pct = 100.0 * (a - b) / b;
            eprintln!("{name} mode {k}: {a} vs MYSTRAN {b}: {difference_pct:+.4}%");
            if name == "solid_cantilever_chexa.bdf" && k == 4 {
                assert!((-6.5..-5.0).contains(&difference_pct), "{name} torsion mode: {a} Hz vs MYSTRAN {b} Hz");
                continue;
            }
            assert!(difference_pct.abs() <= tolerance_pct, "{name} mode {k}: {a} Hz vs MYSTRAN {b} Hz");
        }
    }
}

#[test]
fn r5_bad_decks_name_file_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("bad.bdf"), "BEGIN BULK\nGRID    1               0.0     0.0     0.0\nGRID    x1              1.0     0.0     0.0\nENDDATA\n").unwrap();
    let out = run_in(dir.path(), &["fem", "modes", "bad.bdf"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let message = stderr(&out);
    assert!(message.contains("bad.bdf:3") && message.contains("GRID"), "{message}");
    let out = run_in(dir.path(), &["fem", "modes", "missing.bdf"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("missing.bdf"));
}

/// Issue 14: a solve the Sturm count says is incomplete is never cached, so `nrev fem modes`
/// fails (exit 1) on it every time, with the cache and without. `one_spoint.bdf` (one scalar
/// point, a spring and a mass) with the dense recovery switched off: the Sturm count says one
/// mode, Lanczos finds none. With the recovery (the default) the mode is exact and cached, and
/// a cache hit reports what the solve reported (Sturm count, the dense-recovery note). A punch
/// left without its record is not an entry.
#[test]
fn r14_incomplete_solve_is_never_cached() {
    let dir = tempfile::tempdir().unwrap();
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/decks/one_spoint.bdf");
    let deck = deck.to_str().unwrap();
    let cache = dir.path().join(".nrev-cache");
    let cached = |ext: &str| -> Vec<PathBuf> {
        std::fs::read_dir(&cache)
            .map(|d| d.flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|e| e == ext)).collect())
            .unwrap_or_default()
    };
    let lanczos_only = ["fem", "modes", deck, "--dense-max-dof", "0"];
    let refuses = |args: &[&str]| {
        let out = run_in(dir.path(), args);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {}", stderr(&out));
        assert!(stderr(&out).contains("Sturm check: 1 modes lie in the band, 0 were found"), "{}", stderr(&out));
    };
    for args in [&lanczos_only[..], &lanczos_only[..], &[&lanczos_only[..], &["--no-cache"]].concat()] {
        refuses(args);
        assert!(cached("pch").is_empty() && cached("json").is_empty(), "incomplete modes cached");
    }
    let exact = (4.0e4f64 / 2.5).sqrt() / std::f64::consts::TAU;
    let mut notes = Vec::new();
    for source in ["solved", "cache"] {
        let v = modes_json(dir.path(), &[deck]);
        assert_eq!(v["source"], source);
        let f = v["frequencies_hz"].as_array().unwrap();
        assert_eq!(f.len(), 1, "{v}");
        assert!((f[0].as_f64().unwrap() - exact).abs() < 1e-6 * exact, "{f:?} vs {exact}");
        assert_eq!(v["diagnostics"]["termination"], "Converged");
        assert_eq!(v["diagnostics"]["sturm_count_below_max"], 1);
        notes.push(v["diagnostics"]["notes"].clone());
    }
    assert!(notes[0].as_array().unwrap()[0].as_str().unwrap().contains("dense solve"), "{notes:?}");
    assert_eq!(notes[0], notes[1], "a cache hit reports the solve's notes");
    assert_eq!((cached("pch").len(), cached("json").len()), (1, 1));
    // A complete entry now exists for this deck and request: it is what a later run loads.
    assert_eq!(modes_json(dir.path(), &lanczos_only[2..])["source"], "cache");
    // Without its record the punch is not loaded: the Lanczos-only solve fails again.
    std::fs::remove_file(&cached("json")[0]).unwrap();
    refuses(&lanczos_only);
}

/// Issue 14: MYSTRAN at 77d970d puts CONM2 masses on the wrong grids when the GRID cards are
/// not in ascending id order (its issue #150), so every deck behind a committed MYSTRAN
/// reference (tests/decks, the 2 000- and 8 000-node example airframes, the shipped 30 000-node
/// one) must have them in order; `tests/mystran/grid_order.py` checks it, independently of
/// nrev's reader.
#[test]
fn r14_mystran_reference_decks_have_ascending_grids() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let reference: Value = serde_json::from_str(include_str!("../decks/mystran_reference.json")).unwrap();
    let mut decks: Vec<PathBuf> = Vec::new();
    for entry in reference.as_array().unwrap() {
        let deck = entry["deck"].as_str().unwrap();
        let path = root.join("tests").join(deck);
        if path.exists() {
            decks.push(path);
            continue;
        }
        // The example airframes are not committed at these sizes: generated as they were.
        let nodes = if deck.contains("example_airframe_small") { "2000" } else { "8000" };
        assert!(deck.contains("example_airframe"), "{deck}: reference deck missing");
        let path = dir.path().join(format!("airframe_{nodes}.bdf"));
        let out = run_in(dir.path(), &["fem", "example-airframe", path.to_str().unwrap(), "--nodes", nodes]);
        assert!(out.status.success(), "{}", stderr(&out));
        decks.push(path);
    }
    decks.push(root.join("jobs/airframe/example_airframe.bdf"));
    let out = std::process::Command::new("python3")
        .arg(root.join("tests/mystran/grid_order.py"))
        .args(&decks)
        .output()
        .expect("python3 runs");
    let report = stdout(&out);
    println!("{report}");
    assert!(out.status.success(), "GRID cards out of order:\n{report}{}", stderr(&out));
    assert_eq!(report.lines().filter(|l| l.ends_with(" ascending")).count(), decks.len(), "{report}");
    // The check itself: GRID 2 before GRID 1 fails with CONM2, is only reported without.
    let check = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        let out = std::process::Command::new("python3")
            .arg(root.join("tests/mystran/grid_order.py"))
            .arg(&path)
            .output()
            .expect("python3 runs");
        (out.status.code(), stdout(&out))
    };
    let grids = "BEGIN BULK\nGRID    2               1.      0.      0.\nGRID,1,,0.,0.,0.\n";
    let (code, text) = check("swapped_conm2.bdf", &format!("{grids}CONM2   1       1               2.\nENDDATA\n"));
    assert_eq!(code, Some(1), "{text}");
    assert!(text.contains("NOT ascending (GRID 1 follows 2)"), "{text}");
    let (code, text) = check("swapped.bdf", &format!("{grids}ENDDATA\n"));
    assert_eq!(code, Some(0), "{text}");
    assert!(text.contains("NOT ascending (no CONM2: not affected)"), "{text}");
}

/// Issue 14: `nrev fem matrices` writes the pencil nrev solves. The one-DOF deck's K.mtx and
/// M.mtx hold the deck's own values (4.0e4 N/m, 2.5 kg); on the cantilever, scipy's eigsh
/// (`benches/peer/eigsh_scipy.py`, ARPACK + SuperLU, an independent solver) finds nrev's six
/// frequencies below 250 Hz from those files to 1e-8. The scipy half needs numpy and scipy
/// (the pyNastran venv of `.ci/run`, `NREV_PYNASTRAN_PYTHON`); without them it prints SKIPPED.
#[test]
fn r14_matrix_market_export_is_the_pencil_nrev_solves() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let one = root.join("tests/decks/one_spoint.bdf");
    let out = run_in(dir.path(), &["fem", "matrices", one.to_str().unwrap(), "--out", "one"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let entries = |file: &str| -> Vec<String> {
        std::fs::read_to_string(dir.path().join("one").join(file))
            .unwrap()
            .lines()
            .filter(|l| !l.starts_with('%'))
            .map(str::to_string)
            .collect()
    };
    assert_eq!(entries("K.mtx"), ["1 1 1", "1 1 4.0000000000000000e4"]);
    assert_eq!(entries("M.mtx"), ["1 1 1", "1 1 2.5000000000000000e0"]);
    assert_eq!(entries("dofs.csv"), ["row,grid,component", "1,1,0"]);
    let head = std::fs::read_to_string(dir.path().join("one/K.mtx")).unwrap();
    assert!(head.starts_with("%%MatrixMarket matrix coordinate real symmetric\n"), "{head}");

    let deck = root.join("tests/decks/cantilever_cbar.bdf");
    let deck = deck.to_str().unwrap();
    let out = run_in(dir.path(), &["fem", "matrices", deck, "--out", "cantilever"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("120 analysis DOFs"), "{}", stdout(&out));
    let nrev = run_in(dir.path(), &["fem", "modes", deck, "--no-cache", "--json"]);
    assert!(nrev.status.success(), "{}", stderr(&nrev));
    std::fs::write(dir.path().join("nrev.json"), &nrev.stdout).unwrap();
    let python = std::env::var("NREV_PYNASTRAN_PYTHON")
        .ok()
        .filter(|p| std::process::Command::new(p).args(["-c", "import scipy"]).status().is_ok_and(|s| s.success()));
    let Some(python) = python else {
        assert!(std::env::var("CI").is_err(), "CI must have numpy and scipy (NREV_PYNASTRAN_PYTHON)");
        println!("SKIPPED: the scipy half (NREV_PYNASTRAN_PYTHON with scipy is not set)");
        return;
    };
    let out = std::process::Command::new(python)
        .arg(root.join("benches/peer/eigsh_scipy.py"))
        .args(["--dir", "cantilever", "--max-hz", "250", "--nrev-json", "nrev.json"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", stderr(&out));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    println!("eigsh on nrev's K, M: {v}");
    assert_eq!(v["n_modes"], 6);
    assert_eq!(v["n_below_max_hz"], 6);
    assert!(v["max_relative_difference_to_nrev"].as_f64().unwrap() < 1e-8, "{v}");
}

/// Issue 18, shell accuracy at the coarse mesh: a helicopter-like fuselage (24 skin nodes per
/// ring, CBAR frames in the skin, a CQUAD4 floor on CBAR floor beams at the frames, free–free;
/// `tests/shells/make_shell_decks.py fusebeam_r1`) against MYSTRAN's 4× refined mesh of the
/// same deck (`tests/decks/fusebeam_reference.json`; nrev's own 8× mesh is within 0.11 % of
/// it). README: first 20 elastic modes −3.58 … +1.51 %, 17 within 2 % (MYSTRAN's own coarse
/// mesh: 1.92 %, all 20); tolerances 4.5 % and 16.
#[test]
fn r18_coarse_fuselage_against_refined_mystran() {
    let reference: Value = serde_json::from_str(include_str!("../decks/fusebeam_reference.json")).unwrap();
    let elastic = |v: &Value| -> Vec<f64> {
        v.as_array().unwrap().iter().map(|f| f.as_f64().unwrap()).filter(|f| *f > 0.1).take(20).collect()
    };
    let mystran = elastic(&reference["mystran"]["fusebeam_r4_hz"]);
    let deck = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/decks/fusebeam_r1.bdf");
    let dir = tempfile::tempdir().unwrap();
    let out = run_in(dir.path(), &["fem", "modes", deck.to_str().unwrap(), "--max-hz", "120", "--json", "--no-cache"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let ours = elastic(&json(&out)["frequencies_hz"]);
    assert_eq!(ours.len(), 20, "{ours:?}");
    let errors: Vec<f64> = ours.iter().zip(&mystran).map(|(a, b)| (a - b) / b).collect();
    eprintln!(
        "fusebeam_r1 vs MYSTRAN r4, %: {:?}",
        errors.iter().map(|e| format!("{:+.2}", 100.0 * e)).collect::<Vec<_>>()
    );
    assert!(errors.iter().all(|e| e.abs() < 0.045), "{errors:?}");
    assert!(errors.iter().filter(|e| e.abs() <= 0.02).count() >= 16, "{errors:?}");
}
