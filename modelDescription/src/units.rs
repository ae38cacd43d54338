//! UnitDefinitions: every unit a Real in the table uses, with its SI base-unit exponents
//! (FMI 2.0 §2.2.2, element BaseUnit).

/// One unit: its name and the exponents of (kg, m, s, A, K, mol, cd, rad).
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub a: i32,
    pub rad: i32,
}

const fn unit(name: &'static str, kg: i32, m: i32, s: i32, a: i32, rad: i32) -> Unit {
    Unit {
        name,
        kg,
        m,
        s,
        a,
        rad,
    }
}

/// All units, sorted by name.
pub static UNITS: [Unit; 19] = [
    unit("1", 0, 0, 0, 0, 0),
    unit("A", 0, 0, 0, 1, 0),
    unit("C", 0, 0, 1, 1, 0),
    unit("H", 1, 2, -2, -2, 0),
    unit("J", 1, 2, -2, 0, 0),
    unit("N", 1, 1, -2, 0, 0),
    unit("N.m", 1, 2, -2, 0, 0),
    unit("Ohm", 1, 2, -3, -2, 0),
    unit("V", 1, 2, -3, -1, 0),
    unit("W", 1, 2, -3, 0, 0),
    unit("Wb", 1, 2, -2, -1, 0),
    unit("kg", 1, 0, 0, 0, 0),
    unit("kg/m3", 1, -3, 0, 0, 0),
    unit("m", 0, 1, 0, 0, 0),
    unit("m/s", 0, 1, -1, 0, 0),
    unit("m/s2", 0, 1, -2, 0, 0),
    unit("m2", 0, 2, 0, 0, 0),
    unit("rad/s", 0, 0, -1, 0, 1),
    unit("s", 0, 0, 1, 0, 0),
];

/// The unit called `name`.
pub fn find(name: &str) -> Option<&'static Unit> {
    UNITS.iter().find(|u| u.name == name)
}
