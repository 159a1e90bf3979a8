//! Direct steady-state solution (V-11).
