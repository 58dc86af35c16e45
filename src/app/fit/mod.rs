//! `runout fit`: calibrate a mountain range from observed extreme run-outs
//! (docs/science.md section 2, and section 3 for the regression): the
//! flags (`settings`), which observed run-out is whose (`matching`), the
//! fit itself (`calibrate`), and the command that writes and says it
//! (`command`).

mod calibrate;
mod command;
mod matching;
mod settings;

pub use calibrate::{fit, FitReport};
pub use command::command;
pub use matching::LeftOut;
pub use settings::{FitSettings, MAX_BOOTSTRAP, MIN_BOOTSTRAP};
