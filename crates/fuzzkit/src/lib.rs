//! # fuzzkit: deterministic property tests, opt-in fresh exploration
//!
//! Every property test of the workspace runs through this crate, so that the README's test
//! command exercises the same cases on every run:
//! * [`config`] gives a proptest configuration with a **fixed RNG seed** (derived from the
//!   property's name, so properties draw independent streams) and no failure-persistence
//!   files;
//! * [`check`] runs a property with that configuration and counts the outcome kinds it
//!   returns (a *census*), printed to stderr; a failure panics with the minimal input, the
//!   seed and the command that replays it.
//!
//! Fresh random exploration is opt-in, through two environment variables that
//! `cargo xtask fuzz --cases N [--seed S]` sets:
//! * `TRACTIVE_FUZZ_CASES`: the number of cases of every property (replacing its default),
//!   and `TRACTIVE_FUZZ_CASES_<NAME>` for one property (for example `..._TABULATED`);
//! * `TRACTIVE_FUZZ_SEED`: the base seed, mixed with each property's name.
//!
//! Without them nothing is random. The crate is a development dependency only.

use std::collections::BTreeMap;
use std::sync::Mutex;

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestError, TestRunner};

/// Environment variable overriding the number of cases of every property.
pub const CASES_ENV: &str = "TRACTIVE_FUZZ_CASES";
/// Environment variable setting the base seed of every property.
pub const SEED_ENV: &str = "TRACTIVE_FUZZ_SEED";
/// Base seed of the deterministic default runs.
pub const DEFAULT_SEED: u64 = 0x7472_6163_7469_7665; // "tractive"

/// FNV-1a of the property name, so each property draws its own stream from one base seed.
fn name_hash(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn env_u64(var: &str) -> Option<u64> {
    let v = std::env::var(var).ok()?;
    match v.trim().parse::<u64>() {
        Ok(n) => Some(n),
        Err(_) => panic!("{var} = {v:?} is not a whole number"),
    }
}

/// The base seed in force: `TRACTIVE_FUZZ_SEED`, or [`DEFAULT_SEED`].
pub fn base_seed() -> u64 {
    env_u64(SEED_ENV).unwrap_or(DEFAULT_SEED)
}

/// Whether a fuzz run is in force (`TRACTIVE_FUZZ_CASES` or `TRACTIVE_FUZZ_SEED` set).
/// Properties may scale work per case with it (for example queries per table).
pub fn fuzzing() -> bool {
    std::env::var_os(CASES_ENV).is_some() || std::env::var_os(SEED_ENV).is_some()
}

/// The number of cases in force for the property `name` whose default is `default_cases`:
/// `TRACTIVE_FUZZ_CASES_<NAME>` (name upper-cased), else `TRACTIVE_FUZZ_CASES`, else the
/// default.
pub fn cases_for(name: &str, default_cases: u32) -> u32 {
    let own = format!("{CASES_ENV}_{}", name.to_ascii_uppercase());
    env_u64(&own)
        .or_else(|| env_u64(CASES_ENV))
        .map_or(default_cases, |n| {
            u32::try_from(n).unwrap_or_else(|_| panic!("{CASES_ENV} = {n} exceeds {}", u32::MAX))
        })
}

/// Seed of the property `name` under the base seed in force.
pub fn seed_for(name: &str) -> u64 {
    base_seed() ^ name_hash(name)
}

/// A proptest configuration for the property `name`: `default_cases` cases (unless
/// `TRACTIVE_FUZZ_CASES` says otherwise), the fixed seed [`seed_for`]`(name)`, no
/// failure-persistence files.
pub fn config(name: &str, default_cases: u32) -> Config {
    Config {
        cases: cases_for(name, default_cases),
        rng_seed: RngSeed::Fixed(seed_for(name)),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Counts of the outcome kinds of one property run, by kind name.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Census(pub BTreeMap<&'static str, u64>);

impl Census {
    /// Total number of cases counted.
    pub fn total(&self) -> u64 {
        self.0.values().sum()
    }

    /// The count of one kind (0 when it never occurred).
    pub fn count(&self, kind: &str) -> u64 {
        self.0.get(kind).copied().unwrap_or(0)
    }
}

impl std::fmt::Display for Census {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut first = true;
        for (k, n) in &self.0 {
            if !first {
                write!(f, ", ")?;
            }
            write!(f, "{k} {n}")?;
            first = false;
        }
        Ok(())
    }
}

/// Runs the property `name` over `strategy`: `test` returns the outcome kind of a passing
/// case (for the census) or a failure. Prints the census to stderr and returns it; panics
/// with the minimal failing input, the seed and the replay command when a case fails.
pub fn check<S>(
    name: &str,
    default_cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<&'static str, TestCaseError>,
) -> Census
where
    S: Strategy,
    S::Value: std::fmt::Debug,
{
    let cfg = config(name, default_cases);
    let seed = seed_for(name);
    let n = cfg.cases;
    let census = Mutex::new(BTreeMap::new());
    let mut runner = TestRunner::new(cfg);
    let result = runner.run(&strategy, |v| {
        let kind = test(v)?;
        *census
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .entry(kind)
            .or_insert(0) += 1;
        Ok(())
    });
    let census = Census(
        census
            .into_inner()
            .unwrap_or_else(std::sync::PoisonError::into_inner),
    );
    match result {
        Ok(()) => {
            eprintln!(
                "property {name}: {n} cases, base seed {}, property seed {seed}: {census}",
                base_seed()
            );
            census
        }
        Err(TestError::Fail(why, input)) => panic!(
            "property {name} failed: {why}\nminimal failing input: {input:#?}\n\
             base seed {} (replay: {SEED_ENV}={} {CASES_ENV}={n} cargo test --release ...)",
            base_seed(),
            base_seed()
        ),
        Err(TestError::Abort(why)) => panic!("property {name} aborted: {why}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_differ_by_name_and_are_fixed() {
        assert_ne!(seed_for("a"), seed_for("b"));
        assert_eq!(seed_for("a"), seed_for("a"));
    }

    #[test]
    fn same_seed_same_cases() {
        let draw = || {
            let seen = Mutex::new(Vec::new());
            check("draws", 50, 0.0..1.0f64, |x| {
                seen.lock().unwrap().push(x.to_bits());
                Ok("ok")
            });
            seen.into_inner().unwrap()
        };
        let (a, b) = (draw(), draw());
        assert_eq!(a.len(), cases_for("draws", 50) as usize);
        assert_eq!(a, b, "a property draws the same cases on every run");
    }

    #[test]
    #[should_panic(expected = "property fails failed")]
    fn a_failure_panics_with_the_property_name() {
        check("fails", 10, 0.0..1.0f64, |x| {
            if x >= 0.0 {
                Err(TestCaseError::fail("always"))
            } else {
                Ok("ok")
            }
        });
    }
}
