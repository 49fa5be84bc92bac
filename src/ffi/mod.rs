//! C ABI (being built; see the C ABI issue).
