//! Whole-trajectory integration (being built; see the flight-profile issue).
