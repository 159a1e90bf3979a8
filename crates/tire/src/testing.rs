//! Conformance checks for tire models.
