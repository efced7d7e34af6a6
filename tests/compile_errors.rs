//! Compile-fail tests of `robot!`: every bad call is a compile error with a
//! clear message at the offending token (`tests/ui/*.rs`, each with its
//! `.stderr`; regenerate with `TRYBUILD=overwrite`, then read them).

/// trybuild compiles each case in a crate of its own under `target/`, so the
/// cases' paths (`tests/ui/data/...`) are resolved against this crate's
/// directory through `ARTICULATE_MANIFEST_DIR`, which trybuild then shows as `$DIR`.
#[test]
fn compile_errors() {
    std::env::set_var("ARTICULATE_MANIFEST_DIR", env!("CARGO_MANIFEST_DIR"));
    trybuild::TestCases::new().compile_fail("tests/ui/*.rs");
}
