//! Compiles the variadic logger callback (`c/logger.c`) into a static library.

fn main() {
    println!("cargo:rerun-if-changed=c/logger.c");
    cc::Build::new()
        .file("c/logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("regenblend_fmu_testhost_logger");
}
