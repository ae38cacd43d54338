//! Rear-axle regenerative braking under load transfer (seed 001).
