//! Shared runner of the property tests (`tests/prop_*.rs`): proptest with a fixed seed, so
//! that every run draws the same cases, and a failure message that names the seed and the
//! shrunk input.
//!
//! - `PROPTEST_RNG_SEED=<u64>` replaces the fixed seed (to explore, or to replay a failure);
//! - `PROPTEST_CASES=<n>` replaces every property's case count.
//!
//! Failures are not persisted to disk: the seed in the message reproduces them.
#![allow(dead_code)]

pub mod geometry;

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestError, TestRunner};
use std::fmt::Debug;

/// The seed every property starts from unless `PROPTEST_RNG_SEED` says otherwise.
pub const DEFAULT_SEED: u64 = 0x5011_61A9_A000_0001;

pub fn seed() -> u64 {
    match std::env::var("PROPTEST_RNG_SEED") {
        Ok(s) => s.trim().parse().unwrap_or_else(|_| panic!("PROPTEST_RNG_SEED={s:?} is not a u64")),
        Err(_) => DEFAULT_SEED,
    }
}

fn cases_override() -> Option<u32> {
    std::env::var("PROPTEST_CASES").ok().map(|s| s.trim().parse().unwrap_or_else(|_| panic!("PROPTEST_CASES={s:?} is not a u32")))
}

/// Runs `test` on `cases` values drawn from `strategy`, from the fixed seed. On failure,
/// panics with the property's name, the seed, the reason and the minimal (shrunk) input.
pub fn check<S>(name: &str, cases: u32, strategy: S, test: impl Fn(S::Value) -> Result<(), TestCaseError>)
where
    S: Strategy,
    S::Value: Debug,
{
    let seed = seed();
    let config = Config {
        cases: cases_override().unwrap_or(cases),
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        // Rejections come from inputs that miss the region a property is about (points
        // outside a random cage); allow many before calling the generator broken.
        max_global_rejects: 100_000,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    match runner.run(&strategy, test) {
        Ok(()) => {}
        Err(TestError::Fail(reason, value)) => panic!(
            "property `{name}` failed (PROPTEST_RNG_SEED={seed} reproduces it): {reason}\nminimal failing input: {value:#?}"
        ),
        Err(TestError::Abort(reason)) => panic!("property `{name}` aborted (PROPTEST_RNG_SEED={seed}): {reason}"),
    }
}

