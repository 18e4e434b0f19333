//! scanwalk facade
#![warn(missing_docs)]
