//! Mutation-style property test over scene fields: a bundled scene with one or
//! two fields set to values from a wide, unit-confused range (0, negatives,
//! 1e-9 to 1e9 times the value, NaN, infinity, wrong types). For every mutant:
//! `check` never panics; where `check` passes, `run` does not exit 2 (what run
//! would refuse, check refuses), it writes only finite numbers, and where
//! `check` fails, `run` fails the same way and writes nothing.

use std::path::Path;

use proptest::prelude::*;

use crate::common::root;

/// Base scenes and the numeric fields mutated in them (dotted paths).
const BASES: &[(&str, &[&str])] = &[
    (
        "scenes/examples/ss3-pm-rao-rigid-ideal-ahc.toml",
        &[
            "simulation.duration_s",
            "simulation.dt_s",
            "simulation.output_interval_s",
            "simulation.initial_swing_deg",
            "sea.ramp_s",
            "sea.heading_deg",
            "sea.components",
            "vessel.length_m",
            "vessel.roll_period_s",
            "a_frame.l_ab_m",
            "rope.diameter_m",
            "rope.youngs_modulus_pa",
            "rope.area_m2",
            "rope.mass_per_length_kg_m",
            "rope.length_m",
            "load.mass_kg",
            "load.volume_m3",
            "load.drag_area_z_m2",
        ],
    ),
    (
        "scenes/bare/line-1000m-heave-direct.toml",
        &[
            "simulation.dt_s",
            "simulation.output_interval_s",
            "bare_line.amplitude_m",
            "bare_line.period_s",
            "bare_line.ramp_s",
            "rope.diameter_m",
            "rope.youngs_modulus_pa",
            "rope.area_m2",
            "rope.mass_per_length_kg_m",
            "rope.length_m",
            "rope.segments.fine_length_m",
            "rope.segments.coarse_length_m",
            "rope.damping.axial_n_s_m",
            "load.mass_kg",
            "load.added_mass_coefficient",
        ],
    ),
    (
        "scenes/contact/ss3-55kN-ahc-contact.toml",
        &[
            "simulation.dt_s",
            "sea.ramp_s",
            "rope.length_m",
            "rope.area_m2",
            "load.mass_kg",
            "sheave.diameter_m",
            "sheave.groove_depth_ratio",
            "drum.position_m",
            "contact.segment_length_m",
            "contact.friction",
            "contact.load_side_length_m",
            "contact.drum_side_length_m",
            "contact.drum_wound_m",
        ],
    ),
];

/// What a field is set to.
#[derive(Debug, Clone)]
enum Mutation {
    /// The base value times a factor.
    Scale(f64),
    /// A fixed number.
    Number(f64),
    /// A string where a number belongs.
    Text,
}

/// Mild changes (half the mutants, so many pass `check` and run), unit slips
/// (×1e-9 … ×1e9), and values that are no number at all.
fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        5 => prop::sample::select(vec![0.3, 0.5, 0.7, 0.9, 1.1, 1.5, 2.0, 3.0])
            .prop_map(Mutation::Scale),
        3 => prop::sample::select(vec![-1.0, 0.0, 1e-9, 1e-6, 1e-3, 0.01, 0.1, 10.0, 1e3, 1e6, 1e9])
            .prop_map(Mutation::Scale),
        1 => prop::sample::select(vec![0.0, -0.0, 1.0, f64::NAN, f64::INFINITY, -1e300])
            .prop_map(Mutation::Number),
        1 => Just(Mutation::Text),
    ]
}

fn set(doc: &mut toml::Table, path: &str, m: &Mutation) {
    let parts: Vec<&str> = path.split('.').collect();
    let mut t = doc;
    for p in &parts[..parts.len() - 1] {
        t = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(Default::default()))
            .as_table_mut()
            .expect("a table");
    }
    let key = parts[parts.len() - 1];
    let old = t.get(key).cloned();
    let num = |x: f64| match &old {
        Some(toml::Value::Integer(_)) if x.is_finite() && x.abs() < 1e15 => {
            toml::Value::Integer(x.round() as i64)
        }
        _ => toml::Value::Float(x),
    };
    let base = match &old {
        Some(toml::Value::Integer(i)) => *i as f64,
        Some(toml::Value::Float(f)) => *f,
        _ => 1.0,
    };
    let new = match (m, &old) {
        (Mutation::Text, _) => toml::Value::String("12 m".into()),
        // Arrays (positions): scale every element.
        (Mutation::Scale(k), Some(toml::Value::Array(a))) => toml::Value::Array(
            a.iter()
                .map(|v| toml::Value::Float(v.as_float().unwrap_or(1.0) * k))
                .collect(),
        ),
        (Mutation::Scale(k), _) => num(base * k),
        (Mutation::Number(x), _) => num(*x),
    };
    t.insert(key.to_string(), new);
}

/// Every number in a CSV body (after the header) and in a JSON summary.
fn all_finite(dir: &Path) -> Result<(), String> {
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).map_err(|e| e.to_string())?;
    for (i, line) in csv.lines().enumerate().skip(1) {
        for cell in line.split(',') {
            let x: f64 = cell.parse().map_err(|_| format!("row {i}: `{cell}`"))?;
            if !x.is_finite() {
                return Err(format!("row {i}: {x}"));
            }
        }
    }
    // serde_json writes a non-finite number as null.
    let json = std::fs::read_to_string(dir.join("summary.json")).map_err(|e| e.to_string())?;
    let v: serde_json::Value = serde_json::from_str(&json).map_err(|e| e.to_string())?;
    // A metric is a number, a flag, or null with its reason in metrics_undefined.
    for (k, m) in v["metrics"].as_object().into_iter().flatten() {
        let explained = m.is_null() && v["metrics_undefined"][k].is_string();
        if !explained && !m.is_boolean() && m.as_f64().is_none_or(|x| !x.is_finite()) {
            return Err(format!("metric {k} = {m}"));
        }
    }
    for (k, q) in v["quantities"].as_object().into_iter().flatten() {
        for stat in ["min", "max", "mean", "std"] {
            if q[stat].as_f64().is_none_or(|x| !x.is_finite()) {
                return Err(format!("{k}.{stat} = {}", q[stat]));
            }
        }
    }
    Ok(())
}

/// One mutant: check, then run; the properties above.
fn try_mutant(base: &str, edits: &[(&str, Mutation)]) -> Result<(), TestCaseError> {
    let src = root().join(base);
    let mut doc: toml::Table = toml::from_str(&std::fs::read_to_string(&src).unwrap()).unwrap();
    for (f, m) in edits {
        set(&mut doc, f, m);
    }
    // Short runs: at most 0.4 s of simulated time (a mutation that lengthens the
    // run is kept within it; one that shortens it stays).
    let sim = doc["simulation"].as_table_mut().unwrap();
    if let Some(toml::Value::Float(d)) = sim.get("duration_s")
        && (d.is_nan() || *d > 0.4)
    {
        sim.insert("duration_s".into(), toml::Value::Float(0.4));
    }
    // The bases name no record or table file, so the mutant can live anywhere.
    let tmp = tempfile::tempdir().unwrap();
    let scene = tmp.path().join("mutant.toml");
    std::fs::write(&scene, toml::to_string(&doc).unwrap()).unwrap();
    let checked = ahcsim::app::check(&scene);
    let out = tmp.path().join("run");
    let ran = ahcsim::app::run(&scene, Some(&out), None);
    if std::env::var_os("AHCSIM_PROPTEST_LOG").is_some() {
        let c = checked.as_ref().map_or_else(|e| e.exit_code(), |_| 0);
        let r = ran.as_ref().map_or_else(|e| e.exit_code(), |_| 0);
        let why = checked
            .as_ref()
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        eprintln!(
            "mutant {base} {edits:?}: check {c} run {r} {}",
            why.lines().next().unwrap_or("")
        );
    }
    match (&checked, &ran) {
        // What only the dynamics can show: exit 3 (numerical trouble, model limit).
        (Ok(_), Err(e)) => prop_assert!(
            e.exit_code() == 3,
            "{edits:?} on {base}: check passed, run failed with exit {}: {e}",
            e.exit_code()
        ),
        (Err(c), Err(r)) => {
            prop_assert_eq!(c.exit_code(), 2, "{:?}: check failed with {}", edits, c);
            prop_assert_eq!(r.exit_code(), 2, "{:?}: run failed with {}", edits, r);
            prop_assert!(!out.exists(), "{:?}: a refused run wrote output", edits);
        }
        (Err(c), Ok(_)) => {
            prop_assert!(
                false,
                "{edits:?} on {base}: check refused it ({c}), run ran it"
            )
        }
        (Ok(_), Ok(_)) => {}
    }
    if out.exists() {
        all_finite(&out).map_err(|e| TestCaseError::fail(format!("{edits:?} on {base}: {e}")))?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        failure_persistence: None,
        // A fixed seed: the same mutants on every machine (a new seed is a new
        // corpus; PROPTEST_RNG_SEED does not apply to a fixed one).
        rng_algorithm: proptest::test_runner::RngAlgorithm::ChaCha,
        rng_seed: proptest::test_runner::RngSeed::Fixed(15),
        .. ProptestConfig::default()
    })]

    #[test]
    fn check_and_run_agree_on_mutated_scenes(
        base in 0..BASES.len(),
        a in any::<prop::sample::Index>(),
        ma in mutation(),
        b in any::<prop::sample::Index>(),
        mb in mutation(),
        two in any::<bool>(),
    ) {
        let (file, fields) = BASES[base];
        let mut edits = vec![(fields[a.index(fields.len())], ma)];
        if two {
            edits.push((fields[b.index(fields.len())], mb));
        }
        try_mutant(file, &edits)?;
    }
}
