//! dhm
#![warn(missing_docs)]
