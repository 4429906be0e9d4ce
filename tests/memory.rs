//! The in-memory run (`app::run_in_memory`, `app::run_chunked`, what the Python
//! package calls) against the run folder `app::run_scene` writes for the same
//! scene: every value of timeseries.csv parsed back (shortest round-trip floats,
//! so bit for bit), summary.json byte for byte, and the chunks joined.

use ahcsim::app::{run_chunked, run_in_memory, run_scene};

use crate::common::{root, scene_from};

/// A bundled scene cut to `duration_s`, as if it were a file in its folder.
fn cut(rel: &str, duration_s: f64) -> ahcsim::Scene {
    let path = root().join(rel);
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text.replacen("duration_s = ", &format!("duration_s = {duration_s} # "), 1);
    scene_from(&text, path.parent().unwrap()).unwrap()
}

fn same_as_run_folder(scene: &ahcsim::Scene) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    run_scene(scene, &out, None).unwrap();
    let mem = run_in_memory(scene).unwrap();
    assert!(mem.failure.is_none());
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let names: Vec<&str> = mem.columns.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(header, names);
    let mut rows = 0;
    for (r, line) in lines.enumerate() {
        for (c, v) in line.split(',').enumerate() {
            let x: f64 = v.parse().unwrap();
            assert_eq!(
                x.to_bits(),
                mem.data[c][r].to_bits(),
                "{} row {r}",
                names[c]
            );
        }
        rows += 1;
    }
    assert!(rows > 10);
    assert!(mem.data.iter().all(|c| c.len() == rows));
    let json = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert_eq!(
        serde_json::to_string_pretty(&mem.summary).unwrap() + "\n",
        json
    );
    // Chunks of 7 rows (not a divisor of the row count): joined, the same data.
    let mut joined = vec![vec![]; names.len()];
    let mut sizes = vec![];
    let chunked = run_chunked(scene, 7, &mut |chunk: &[Vec<f64>]| {
        sizes.push(chunk[0].len());
        for (j, c) in joined.iter_mut().zip(chunk) {
            j.extend_from_slice(c);
        }
    })
    .unwrap();
    assert!(chunked.data.is_empty());
    assert_eq!(&sizes[..sizes.len() - 1], &vec![7; sizes.len() - 1][..]);
    assert_eq!(sizes.iter().sum::<usize>(), rows);
    let bits = |d: &[Vec<f64>]| -> Vec<Vec<u64>> {
        d.iter()
            .map(|c| c.iter().map(|x| x.to_bits()).collect())
            .collect()
    };
    assert_eq!(bits(&joined), bits(&mem.data));
    assert_eq!(chunked.summary, mem.summary);
}

#[test]
fn memory_run_equals_the_run_folder_rigid() {
    same_as_run_folder(&cut("scenes/paper/table2-level3-rigid.toml", 20.0));
}

#[test]
fn memory_run_equals_the_run_folder_flexible() {
    same_as_run_folder(&cut("scenes/bare/line-1000m-heave-direct.toml", 15.0));
}

#[test]
fn memory_run_reports_the_slack_events() {
    // The paper's 3000 m line without AHC in the level 4 sea goes slack: the
    // summary counts slack spells on the output rows, and the events hold the
    // event log's warning for each (it sees every step, so at least as many).
    let scene = cut("scenes/paper/table5-level4-55kN-3000m-ahc-off.toml", 60.0);
    let mem = run_in_memory(&scene).unwrap();
    let Some(ahcsim::observe::Metric::Count(spells)) = mem.summary.metrics.get("slack_events")
    else {
        panic!(
            "no slack count: {:?}",
            mem.summary.metrics.get("slack_events")
        );
    };
    let logged = mem
        .events
        .iter()
        .filter(|e| e.text.starts_with("slack:"))
        .count();
    assert!(*spells > 0, "the scene should go slack in 60 s");
    assert!(
        logged as u64 >= *spells,
        "{logged} logged, {spells} counted"
    );
    assert!(mem.events.windows(2).all(|w| w[0].time_s <= w[1].time_s));
}

#[test]
fn stepper_gives_the_run_s_rows() {
    // A run stepped by its caller (model::stepper, the Python package's
    // Simulation) to each output instant: the rows of the whole run, bit for bit.
    // 2.33 s is no whole number of the rigid scene's 0.05 s rows: the run's end
    // is its last row, and the stepper's end is that row's time, where a loop
    // on `time < end_s` stops (233 steps of 10 ms; 0.01 · 233 is
    // 2.3300000000000001 in floating point).
    for scene in [
        cut("scenes/paper/table2-level3-rigid.toml", 10.0),
        cut("scenes/paper/table2-level3-rigid.toml", 2.33),
        cut("scenes/bare/line-1000m-heave-direct.toml", 6.0),
    ] {
        let mut st = ahcsim::model::stepper::Stepper::new(&scene).unwrap();
        while st.time() < st.end_s() {
            st.step().unwrap();
        }
        let want = (scene.simulation.duration_s / scene.simulation.dt_s).round() as u64;
        assert_eq!(st.steps(), want, "a loop on time < end_s");
        let mem = run_in_memory(&scene).unwrap();
        let mut st = ahcsim::model::stepper::Stepper::new(&scene).unwrap();
        assert_eq!(st.columns().len(), mem.columns.len());
        let times = &mem.data[0];
        for (k, &t) in times.iter().enumerate() {
            st.advance_to(t).unwrap();
            assert_eq!(st.time(), t);
            let row = st.row();
            for (c, col) in mem.data.iter().enumerate() {
                assert_eq!(
                    row[c].to_bits(),
                    col[k].to_bits(),
                    "{} at {t} s",
                    mem.columns[c].0
                );
            }
        }
        assert_eq!(st.end_s(), *times.last().unwrap());
    }
}
