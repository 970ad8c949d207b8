//! The correlation report: `correlate.md`, `correlate.html` (figures inlined),
//! `correlate.json` and the figures (stabilisation diagram, MAC matrix, FRF overlays at the
//! worst sensors, COMAC, and the structure coloured by where the mismatch lives).

mod figures;
mod heatmap;
mod view3d;

use super::run::{Correlation, Details};
use crate::report::cell::cell;
use crate::report::document::{Block, Document};
use std::path::Path;

/// Write the report into `out`.
///
/// # Errors
/// File-system and drawing errors.
pub fn write(c: &Correlation, d: &Details, out: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(out).map_err(|e| anyhow::anyhow!("creating {}: {e}", out.display()))?;
    let mut doc = Document { title: format!("nrev correlate: {} vs {}", c.test, c.deck), blocks: Vec::new() };
    let table = |rows: Vec<Vec<String>>| Block::Table(rows[0].clone(), rows[1..].to_vec());
    doc.push(Block::Paragraph(format!(
        "{} datasets ({} fitting, {} held out), {} FRFs on {} lines from {:.2} to {:.2} Hz; {} test modes identified (pLSCF to order {}, LSFD NRMSE {}); {} FE modes ({}); {} pairs.",
        d.datasets.len(),
        d.datasets.iter().filter(|x| x.role == super::contract::Role::Fit).count(),
        d.datasets.iter().filter(|x| x.role == super::contract::Role::Validation).count(),
        c.identification.n_frfs,
        c.identification.n_lines,
        c.identification.band_hz[0],
        c.identification.band_hz[1],
        c.test_modes.len(),
        c.identification.max_order,
        cell(c.identification.lsfd_nrmse),
        c.fe_frequencies_hz.len(),
        c.fe_source,
        c.pairs.len()
    )));
    doc.push(Block::Heading(1, "1. Test modes and pairs".into()));
    let mut rows = vec![
        ["test mode", "f test (Hz)", "95%", "ζ", "95%", "FE mode", "f FE (Hz)", "error %", "MAC"]
            .map(String::from)
            .to_vec(),
    ];
    for (k, m) in c.test_modes.iter().enumerate() {
        let p = c.pairs.iter().find(|p| p.test == k + 1);
        let ci = |key: &str| m.ci95.get(key).map_or(String::new(), |v| format!("[{}, {}]", cell(v[0]), cell(v[1])));
        rows.push(vec![
            (k + 1).to_string(),
            cell(m.frequency_hz),
            ci("frequency_hz"),
            cell(m.damping_ratio),
            ci("damping_ratio"),
            p.map_or("—".into(), |p| p.fe.to_string()),
            p.map_or("—".into(), |p| cell(p.fe_frequency_hz)),
            p.map_or("—".into(), |p| format!("{:+.2}", p.frequency_error_pct)),
            p.map_or("—".into(), |p| format!("{:.3}", p.mac)),
        ]);
    }
    doc.push(table(rows));
    doc.push(Block::Paragraph(format!(
        "Nominal model: frequency RMS error {:.2}%, mean MAC {:.3}, FRF NRMSE {} on the fitting datasets and {} on the held-out ones.",
        c.fit.frequency_rms_error_pct_nominal,
        c.fit.mean_mac_nominal,
        cell(c.fit.frf_nrmse_nominal_fit),
        cell(c.fit.frf_nrmse_nominal_validation)
    )));
    if let Some(x) = &c.cross_orthogonality {
        let diag: Vec<String> = (0..x.len()).map(|i| format!("{:.2}", x[i][i])).collect();
        let off = x
            .iter()
            .enumerate()
            .flat_map(|(i, r)| r.iter().enumerate().filter(move |(j, _)| *j != i).map(|(_, v)| v.abs()))
            .fold(0.0, f64::max);
        doc.push(Block::Paragraph(format!(
            "SEREP cross-orthogonality of the pairs: diagonal {} (target ≥ 0.9), largest off-diagonal {:.2} (target ≤ 0.1).",
            diag.join(", "),
            off
        )));
    }
    doc.push(Block::Heading(1, "2. Where the mismatch lives".into()));
    doc.push(Block::List(c.location.summary.clone()));
    let mut rows =
        vec![["region", "kind", "explained", "first-order scale", "mean MAC predicted"].map(String::from).to_vec()];
    for f in c.location.regions.iter().take(12) {
        rows.push(vec![
            f.region.clone(),
            f.kind.into(),
            format!("{:.0}%", 100.0 * f.explained),
            format!("{:.3}", f.scale),
            format!("{:.3}", f.mean_mac_predicted),
        ]);
    }
    doc.push(table(rows));
    let mut rows = vec![["measured DOF", "grid", "COMAC"].map(String::from).to_vec()];
    let mut by_comac: Vec<_> = c.comac.iter().collect();
    by_comac.sort_by(|a, b| a.comac.total_cmp(&b.comac));
    for x in by_comac.iter().take(8) {
        rows.push(vec![x.name.clone(), x.grid.to_string(), format!("{:.3}", x.comac)]);
    }
    doc.push(Block::Heading(2, "Lowest COMAC".into()));
    doc.push(table(rows));
    updating_section(c, d, &mut doc, out)?;
    doc.push(Block::Heading(1, "Figures".into()));
    let mut figures: Vec<(String, String)> = Vec::new();
    figures::stabilisation(d).save(&out.join("stabilisation"))?;
    figures.push((
        "stabilisation".into(),
        "Stabilisation diagram (pLSCF): stable poles over model order, with the chosen modes".into(),
    ));
    heatmap::mac(
        &heatmap::MacView { mac: &c.mac, pairs: &c.pairs, title: "MAC: test modes × nominal FE modes" },
        &out.join("mac_nominal"),
    )?;
    figures.push(("mac_nominal".into(), "MAC matrix, test modes against the nominal FE modes".into()));
    if let Some((_, fit)) = &d.updated {
        heatmap::mac(
            &heatmap::MacView {
                mac: &fit.macs,
                pairs: &c.updating.pairs_updated,
                title: "MAC: test modes × updated FE modes",
            },
            &out.join("mac_updated"),
        )?;
        figures.push(("mac_updated".into(), "MAC matrix, test modes against the updated FE modes".into()));
    }
    view3d::draw_files(c, d, &out.join("location_3d"))?;
    figures.push((
        "location_3d".into(),
        "The structure coloured by the share of the frequency errors a stiffness or mass change of each region explains (relative to the best region); black dots: the grids of the named changes".into(),
    ));
    for (k, (sensor, excitation, dataset)) in figures::worst_frfs(d).into_iter().enumerate() {
        let stem = format!("frf_worst{}", k + 1);
        figures::overlay(d, sensor, excitation, dataset).save(&out.join(&stem))?;
        figures.push((
            stem,
            format!(
                "FRF {} / {} ({}): measured, nominal FE{}",
                d.spec.sensors[sensor].name,
                d.spec.excitations[excitation].name,
                d.datasets[dataset].file,
                if d.updated.is_some() { " and updated FE" } else { "" }
            ),
        ));
    }
    for (stem, caption) in figures {
        doc.push(Block::Figure { stem, caption });
    }
    std::fs::write(out.join("correlate.md"), doc.markdown())?;
    std::fs::write(out.join("correlate.html"), doc.html(out)?)?;
    std::fs::write(out.join("correlate.json"), serde_json::to_string_pretty(c)?)?;
    Ok(())
}

/// Section 3: the changes named, the steps of the selection, the frequency-error table before
/// and after, and the include.
fn updating_section(c: &Correlation, d: &Details, doc: &mut Document, out: &Path) -> anyhow::Result<()> {
    let table = |rows: Vec<Vec<String>>| Block::Table(rows[0].clone(), rows[1..].to_vec());
    doc.push(Block::Heading(1, "3. What the model left out, and the updated model".into()));
    if c.changes.is_empty() {
        doc.push(Block::Paragraph(format!(
            "No change of the library ({} candidates) improves the fit beyond the noise: the nominal model is kept.",
            c.updating.n_candidates
        )));
    } else {
        let mut rows = vec![["change", "where", "parameters", "95%", "evidence"].map(String::from).to_vec()];
        for ch in &c.changes {
            let params: Vec<String> = ch.params.iter().map(|(k, v)| format!("{k} = {}", cell(*v))).collect();
            let ci: Vec<String> =
                ch.ci95.iter().map(|(k, v)| format!("{k} ∈ [{}, {}]", cell(v[0]), cell(v[1]))).collect();
            rows.push(vec![ch.name.clone(), ch.place.clone(), params.join(", "), ci.join(", "), ch.evidence.clone()]);
        }
        doc.push(table(rows));
    }
    let mut rows = vec![
        [
            "step",
            "changes",
            "χ²",
            "f RMS error %",
            "mean MAC",
            "FRF NRMSE fit",
            "FRF NRMSE held out",
            "accepted",
            "why",
        ]
        .map(String::from)
        .to_vec(),
    ];
    for (k, s) in c.updating.steps.iter().enumerate() {
        rows.push(vec![
            k.to_string(),
            if s.changes.is_empty() { "none".into() } else { s.changes.join(" + ") },
            format!("{:.1}", s.chi2),
            format!("{:.2}", s.frequency_rms_error_pct),
            format!("{:.3}", s.mean_mac),
            cell(s.frf_nrmse_fit),
            cell(s.frf_nrmse_validation),
            if s.accepted { "yes" } else { "no" }.into(),
            s.reason.clone(),
        ]);
    }
    doc.push(Block::Heading(2, "Selection steps (reduced model)".into()));
    doc.push(table(rows));
    doc.push(Block::Paragraph(format!(
        "Re-solved: frequency RMS error {:.2}% → {:.2}%, mean MAC {:.3} → {:.3}, FRF NRMSE fit {} → {}, held out {} → {}.",
        c.fit.frequency_rms_error_pct_nominal,
        c.fit.frequency_rms_error_pct_updated,
        c.fit.mean_mac_nominal,
        c.fit.mean_mac_updated,
        cell(c.fit.frf_nrmse_nominal_fit),
        cell(c.fit.frf_nrmse_updated_fit),
        cell(c.fit.frf_nrmse_nominal_validation),
        cell(c.fit.frf_nrmse_updated_validation)
    )));
    if let Some(text) = &d.include_text {
        let mut rows = vec![
            ["test mode", "f test (Hz)", "nominal FE (Hz)", "error %", "updated FE (Hz)", "error %"]
                .map(String::from)
                .to_vec(),
        ];
        for (k, m) in c.test_modes.iter().enumerate() {
            let before = c.pairs.iter().find(|p| p.test == k + 1);
            let after = c.updating.pairs_updated.iter().find(|p| p.test == k + 1);
            let f = |p: Option<&super::run::PairOut>| {
                p.map_or(["—".to_string(), "—".to_string()], |p| {
                    [cell(p.fe_frequency_hz), format!("{:+.2}", p.frequency_error_pct)]
                })
            };
            let ([a, b], [x, y]) = (f(before), f(after));
            rows.push(vec![(k + 1).to_string(), cell(m.frequency_hz), a, b, x, y]);
        }
        doc.push(Block::Heading(2, "Frequency errors before and after".into()));
        doc.push(table(rows));
        std::fs::write(out.join("updated.bdf"), text)?;
        let standalone = match &d.updated_deck_text {
            Some(deck) => {
                std::fs::write(out.join("updated_model.bdf"), deck)?;
                "updated_model.bdf is the deck with it"
            }
            None => "see the warnings for why updated_model.bdf is not written",
        };
        doc.push(Block::Heading(2, "The updated model (updated.bdf)".into()));
        doc.push(Block::Paragraph(format!(
            "Read it beside the original deck: `nrev fem modes DECK --include updated.bdf`, `nrev airframe --deck DECK --include updated.bdf`, or `include = [\"updated.bdf\"]` in a job file's [airframe] table; or INCLUDE it before the deck's ENDDATA ({standalone})."
        )));
        doc.push(Block::Code(text.clone()));
    }
    Ok(())
}
