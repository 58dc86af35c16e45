//! Exit codes, one rule for every command.

/// Every requested result was computed.
pub const COMPLETE: u8 = 0;
/// Nothing usable came of it: bad settings or inputs, outputs not written.
pub const FATAL: u8 = 1;
/// The command finished, but some paths or scenarios have no result.
pub const PARTIAL: u8 = 2;
