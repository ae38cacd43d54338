//! EPA drive schedules: reading the files in `schedules/`.
