//! The simulations: the paper's rigid-rope model, the flexible multibody model,
//! the sheave model alone, and the checks made before a run.

pub mod flexible;
pub mod lower;
pub mod preflight;
pub mod rigid;
pub mod run;
pub mod sim;
pub mod isolated_sheave;
pub mod summary;

pub use isolated_sheave::IsolatedSheave;
