//! Road load and the wheel-to-machine mapping (seed 000, eqs 10–11).
