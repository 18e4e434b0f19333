//! Synthetic scanned buildings.
