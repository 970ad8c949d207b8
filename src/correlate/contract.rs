//! The test contract: a folder with `test.toml` and the measured data.
//!
//! ```toml
//! name = "gvt-2024"                  # optional, default: the folder name
//! [units]                            # what the data files hold; converted to SI once, here
//! acceleration = "g"                 # m/s^2 (default), mm/s^2, g, in/s^2
//! force = "N"                        # N (default), kN, lbf
//! length = "m"                       # for displacement or velocity FRFs: m (default), mm, in
//! [identification]                   # optional
//! band_hz = [3.0, 45.0]              # default: the data's range
//! max_order = 40                     # highest pLSCF model order of the stabilisation diagram
//! [[sensor]]
//! name = "A01"                       # CSV column, and the name in reports
//! grid = 1021                        # a GRID of the deck
//! direction = "+Z"                   # +X -X +Y ... or [x, y, z]
//! frame = 0                          # 0: basic (default); n: the deck's CORD2R/C/S n at the grid
//! node = 1021                        # UFF response/reference node (default: grid)
//! [[excitation]]
//! name = "shaker_tail"
//! grid = 4100
//! direction = "-Z"
//! [[dataset]]
//! file = "run1.uff"                  # UFF dataset 58 (ASCII or 58b) FRFs, or
//! role = "fit"                       # "fit" (default) or "validation" (held out)
//! level_n = 200.0                    # optional RMS force level (amplitude dependence)
//! [[dataset]]
//! file = "run2.csv"                  # CSV time histories: time_s + one column per channel
//! role = "validation"
//! segment = 2048                     # Welch segment (samples; default 1024)
//! overlap = 0.5                      # Welch overlap (default 0.5)
//! [layout]                           # optional: substructures the property ids do not give
//! groups = [{ name = "struts", elements = [11, 12, 13, 14] }, { name = "cabin", properties = [1, 11, 14] }]
//! suspension = [{ grid = 2001, direction = "+Z" }]   # where the GVT rig holds the structure
//! ```
//!
//! A UFF record is matched to a sensor by its response node and direction (±1..±3 = ±X..±Z
//! of the sensor's axis; a negative direction flips the sign) and to an excitation by its
//! reference node and direction. Sensors and excitations are unit vectors in the basic frame
//! after this module; directions are translations (accelerometers, force cells).

use super::error::{Error, Result};
use crate::nastran::Deck;
use crate::nastran::resolve::resolve_coords;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// What a dataset is used for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Identification of the test modes and model updating.
    Fit,
    /// Held out: only scores the models.
    Validation,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTest {
    name: Option<String>,
    #[serde(default)]
    units: RawUnits,
    #[serde(default)]
    identification: RawIdentification,
    #[serde(rename = "sensor", default)]
    sensors: Vec<RawPoint>,
    #[serde(rename = "excitation", default)]
    excitations: Vec<RawPoint>,
    #[serde(rename = "dataset", default)]
    datasets: Vec<RawDataset>,
    #[serde(default)]
    layout: RawLayout,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct RawUnits {
    acceleration: String,
    force: String,
    length: String,
}

impl Default for RawUnits {
    fn default() -> Self {
        Self { acceleration: "m/s^2".into(), force: "N".into(), length: "m".into() }
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct RawIdentification {
    band_hz: Option<[f64; 2]>,
    max_order: Option<usize>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum RawDirection {
    Axis(String),
    Vector([f64; 3]),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPoint {
    name: String,
    grid: u32,
    direction: RawDirection,
    #[serde(default)]
    frame: u32,
    node: Option<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDataset {
    file: String,
    #[serde(default = "fit_role")]
    role: Role,
    level_n: Option<f64>,
    segment: Option<usize>,
    overlap: Option<f64>,
    time: Option<String>,
}

fn fit_role() -> Role {
    Role::Fit
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct RawLayout {
    groups: Vec<RawGroup>,
    suspension: Vec<RawSupport>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGroup {
    name: String,
    #[serde(default)]
    elements: Vec<u32>,
    #[serde(default)]
    properties: Vec<u32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSupport {
    grid: u32,
    direction: RawDirection,
    #[serde(default)]
    frame: u32,
}

/// Conversion factors of the data files to SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    /// Acceleration unit in m/s².
    pub accel_mps2: f64,
    /// Force unit in N.
    pub force_n: f64,
    /// Length unit in m.
    pub length_m: f64,
    /// Name of the acceleration unit as written (for the UFF label check).
    pub accel_name: &'static str,
    /// Name of the force unit as written.
    pub force_name: &'static str,
}

/// Known acceleration units: (names, m/s²).
const ACCEL_UNITS: UnitTable = &[
    (&["m/s^2", "m/s2", "m/s**2", "ms^-2", "m/sec^2"], 1.0),
    (&["mm/s^2", "mm/s2", "mm/s**2"], 1e-3),
    (&["g", "gn", "g0"], 9.80665),
    (&["in/s^2", "in/s2", "in/s**2"], 0.0254),
];
/// Known force units: (names, N).
const FORCE_UNITS: UnitTable = &[(&["n", "newton"], 1.0), (&["kn"], 1e3), (&["lbf", "lb"], 4.4482216152605)];
/// Known length units: (names, m).
const LENGTH_UNITS: UnitTable = &[(&["m"], 1.0), (&["mm"], 1e-3), (&["in"], 0.0254)];

/// A unit label normalised for comparison (lower case, no blanks or brackets).
pub fn normalise_unit(label: &str) -> String {
    label
        .chars()
        .filter(|c| !c.is_whitespace() && !matches!(c, '(' | ')' | '[' | ']'))
        .collect::<String>()
        .to_lowercase()
}

/// A units table: (accepted names, the first being the canonical one; factor to SI).
pub type UnitTable = &'static [(&'static [&'static str], f64)];

/// The canonical name and SI factor of a unit label in a table, if it is known.
pub fn unit_factor(table: UnitTable, label: &str) -> Option<(&'static str, f64)> {
    let wanted = normalise_unit(label);
    table.iter().find(|(names, _)| names.contains(&wanted.as_str())).map(|(names, f)| (names[0], *f))
}

/// The acceleration units table (for the UFF label check).
pub fn accel_units() -> UnitTable {
    ACCEL_UNITS
}

/// The force units table (for the UFF label check).
pub fn force_units() -> UnitTable {
    FORCE_UNITS
}

/// A sensor or an excitation point, resolved against the deck.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Name (CSV column, report label).
    pub name: String,
    /// Grid id.
    pub grid: u32,
    /// Unit direction in basic.
    pub direction: [f64; 3],
    /// UFF node number.
    pub node: i64,
    /// UFF axis (1, 2, 3) when the direction was given as an axis of its frame, else 0.
    pub axis: u8,
}

/// A dataset entry of test.toml.
#[derive(Debug, Clone, PartialEq)]
pub struct DatasetSpec {
    /// File name as listed.
    pub file: String,
    /// Full path.
    pub path: PathBuf,
    /// Role.
    pub role: Role,
    /// RMS force level (N), if given.
    pub level_n: Option<f64>,
    /// Welch segment length (samples) for CSV time histories.
    pub segment: usize,
    /// Welch overlap fraction.
    pub overlap: f64,
    /// Time column of a CSV file.
    pub time_column: String,
}

/// A named group of elements (a substructure the property ids do not give).
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// Name.
    pub name: String,
    /// Element ids.
    pub elements: Vec<u32>,
    /// Property ids (every element with one of them belongs to the group).
    pub properties: Vec<u32>,
}

/// A suspension point of the GVT rig.
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    /// Grid id.
    pub grid: u32,
    /// Unit direction in basic.
    pub direction: [f64; 3],
}

/// A checked test contract.
#[derive(Debug, Clone)]
pub struct TestSpec {
    /// Name.
    pub name: String,
    /// Folder.
    pub dir: PathBuf,
    /// test.toml.
    pub toml_path: PathBuf,
    /// Units of the data files.
    pub units: Units,
    /// Identification band (Hz), if given.
    pub band_hz: Option<[f64; 2]>,
    /// Highest pLSCF model order.
    pub max_order: usize,
    /// Sensors.
    pub sensors: Vec<Point>,
    /// Excitation points.
    pub excitations: Vec<Point>,
    /// Datasets.
    pub datasets: Vec<DatasetSpec>,
    /// Element groups.
    pub groups: Vec<Group>,
    /// GVT suspension points.
    pub suspension: Vec<Support>,
}

/// Default highest pLSCF model order.
pub const DEFAULT_MAX_ORDER: usize = 40;

fn parse_axis(text: &str) -> Option<(u8, f64)> {
    let t = text.trim().to_ascii_uppercase();
    let (sign, rest) = match t.strip_prefix('-') {
        Some(r) => (-1.0, r),
        None => (1.0, t.strip_prefix('+').unwrap_or(&t)),
    };
    let axis = match rest {
        "X" | "T1" | "1" => 1,
        "Y" | "T2" | "2" => 2,
        "Z" | "T3" | "3" => 3,
        _ => return None,
    };
    Some((axis, sign))
}

/// Read and check `dir/test.toml` against the deck.
///
/// # Errors
/// [`Error::Contract`] naming the line and field; [`Error::Deck`] for grids, frames or
/// elements the deck does not have.
pub fn load(dir: &Path, deck: &Deck) -> Result<TestSpec> {
    let toml_path = dir.join("test.toml");
    let text = std::fs::read_to_string(&toml_path).map_err(|source| Error::Io { path: toml_path.clone(), source })?;
    let contract = |line: usize, message: String| Error::Contract { path: toml_path.clone(), line, message };
    let raw: RawTest = toml::from_str(&text).map_err(|e| {
        let line = e.span().map(|s| text[..s.start].lines().count().max(1)).unwrap_or(0);
        contract(line, e.message().to_string())
    })?;
    let line_of = |needle: &str| text.lines().position(|l| l.contains(needle)).map_or(0, |k| k + 1);
    let unit = |table: UnitTable, label: &str, field: &str| {
        unit_factor(table, label).ok_or_else(|| {
            let known: Vec<&str> = table.iter().map(|(n, _)| n[0]).collect();
            contract(line_of(field), format!("units.{field} = \"{label}\" is not one of {}", known.join(", ")))
        })
    };
    let (accel_name, accel_mps2) = unit(ACCEL_UNITS, &raw.units.acceleration, "acceleration")?;
    let (force_name, force_n) = unit(FORCE_UNITS, &raw.units.force, "force")?;
    let (_, length_m) = unit(LENGTH_UNITS, &raw.units.length, "length")?;
    let units = Units { accel_mps2, force_n, length_m, accel_name, force_name };
    if let Some([lo, hi]) = raw.identification.band_hz
        && !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo)
    {
        return Err(contract(
            line_of("band_hz"),
            format!("identification.band_hz = [{lo}, {hi}]: need 0 <= low < high"),
        ));
    }
    let max_order = raw.identification.max_order.unwrap_or(DEFAULT_MAX_ORDER);
    if !(4..=200).contains(&max_order) {
        return Err(contract(line_of("max_order"), format!("identification.max_order = {max_order}: need 4..=200")));
    }
    let coords = resolve_coords(deck).map_err(|e| Error::Deck(format!("coordinate systems of the deck: {e}")))?;
    let geometry =
        crate::nastran::resolve::resolve_geometry(deck).map_err(|e| Error::Deck(format!("grids of the deck: {e}")))?;
    let resolve_direction = |what: &str, grid: u32, frame: u32, direction: &RawDirection| -> Result<([f64; 3], u8)> {
        let at = geometry
            .grids
            .get(&grid)
            .ok_or_else(|| Error::Deck(format!("{}: {what}: grid {grid} is not in the deck", toml_path.display())))?;
        let (local, axis) = match direction {
            RawDirection::Axis(text) => {
                let (axis, sign) = parse_axis(text).ok_or_else(|| {
                    contract(
                        line_of(what),
                        format!("{what}: direction = \"{text}\" is not +X, -X, +Y, -Y, +Z, -Z (or [x, y, z])"),
                    )
                })?;
                let mut v = [0.0; 3];
                v[axis as usize - 1] = sign;
                (v, axis)
            }
            RawDirection::Vector(v) => (*v, 0),
        };
        let n = (local[0] * local[0] + local[1] * local[1] + local[2] * local[2]).sqrt();
        if !(n.is_finite() && n > 0.0) {
            return Err(contract(line_of(what), format!("{what}: direction {local:?} is not a non-zero vector")));
        }
        let local = local.map(|c| c / n);
        let frame_axes = if frame == 0 {
            crate::numeric::vec3::IDENTITY
        } else {
            coords
                .get(&frame)
                .ok_or_else(|| {
                    Error::Deck(format!(
                        "{}: {what}: frame = {frame} names no CORD2R/C/S of the deck",
                        toml_path.display()
                    ))
                })?
                .frame_at(at.position)
        };
        let basic: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| frame_axes[i][j] * local[j]).sum());
        Ok((basic, axis))
    };
    let points = |raw_points: &[RawPoint], kind: &str| -> Result<Vec<Point>> {
        let mut out: Vec<Point> = Vec::new();
        for p in raw_points {
            let what = format!("{kind} `{}`", p.name);
            if p.name.trim().is_empty() || p.name.contains(',') {
                return Err(contract(line_of(&p.name), format!("{what}: name must be non-empty and without commas")));
            }
            let (direction, axis) = resolve_direction(&what, p.grid, p.frame, &p.direction)?;
            out.push(Point {
                name: p.name.clone(),
                grid: p.grid,
                direction,
                node: p.node.unwrap_or(p.grid as i64),
                axis,
            });
        }
        Ok(out)
    };
    let sensors = points(&raw.sensors, "sensor")?;
    let excitations = points(&raw.excitations, "excitation")?;
    if sensors.is_empty() {
        return Err(contract(0, "no [[sensor]] entries".into()));
    }
    if excitations.is_empty() {
        return Err(contract(0, "no [[excitation]] entries".into()));
    }
    let mut names: Vec<&str> = sensors.iter().chain(&excitations).map(|p| p.name.as_str()).collect();
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        return Err(contract(line_of(w[0]), format!("channel name `{}` is used twice", w[0])));
    }
    for list in [&sensors, &excitations] {
        for (i, a) in list.iter().enumerate() {
            if let Some(b) = list[..i].iter().find(|b| b.node == a.node && b.axis == a.axis && a.axis != 0) {
                return Err(contract(
                    line_of(&a.name),
                    format!("`{}` and `{}` have the same UFF node {} and axis {}", b.name, a.name, a.node, a.axis),
                ));
            }
        }
    }
    if raw.datasets.is_empty() {
        return Err(contract(0, "no [[dataset]] entries".into()));
    }
    let mut datasets = Vec::new();
    for d in &raw.datasets {
        let segment = d.segment.unwrap_or(1024);
        if !(64..=1 << 20).contains(&segment) {
            return Err(contract(
                line_of(&d.file),
                format!("dataset {}: segment = {segment}: need 64..=1048576", d.file),
            ));
        }
        let overlap = d.overlap.unwrap_or(0.5);
        if !(0.0..0.95).contains(&overlap) {
            return Err(contract(
                line_of(&d.file),
                format!("dataset {}: overlap = {overlap}: need 0 <= overlap < 0.95", d.file),
            ));
        }
        if let Some(l) = d.level_n
            && !(l.is_finite() && l > 0.0)
        {
            return Err(contract(line_of(&d.file), format!("dataset {}: level_n = {l} must be > 0", d.file)));
        }
        datasets.push(DatasetSpec {
            file: d.file.clone(),
            path: dir.join(&d.file),
            role: d.role,
            level_n: d.level_n,
            segment,
            overlap,
            time_column: d.time.clone().unwrap_or_else(|| "time_s".into()),
        });
    }
    if !datasets.iter().any(|d| d.role == Role::Fit) {
        return Err(contract(0, "no dataset has role = \"fit\"".into()));
    }
    let mut groups = Vec::new();
    for g in &raw.layout.groups {
        for e in &g.elements {
            if !deck.elements.contains_key(e) && !deck.masses.contains_key(e) {
                return Err(Error::Deck(format!(
                    "{}: layout group `{}`: element {e} is not in the deck",
                    toml_path.display(),
                    g.name
                )));
            }
        }
        for p in &g.properties {
            if !deck.properties.contains_key(p) {
                return Err(Error::Deck(format!(
                    "{}: layout group `{}`: property {p} is not in the deck",
                    toml_path.display(),
                    g.name
                )));
            }
        }
        if g.elements.is_empty() && g.properties.is_empty() {
            return Err(contract(
                line_of(&g.name),
                format!("layout group `{}` has no elements and no properties", g.name),
            ));
        }
        groups.push(Group { name: g.name.clone(), elements: g.elements.clone(), properties: g.properties.clone() });
    }
    let mut suspension = Vec::new();
    for s in &raw.layout.suspension {
        let (direction, _) = resolve_direction("layout.suspension", s.grid, s.frame, &s.direction)?;
        suspension.push(Support { grid: s.grid, direction });
    }
    let name = raw
        .name
        .unwrap_or_else(|| dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "test".into()));
    Ok(TestSpec {
        name,
        dir: dir.to_path_buf(),
        toml_path,
        units,
        band_hz: raw.identification.band_hz,
        max_order,
        sensors,
        excitations,
        datasets,
        groups,
        suspension,
    })
}
