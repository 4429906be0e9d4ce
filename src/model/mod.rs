//! The simulations and what runs them: the lowering of a scene to specs
//! ([`lower`]), the [`sim::Simulation`] seam and its step loop, the entry point
//! ([`run::simulate`]), the paper's rigid-rope model ([`rigid`]), the flexible
//! multibody model ([`flexible`]), the sheave model alone ([`IsolatedSheave`]),
//! the run's summary, and the checks made before a run ([`preflight`]).

pub mod case;
pub mod flexible;
pub mod isolated_sheave;
pub mod lower;
pub mod preflight;
pub mod resolved;
pub mod rigid;
pub mod run;
pub mod sim;
pub mod stepper;
pub mod summary;

pub use isolated_sheave::IsolatedSheave;
