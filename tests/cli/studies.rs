use super::*;
/// Every sample's (index, status, inputs, outputs), without timings, from `nrev query`.

#[test]
fn r3_run_stores_every_sample_and_rerun_does_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let job = write_job(dir.path(), "small.toml", SMALL_JOB);
    let out = run_in(dir.path(), &["run", job.to_str().unwrap()]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("80 total, 80 ok, 0 failed, 0 pending"), "{}", stdout(&out));
    assert!(dir.path().join("nrev.sqlite").exists(), "default database in the working directory");
    let again = run_in(dir.path(), &["run", job.to_str().unwrap()]);
    assert!(again.status.success());
    assert!(stdout(&again).contains("nothing to do"), "{}", stdout(&again));
    let studies = run_in(dir.path(), &["studies"]);
    assert!(stdout(&studies).contains("small") && stdout(&studies).contains("latin_hypercube"), "{}", stdout(&studies));
    let rows = results(dir.path(), "nrev.sqlite", "small");
    assert_eq!(rows.len(), 80);
    assert!(rows.iter().all(|r| r["status"] == "ok"));
}

#[test]
fn r3_same_results_whatever_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let job = write_job(dir.path(), "small.toml", SMALL_JOB);
    for (db, threads) in [("one.sqlite", "1"), ("two.sqlite", "2"), ("four.sqlite", "4")] {
        let out = run_in(dir.path(), &["run", job.to_str().unwrap(), "--db", db, "--threads", threads, "--quiet"]);
        assert!(out.status.success(), "{}", stderr(&out));
    }
    let one = results(dir.path(), "one.sqlite", "small");
    assert_eq!(one, results(dir.path(), "two.sqlite", "small"));
    assert_eq!(one, results(dir.path(), "four.sqlite", "small"));
}

#[test]
fn r3_query_filters_and_formats() {
    let dir = tempfile::tempdir().unwrap();
    let job = write_job(dir.path(), "small.toml", SMALL_JOB);
    assert!(run_in(dir.path(), &["run", job.to_str().unwrap(), "--quiet"]).status.success());
    let all = results(dir.path(), "nrev.sqlite", "small");
    let expected = all.iter().filter(|r| r["inputs"]["friction_n"].as_f64().unwrap() > 550.0).count();
    let v = json(&run_in(dir.path(), &["query", "small", "--where", "friction_n>550", "--format", "json"]));
    assert_eq!(v.as_array().unwrap().len(), expected);
    assert!(expected > 0 && expected < 80);
    let both = json(&run_in(
        dir.path(),
        &["query", "small", "--where", "friction_n>550", "--where", "ratio_h1<0.3", "--format", "json"],
    ));
    // Exactly the samples that pass both filters, and some do (20 kN) while some do not (5 kN).
    let both_expected: Vec<&Value> = all
        .iter()
        .filter(|r| {
            r["inputs"]["friction_n"].as_f64().unwrap() > 550.0 && r["outputs"]["ratio_h1"].as_f64().unwrap() < 0.3
        })
        .collect();
    assert!(!both_expected.is_empty() && both_expected.len() < expected, "{} of {expected}", both_expected.len());
    let index = |r: &Value| r["sample_index"].as_u64().unwrap();
    assert_eq!(
        both.as_array().unwrap().iter().map(index).collect::<Vec<_>>(),
        both_expected.into_iter().map(index).collect::<Vec<_>>()
    );
    let csv = run_in(dir.path(), &["query", "small", "--format", "csv", "--limit", "3"]);
    let text = stdout(&csv);
    assert_eq!(text.lines().count(), 4, "{text}");
    assert!(text.starts_with("sample_index,status,"), "{text}");
    let table = run_in(dir.path(), &["query", "small", "--where", "status=ok", "--limit", "2"]);
    assert_eq!(stdout(&table).lines().count(), 3);
    for bad in ["friction_n", "nonsense>1", "friction_n>1; DROP TABLE results", "status<ok"] {
        let out = run_in(dir.path(), &["query", "small", "--where", bad]);
        assert_eq!(out.status.code(), Some(2), "{bad}: {}", stderr(&out));
    }
    assert_eq!(results(dir.path(), "nrev.sqlite", "small").len(), 80, "results survive the injection attempt");
}

#[test]
fn r3_export_csv_and_parquet() {
    let dir = tempfile::tempdir().unwrap();
    let job = write_job(dir.path(), "small.toml", SMALL_JOB);
    assert!(run_in(dir.path(), &["run", job.to_str().unwrap(), "--quiet"]).status.success());
    let out = run_in(dir.path(), &["export", "small", "--format", "csv", "--out", "small.csv"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let csv = std::fs::read_to_string(dir.path().join("small.csv")).unwrap();
    assert_eq!(csv.lines().count(), 81);
    assert!(csv.lines().next().unwrap().contains("ratio_h1"));
    let out = run_in(dir.path(), &["export", "small", "--format", "parquet", "--out", "small.parquet"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let bytes = std::fs::read(dir.path().join("small.parquet")).unwrap();
    assert_eq!(&bytes[..4], b"PAR1");
    assert_eq!(&bytes[bytes.len() - 4..], b"PAR1");
    let missing = run_in(dir.path(), &["export", "nope", "--format", "csv", "--out", "x.csv"]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(stderr(&missing).contains("no study `nope`"), "{}", stderr(&missing));
}

#[test]
fn r3_failed_samples_are_stored_and_the_study_goes_on() {
    let dir = tempfile::tempdir().unwrap();
    let job = write_job(
        dir.path(),
        "fails.toml",
        r#"
[study]
name = "fails"
model = "quarter"
design = "factorial"
seed = 1
[parameters]
friction_n = { grid = [-100.0, 500.0] }
forcing_n = { grid = [5000.0, 10000.0] }
"#,
    );
    let out = run_in(dir.path(), &["run", job.to_str().unwrap(), "--quiet"]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(stdout(&out).contains("4 total, 2 ok, 2 failed, 0 pending"), "{}", stdout(&out));
    let failed = json(&run_in(dir.path(), &["query", "fails", "--where", "status=failed", "--format", "json"]));
    let failed = failed.as_array().unwrap();
    assert_eq!(failed.len(), 2);
    assert!(failed[0]["error"].as_str().unwrap().contains("friction_n"), "{}", failed[0]);
}

#[test]
fn r3_malformed_jobs_name_file_line_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (SMALL_JOB.replace("seed = 5", "seed = 5\ncolour = \"red\""), "study.colour", 9),
        (SMALL_JOB.replace("std = 1.0", "std = -1.0"), "parameters.rotor_speed_deviation_pct", 12),
        (SMALL_JOB.replace("friction_n = {", "friction_m = {"), "parameters.friction_m", 11),
        (SMALL_JOB.replace("low = 400.0", "lo = 400.0"), "parameters.friction_n", 11),
        (SMALL_JOB.replace("design = \"latin_hypercube\"", "design = \"grid\""), "study.design", 6),
        (SMALL_JOB.replace("samples = 40", "samples = \"many\""), "study.samples", 7),
        (SMALL_JOB.replace("[parameters]", "[parameters\n"), "unclosed table", 10),
        (
            SMALL_JOB
                .replace("forcing_n = { grid = [5000.0, 20000.0] }", "forcing_n = { linspace = [1.0, 2.0, 10000000] }"),
            "parameters.forcing_n",
            13,
        ),
    ];
    for (text, key, line) in cases {
        let job = write_job(dir.path(), "bad.toml", &text);
        let out = run_in(dir.path(), &["run", job.to_str().unwrap()]);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{key}: {err}");
        assert!(err.contains(&format!("bad.toml:{line}:")), "line {line} of {key}: {err}");
        assert!(err.contains(key), "{key}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    assert!(!dir.path().join("nrev.sqlite").exists(), "no database for a bad job");
    let out = run_in(dir.path(), &["run", "missing.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("missing.toml"));
}

#[test]
fn r3_changed_spec_under_the_same_name_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let job = write_job(dir.path(), "small.toml", SMALL_JOB);
    assert!(run_in(dir.path(), &["run", job.to_str().unwrap(), "--quiet"]).status.success());
    // A comment or a report setting does not change results: accepted.
    let cosmetic = write_job(
        dir.path(),
        "cosmetic.toml",
        &format!("# a comment\n{SMALL_JOB}\n[report]\ngroup_by = [\"forcing_n\"]\n"),
    );
    let out = run_in(dir.path(), &["run", cosmetic.to_str().unwrap()]);
    assert!(stdout(&out).contains("nothing to do"), "{}", stderr(&out));
    let changed = write_job(dir.path(), "changed.toml", &SMALL_JOB.replace("seed = 5", "seed = 6"));
    let out = run_in(dir.path(), &["run", changed.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("different specification"), "{}", stderr(&out));
    assert_eq!(results(dir.path(), "nrev.sqlite", "small").len(), 80);
}

/// The small job, grown to a run long enough to be killed in the middle.
fn big_job() -> String {
    SMALL_JOB
        .replace("name = \"small\"", "name = \"big\"")
        .replace("design = \"latin_hypercube\"", "design = \"monte_carlo\"")
        .replace("samples = 40", "samples = 50000")
}

fn count_results(dir: &Path, db: &str) -> usize {
    let out = run_in(dir, &["query", "big", "--db", db, "--where", "status=ok", "--format", "csv"]);
    if stderr(&out).contains("no study `big`") {
        return 0; // the study and its samples are still being created
    }
    assert!(out.status.success(), "{}", stderr(&out));
    stdout(&out).lines().count().saturating_sub(1)
}

/// kill -9 mid-run, resume, and compare with an uninterrupted run; meanwhile readers
/// query the database while it is being written.
#[test]
fn r3_sigkill_then_resume_equals_an_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let job = write_job(dir.path(), "big.toml", &big_job());
    let job = job.to_str().unwrap();
    let mut child = nrev()
        .current_dir(dir.path())
        .args(["run", job, "--db", "killed.sqlite", "--threads", "1", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until some results are committed, reading while the run writes.
    let start = Instant::now();
    let mut seen = 0;
    while start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(300));
        if dir.path().join("killed.sqlite").exists() {
            let studies = run_in(dir.path(), &["studies", "--db", "killed.sqlite"]);
            assert!(studies.status.success(), "reader blocked: {}", stderr(&studies));
            seen = count_results(dir.path(), "killed.sqlite");
            if seen > 2000 {
                break;
            }
        }
    }
    assert!(seen > 2000, "the run made no progress");
    child.kill().unwrap(); // SIGKILL on Unix
    child.wait().unwrap();
    let partial = count_results(dir.path(), "killed.sqlite");
    assert!(partial < 100000, "killed too late to test resume ({partial})");
    let resumed = run_in(dir.path(), &["run", job, "--db", "killed.sqlite", "--quiet"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert!(stdout(&resumed).contains("100000 total, 100000 ok, 0 failed, 0 pending"), "{}", stdout(&resumed));
    assert!(stdout(&resumed).contains("run 2 of the study"), "{}", stdout(&resumed));
    let clean = run_in(dir.path(), &["run", job, "--db", "clean.sqlite", "--quiet"]);
    assert!(clean.status.success());
    assert_eq!(results(dir.path(), "killed.sqlite", "big"), results(dir.path(), "clean.sqlite", "big"));
}

/// Rewrite a stored study as an older nrev would have left it: its own output list, and
/// the samples from `pending_from` on not yet computed.
fn age_study(db: &Path, output_names: &[&str], pending_from: u64) {
    let url = format!("sqlite://{}", db.display());
    let names = serde_json::to_string(output_names).unwrap();
    tokio::runtime::Builder::new_current_thread().build().unwrap().block_on(async {
        use sqlx::Connection;
        let mut c = sqlx::SqliteConnection::connect(&url).await.unwrap();
        sqlx::query("UPDATE studies SET output_names = ?").bind(&names).execute(&mut c).await.unwrap();
        sqlx::query("DELETE FROM results WHERE sample_index >= ?")
            .bind(pending_from as i64)
            .execute(&mut c)
            .await
            .unwrap();
        c.close().await.unwrap();
    });
}

/// A study stored before its model gained or reordered outputs resumes under its own
/// output names (by name, not by position); one whose output no longer exists is refused.
#[test]
fn r16_resume_keeps_the_stored_output_names() {
    let dir = tempfile::tempdir().unwrap();
    let job = write_job(dir.path(), "small.toml", SMALL_JOB);
    let job = job.to_str().unwrap();
    assert!(run_in(dir.path(), &["run", job, "--quiet"]).status.success());
    let full = results(dir.path(), "nrev.sqlite", "small");
    // Two outputs, in an order no model declares them in.
    age_study(&dir.path().join("nrev.sqlite"), &["ratio_h1", "pole_hz"], 25);
    let resumed = run_in(dir.path(), &["run", job, "--quiet"]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    let rows = results(dir.path(), "nrev.sqlite", "small");
    assert_eq!(rows.len(), full.len());
    for (row, reference) in rows.iter().zip(&full).skip(25) {
        let outputs = row["outputs"].as_object().unwrap();
        assert_eq!(outputs.len(), 2, "{row}");
        for name in ["ratio_h1", "pole_hz"] {
            assert_eq!(outputs[name], reference["outputs"][name], "sample {}: {name}", row["sample_index"]);
        }
    }
    age_study(&dir.path().join("nrev.sqlite"), &["ratio_h1", "no_such_output"], 30);
    let refused = run_in(dir.path(), &["run", job, "--quiet"]);
    assert_eq!(refused.status.code(), Some(2), "{}", stderr(&refused));
    assert!(stderr(&refused).contains("stores output `no_such_output`"), "{}", stderr(&refused));
}
