use super::*;
/// A coarse example deck (2,000 grids) in `dir`, shared by the airframe tests.
fn small_airframe(dir: &Path) -> PathBuf {
    let out = run_in(dir, &["fem", "example-airframe", "small.bdf", "--nodes", "2000"]);
    assert!(out.status.success(), "{}", stderr(&out));
    dir.join("small.bdf")
}

fn airframe(dir: &Path, extra: &[&str]) -> Value {
    let mut args = vec!["airframe", "--deck", "small.bdf", "--json"];
    args.extend_from_slice(extra);
    json(&run_in(dir, &args))
}

#[test]
fn r6_airframe_json_keys_cache_and_paper_trends() {
    let dir = tempfile::tempdir().unwrap();
    small_airframe(dir.path());
    let first = airframe(dir.path(), &[]);
    for key in [
        "seat_accel_baseline_mps2",
        "seat_accel_linear_mps2",
        "seat_accel_nonlinear_mps2",
        "ratio_linear",
        "ratio_nonlinear",
        "strut_elongation_ratio",
        "modes_used",
        "iterations",
    ] {
        assert!(first[key].is_number(), "{key} missing: {first}");
    }
    assert_eq!(first["reduction_cached"], false);
    assert_eq!(first["struts"].as_array().unwrap().len(), 4);
    assert_eq!(first["seats"].as_array().unwrap().len(), 2);
    let f = |v: &Value, k: &str| v[k].as_f64().unwrap();
    // Tuned frictionless inerters remove most of the seat vibration, friction gives some back,
    // and the strut stretches more than without inerter (Table 2).
    assert!(f(&first, "ratio_linear") < 0.1, "{first}");
    assert!(f(&first, "ratio_nonlinear") > f(&first, "ratio_linear"));
    assert!(f(&first, "strut_elongation_ratio_linear") > 1.5);
    // Harmonic balance agrees with equivalent damping in sliding.
    assert!(f(&first["harmonic_balance"], "difference_from_equivalent").abs() < 0.02, "{first}");
    let again = airframe(dir.path(), &[]);
    assert_eq!(again["reduction_cached"], true, "the reduction is cached by deck hash");
    assert_eq!(again["seat_accel_nonlinear_mps2"], first["seat_accel_nonlinear_mps2"]);
    // Fig. 16: attenuation grows with forcing at fixed friction.
    let weak = airframe(dir.path(), &["--forcing-n", "5000"]);
    assert!(
        f(&weak, "ratio_nonlinear") > f(&first, "ratio_nonlinear"),
        "{} vs {}",
        weak["ratio_nonlinear"],
        first["ratio_nonlinear"]
    );
    // No friction: the non-linear configuration is the linear one.
    let clean = airframe(dir.path(), &["--friction-n", "0"]);
    assert!((f(&clean, "ratio_nonlinear") - f(&clean, "ratio_linear")).abs() < 1e-12);
    // Rotor speed deviation loses the tuning.
    let off = airframe(dir.path(), &["--rotor-speed-deviation-pct", "-5"]);
    assert!(f(&off, "ratio_linear") > 3.0 * f(&first, "ratio_linear"), "{}", off["ratio_linear"]);
}

#[test]
fn r6_airframe_bad_input_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_in(dir.path(), &["airframe", "--deck", "missing.bdf"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("missing.bdf"), "{}", stderr(&out));
    small_airframe(dir.path());
    let out = run_in(dir.path(), &["airframe", "--deck", "small.bdf", "--forcing-n", "-3"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("forcing_n"), "{}", stderr(&out));
    // A layout naming an element that is not there.
    std::fs::write(dir.path().join("small.layout.toml"), "strut_elements = [11, 12, 13, 99]\n").unwrap();
    let out = run_in(dir.path(), &["airframe", "--deck", "small.bdf"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("strut element 99"), "{}", stderr(&out));
    std::fs::write(dir.path().join("small.layout.toml"), "strut_elements = [11, 12\n").unwrap();
    let out = run_in(dir.path(), &["airframe", "--deck", "small.bdf"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("small.layout.toml") && stderr(&out).contains("line 1"), "{}", stderr(&out));
}

#[test]
fn r6_airframe_reduction_matches_the_direct_fe_response() {
    let dir = tempfile::tempdir().unwrap();
    small_airframe(dir.path());
    let v = json(&run_in(dir.path(), &["airframe", "--deck", "small.bdf", "--validate", "--json"]));
    let methods = v["methods"].as_array().unwrap();
    let error = |m: &str, k: &str| methods.iter().find(|x| x["method"] == m).unwrap()[k].as_f64().unwrap();
    // README ("Accuracy of the reduction"): on this 2 000-grid deck Craig–Bampton is within
    // 1.7 % at the seats and 3.1 % at the struts; a few times that here.
    eprintln!("reduction errors: {v}");
    assert!(error("craig_bampton", "max_seat_error") < 0.04, "{v}");
    assert!(error("craig_bampton", "max_strut_error") < 0.08, "{v}");
    assert!(error("craig_bampton", "max_strut_error") < error("truncation", "max_strut_error"), "{v}");
}

const AIRFRAME_JOB: &str = r#"
[study]
name = "af"
model = "airframe"
design = "monte_carlo"
seed = 7
samples = 300

[airframe]
deck = "small.bdf"

[parameters]
friction_n = { distribution = "normal", mean = 500.0, std = 100.0 }
rotor_speed_deviation_pct = { distribution = "normal", mean = 0.0, std = 1.0 }
forcing_n = { distribution = "uniform", low = 2000.0, high = 20000.0 }
"#;

#[test]
fn r6_airframe_study_is_reproducible_and_reported() {
    let dir = tempfile::tempdir().unwrap();
    small_airframe(dir.path());
    let job = write_job(dir.path(), "af.toml", AIRFRAME_JOB);
    for (db, threads) in [("one.sqlite", "1"), ("two.sqlite", "2")] {
        let out = run_in(dir.path(), &["run", job.to_str().unwrap(), "--db", db, "--threads", threads]);
        assert!(out.status.success(), "{}", stderr(&out));
        assert!(stdout(&out).contains("300 total, 300 ok"), "{}", stdout(&out));
    }
    assert_eq!(results(dir.path(), "one.sqlite", "af"), results(dir.path(), "two.sqlite", "af"));
    let rows = results(dir.path(), "one.sqlite", "af");
    assert_eq!(rows.len(), 300);
    assert!(rows.iter().all(|r| r["outputs"]["ratio_nonlinear"].as_f64().unwrap() > 0.0));
    // An edited deck is a different study.
    let mut deck = std::fs::read_to_string(dir.path().join("small.bdf")).unwrap();
    // CONM2 3 (the gearbox, 800 kg): its mass, field 4, to 810 kg, however the fields are aligned.
    let field = |l: &str, k: usize| l.get(8 * k..(8 * k + 8).min(l.len())).unwrap_or("").trim().to_string();
    let line = deck.lines().find(|l| field(l, 0) == "CONM2" && field(l, 1) == "3").unwrap().to_string();
    assert_eq!(nrev::nastran::parse_real(&field(&line, 4)), Some(800.0), "{line}");
    let padded = format!("{line:<40}");
    let edited = format!("{}{:>8}{}", &padded[..32], "810.", &padded[40..]).trim_end().to_string();
    deck = deck.replacen(&line, &edited, 1);
    std::fs::write(dir.path().join("small.bdf"), deck).unwrap();
    let out = run_in(dir.path(), &["run", job.to_str().unwrap(), "--db", "one.sqlite"]);
    assert_eq!(out.status.code(), Some(2), "a changed deck must not resume the old study: {}", stderr(&out));
    assert!(stderr(&out).contains("different specification"), "{}", stderr(&out));
    let out = run_in(dir.path(), &["report", "af", "--db", "two.sqlite", "--out", "rep"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let md = std::fs::read_to_string(dir.path().join("rep/report.md")).unwrap();
    for expected in [
        "# nrev report: af",
        "## Provenance",
        "300 total: 300 ok, 0 failed, 0 pending",
        "| ratio_nonlinear | 300 | 0 |",
    ] {
        assert!(md.contains(expected), "report.md lacks {expected}: {md}");
    }
    let html = std::fs::read_to_string(dir.path().join("rep/report.html")).unwrap();
    assert!(html.contains("<h1>nrev report: af</h1>") && html.contains("<svg"), "figures inlined in report.html");
}

/// Issue 14: the fixed-interface modes enter the Craig–Bampton reduction only when they meet
/// their Sturm count. `cb_one_dof_gearbox.bdf` (a 40-CBAR toy airframe, one strut, a gearbox
/// whose interior is one DOF: 7.1e6 N/m on 100 kg, 42.41 Hz): with the dense recovery off
/// (`--dense-max-dof 0`) Lanczos returns no gearbox mode where the Sturm count has one, and
/// `nrev airframe` fails with exit 1 naming the substructure and both counts, and caches
/// nothing; with the recovery (the default) the reduction is built, and its gearbox mode is
/// the closed-form one.
#[test]
fn r14_craig_bampton_refuses_incomplete_fixed_interface_modes() {
    let dir = tempfile::tempdir().unwrap();
    for file in ["cb_one_dof_gearbox.bdf", "cb_one_dof_gearbox.layout.toml"] {
        let from = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/decks").join(file);
        std::fs::copy(from, dir.path().join(file)).unwrap();
    }
    let deck = ["airframe", "--deck", "cb_one_dof_gearbox.bdf"];
    for _ in 0..2 {
        let out = run_in(dir.path(), &[&deck[..], &["--dense-max-dof", "0"]].concat());
        assert_eq!(out.status.code(), Some(1), "{}{}", stdout(&out), stderr(&out));
        let err = stderr(&out);
        assert!(
            err.contains("gearbox fixed-interface modes below 50 Hz: the Sturm count says 1, the eigen solver found 0"),
            "{err}"
        );
        assert!(err.contains("cb_one_dof_gearbox.bdf"), "{err}");
        let cache = dir.path().join(".nrev-cache");
        let entries = std::fs::read_dir(&cache).map(|d| d.count()).unwrap_or(0);
        assert_eq!(entries, 0, "an incomplete reduction left files in {}", cache.display());
    }
    let out = run_in(dir.path(), &[&deck[..], &["--json"]].concat());
    let v = json(&out);
    assert_eq!(v["reduction_cached"], false, "{v}");
    // The gearbox interior has exactly one mode below the cut-off.
    let out = run_in(dir.path(), &deck);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("gearbox 1)"), "{}", stdout(&out));
}
