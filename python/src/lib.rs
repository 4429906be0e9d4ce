//! `ahcsim._ahcsim`: the Rust side of the Python package. It takes scene text
//! (with the path that names it in errors and resolves its relative paths) and
//! hands back plain Python objects (dicts, lists, numpy arrays); the package's
//! `__init__.py` builds the public API (Scene, run, Result, exceptions) on it.
//! The GIL is released while a scene is checked or run.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::mpsc::{Receiver, sync_channel};

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict, PyList};

use ahcsim::app::{MemoryRun, check_text, run_chunked, run_in_memory};
use ahcsim::model::stepper::Stepper;
use ahcsim::{Error, InputErrors};

/// What a check or a run gave, before it is turned into Python objects.
enum Outcome {
    Ran(MemoryRun),
    Input(InputErrors),
    Other(String),
}

fn outcome(r: ahcsim::Result<MemoryRun>) -> Outcome {
    match r {
        Ok(m) => Outcome::Ran(m),
        Err(Error::Input(e)) => Outcome::Input(e),
        Err(e) => Outcome::Other(e.to_string()),
    }
}

/// Checks `text` as `ahcsim run` checks the file `path`.
fn checked(text: &str, path: &Path) -> ahcsim::Result<ahcsim::Scene> {
    let scene = check_text(text, path)?;
    if external_command(&scene) {
        // Nothing would set the command in a run from start to end.
        return Err(InputErrors::single(
            path,
            "ahc.mode",
            "\"external\" takes its command from a caller stepping the run: use \
             ahcsim.Simulation, not ahcsim.run",
        )
        .into());
    }
    Ok(scene)
}

fn check_and_run(text: &str, path: &Path) -> ahcsim::Result<MemoryRun> {
    run_in_memory(&checked(text, path)?)
}

fn external_command(scene: &ahcsim::Scene) -> bool {
    scene.ahc.mode == ahcsim::control::AhcMode::External
}

/// A column as its f64 values' native-endian bytes (numpy.frombuffer reads them).
fn f64_bytes<'py>(py: Python<'py>, c: &[f64]) -> Bound<'py, PyByteArray> {
    let mut b = Vec::with_capacity(c.len() * 8);
    for x in c {
        b.extend_from_slice(&x.to_ne_bytes());
    }
    PyByteArray::new(py, &b)
}

fn input_errors<'py>(py: Python<'py>, e: &InputErrors) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for x in &e.0 {
        let d = PyDict::new(py);
        d.set_item("file", x.file.to_string_lossy())?;
        d.set_item("line", x.line)?;
        d.set_item("column", x.column)?;
        d.set_item("field", &x.field)?;
        d.set_item("problem", &x.message)?;
        d.set_item("message", x.to_string())?;
        list.append(d)?;
    }
    Ok(list)
}

/// The dict `__init__.py` reads: `input_errors` (a list), `error` (text), or
/// the run's `columns`, `units`, `data` (bytearrays of f64, or none when
/// streamed), `summary_json` (summary.json's text), `events`, `failure`.
fn to_py<'py>(py: Python<'py>, o: Outcome) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    match o {
        Outcome::Input(e) => d.set_item("input_errors", input_errors(py, &e)?)?,
        Outcome::Other(m) => d.set_item("error", m)?,
        Outcome::Ran(m) => {
            let names: Vec<&str> = m.columns.iter().map(|(n, _)| n.as_str()).collect();
            let units: Vec<&str> = m.columns.iter().map(|(_, u)| u.as_str()).collect();
            d.set_item("columns", names)?;
            d.set_item("units", units)?;
            let data = PyList::empty(py);
            for c in m.data {
                data.append(f64_bytes(py, &c))?;
            }
            d.set_item("data", data)?;
            let json = serde_json::to_string_pretty(&m.summary)
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
            d.set_item("summary_json", json)?;
            let events = PyList::empty(py);
            for e in &m.events {
                let ev = PyDict::new(py);
                ev.set_item("time_s", e.time_s)?;
                ev.set_item("level", e.level)?;
                ev.set_item("text", &e.text)?;
                events.append(ev)?;
            }
            d.set_item("events", events)?;
            match &m.failure {
                None => d.set_item("failure", py.None())?,
                Some(f) => {
                    let fd = PyDict::new(py);
                    fd.set_item("message", f.to_string())?;
                    fd.set_item("exit_code", f.exit_code())?;
                    d.set_item("failure", fd)?;
                }
            }
        }
    }
    Ok(d)
}

/// Checks scene text as `ahcsim check` checks a file: a list of error dicts,
/// empty when the scene is valid.
#[pyfunction]
fn check<'py>(py: Python<'py>, text: String, path: PathBuf) -> PyResult<Bound<'py, PyList>> {
    match py.detach(|| check_text(&text, &path)) {
        Ok(_) => Ok(PyList::empty(py)),
        Err(Error::Input(e)) => input_errors(py, &e),
        Err(e) => Err(PyRuntimeError::new_err(e.to_string())),
    }
}

/// Checks a scene file as `ahcsim check` does (the file read by Rust: its
/// bytes' errors, such as text that is not UTF-8, are the command's).
#[pyfunction]
fn check_path<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyList>> {
    match py.detach(|| ahcsim::app::check(&path)) {
        Ok(_) => Ok(PyList::empty(py)),
        Err(Error::Input(e)) => input_errors(py, &e),
        Err(e) => Err(PyRuntimeError::new_err(e.to_string())),
    }
}

/// Runs scene text in memory (see `to_py` for the dict).
#[pyfunction]
fn run<'py>(py: Python<'py>, text: String, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let o = py.detach(|| outcome(check_and_run(&text, &path)));
    to_py(py, o)
}

/// Runs scenes `(text, path)` in parallel on `workers` threads (None: one per
/// core), the results in input order.
#[pyfunction]
#[pyo3(signature = (scenes, workers=None))]
fn run_many<'py>(
    py: Python<'py>,
    scenes: Vec<(String, PathBuf)>,
    workers: Option<usize>,
) -> PyResult<Bound<'py, PyList>> {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(workers.unwrap_or(0))
        .build()
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let outs: Vec<Outcome> = py.detach(|| {
        pool.install(|| {
            scenes
                .par_iter()
                .map(|(t, p)| outcome(check_and_run(t, p)))
                .collect()
        })
    });
    let list = PyList::empty(py);
    for o in outs {
        list.append(to_py(py, o)?)?;
    }
    Ok(list)
}

enum Msg {
    Chunk(Vec<Vec<f64>>),
    Done(Outcome),
}

/// A run on a thread of its own, its rows read in chunks: each `next()` is a
/// list of bytearrays of f64 (one per column), then the run's dict (as `run`, with
/// no data) and the end.
#[pyclass(module = "ahcsim._ahcsim")]
struct Stream {
    rx: Mutex<Option<Receiver<Msg>>>,
    columns: Vec<String>,
}

#[pymethods]
impl Stream {
    #[new]
    fn new(py: Python<'_>, text: String, path: PathBuf, chunk_rows: usize) -> PyResult<Self> {
        if chunk_rows == 0 {
            return Err(PyValueError::new_err("chunk_rows must be at least 1"));
        }
        // Two chunks in flight: the run keeps ahead of the reader, bounded.
        let (tx, rx) = sync_channel(2);
        let columns = match py.detach(|| checked(&text, &path)) {
            Err(e) => {
                tx.send(Msg::Done(outcome(Err(e)))).expect("room for one");
                vec![]
            }
            Ok(scene) => {
                let columns = ahcsim::model::lower::run_shape(&scene)
                    .columns
                    .iter()
                    .map(|(n, _)| n.to_string())
                    .collect();
                std::thread::spawn(move || {
                    let mut open = true;
                    let r = run_chunked(&scene, chunk_rows, &mut |c: &[Vec<f64>]| {
                        // A reader that stopped: the rest is dropped.
                        open = open && tx.send(Msg::Chunk(c.to_vec())).is_ok();
                    });
                    let _ = tx.send(Msg::Done(outcome(r)));
                });
                columns
            }
        };
        Ok(Stream {
            rx: Mutex::new(Some(rx)),
            columns,
        })
    }

    /// The column names of the chunks (empty when the scene is bad).
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.columns.clone()
    }

    fn __iter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    /// The next chunk (a list of arrays), then the final dict, then None.
    fn __next__<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        let mut guard = self.rx.lock().expect("not poisoned");
        let Some(rx) = guard.take() else {
            return Ok(None);
        };
        // The receiver goes with the wait (it is Send, not Sync), and comes back.
        let (rx, msg) = py.detach(move || {
            let m = rx.recv();
            (rx, m)
        });
        *guard = Some(rx);
        match msg {
            Ok(Msg::Chunk(cols)) => {
                let list = PyList::empty(py);
                for c in cols {
                    list.append(f64_bytes(py, &c))?;
                }
                Ok(Some(list.into_any()))
            }
            Ok(Msg::Done(o)) => {
                *guard = None;
                Ok(Some(to_py(py, o)?.into_any()))
            }
            Err(_) => {
                *guard = None;
                Err(PyRuntimeError::new_err(
                    "the run's thread ended without a result",
                ))
            }
        }
    }
}

/// A run stepped from Python (`ahcsim.Simulation`): it holds the simulation
/// and steps it while the GIL is held (the rig is not `Send`).
#[pyclass(module = "ahcsim._ahcsim", unsendable)]
struct Simulation {
    inner: Stepper,
}

#[pymethods]
impl Simulation {
    /// The run of scene text at t = 0, or the dict `run` gives for bad input.
    #[staticmethod]
    fn open<'py>(py: Python<'py>, text: String, path: PathBuf) -> PyResult<Bound<'py, PyAny>> {
        match check_text(&text, &path).and_then(|s| Ok(Stepper::new(&s)?)) {
            Ok(inner) => Ok(Bound::new(py, Simulation { inner })?.into_any()),
            Err(e) => Ok(to_py(py, outcome(Err(e)))?.into_any()),
        }
    }

    /// Steps to the step nearest `t_s`; a RuntimeError says why a step failed.
    fn advance_to(&mut self, t_s: f64) -> PyResult<()> {
        self.inner
            .advance_to(t_s)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// One step; a RuntimeError says why it failed.
    fn step(&mut self) -> PyResult<()> {
        self.inner
            .step()
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// The AHC controller's inputs for the next step (None for the rigid
    /// model): `time_s`, `b_heave_m`, `b_heave_rate_m_s`, `tension_n`.
    fn ahc_input<'py>(&mut self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(a) = self.inner.ahc_input() else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("time_s", a.time_s)?;
        d.set_item("b_heave_m", a.b_heave_m)?;
        d.set_item("b_heave_rate_m_s", a.b_heave_rate_m_s)?;
        d.set_item("tension_n", a.tension_n)?;
        Ok(Some(d))
    }

    /// Sets `ahc.mode = "external"`'s payout (m) and line speed (m/s): a
    /// ValueError for another mode or a value not finite.
    fn set_ahc_command(&mut self, payout_m: f64, speed_m_s: f64) -> PyResult<()> {
        self.inner
            .set_ahc_command(payout_m, speed_m_s)
            .map_err(command_error)
    }

    /// As `set_ahc_command`, and the payout at t = 0: the run built again
    /// under it (before the first step only).
    fn set_ahc_start(&mut self, payout_m: f64, speed_m_s: f64) -> PyResult<()> {
        self.inner
            .set_ahc_start(payout_m, speed_m_s)
            .map_err(command_error)
    }

    /// The state now: the values of a timeseries.csv row, in column order.
    fn row(&self) -> Vec<f64> {
        self.inner.row()
    }

    #[getter]
    fn columns(&self) -> Vec<&'static str> {
        self.inner.columns().iter().map(|(n, _)| *n).collect()
    }

    #[getter]
    fn units(&self) -> Vec<&'static str> {
        self.inner.columns().iter().map(|(_, u)| *u).collect()
    }

    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    #[getter]
    fn steps(&self) -> u64 {
        self.inner.steps()
    }

    #[getter]
    fn dt_s(&self) -> f64 {
        self.inner.dt_s()
    }

    #[getter]
    fn end_s(&self) -> f64 {
        self.inner.end_s()
    }

    #[getter]
    fn stopped(&self) -> bool {
        self.inner.stopped()
    }
}

/// An AHC command's error: a ValueError for the command itself (another mode,
/// a value not finite), a RuntimeError for a run built again that fails.
fn command_error(e: Error) -> PyErr {
    match e {
        Error::Other(m) => PyValueError::new_err(m),
        e => PyRuntimeError::new_err(e.to_string()),
    }
}

/// TOML text of a scene given as JSON (a dict from Python's `json.dumps`):
/// integers stay integers, floats floats; null has no TOML form.
#[pyfunction]
fn json_to_toml(json: &str) -> PyResult<String> {
    let v: toml::Value =
        serde_json::from_str(json).map_err(|e| PyValueError::new_err(e.to_string()))?;
    toml::to_string(&v).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// The Rust side of the `ahcsim` package.
#[pymodule]
fn _ahcsim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(check_path, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(run_many, m)?)?;
    m.add_function(wrap_pyfunction!(json_to_toml, m)?)?;
    m.add_class::<Stream>()?;
    m.add_class::<Simulation>()?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
