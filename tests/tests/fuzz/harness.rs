//! The fuzzing engine: seeded mutations of example inputs (byte edits and extreme-number
//! substitutions), each case run on its own thread with a time limit, asserting no panic, no
//! hang and no non-finite number in a successful result.
//!
//! A target is a name, its seed inputs and a function from the (mutated) text to the `Debug`
//! text of its result; adding one is one line in `fuzz.rs`. `FUZZ_SECONDS` sets the time per
//! target (default [`DEFAULT_SECONDS`]) and `FUZZ_SEED` the seed (default fixed: CI runs the
//! same cases in the same order; on a slower machine it runs a prefix of them).
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Seconds of mutated cases per target by default.
pub const DEFAULT_SECONDS: f64 = 2.5;
/// The longest a single case may take before it counts as a hang. A hang detector, not a
/// timing test: each target bounds the work of a case by its sizes (the design target's grid,
/// beam, iterations and durations; the integrators' step limits), which the slowest case of
/// the seeded run does in a few seconds on an idle machine; 300 s leaves room for a loaded,
/// slower one (a case once took more than 20 s while another build shared the two cores).
pub const CASE_LIMIT: Duration = Duration::from_secs(300);
/// The most cases per target (a fast target stops here before its time is up).
pub const MAX_CASES: usize = 4000;

/// Numbers substituted for the numbers of the seed inputs.
pub const EXTREMES: &[&str] = &[
    "0",
    "-0",
    "1e-300",
    "-1e-300",
    "1e300",
    "-1e300",
    "5e-324",
    "1.7976931348623157e308",
    "1e999",
    "NaN",
    "nan",
    "inf",
    "-inf",
    "18446744073709551615",
    "9223372036854775807",
    "-9223372036854775808",
    "4294967296",
    "1000000000",
    "-1",
    "1e-9",
    "1e154",
    "",
];

/// What a target does with one input: `Ok(Debug text of the result)` or `Err(message)`.
pub type Run = fn(&str) -> Result<String, String>;

/// A fuzz target.
pub struct Target {
    /// Its name, in failure messages.
    pub name: &'static str,
    /// The unmutated inputs (they must succeed).
    pub seeds: Vec<String>,
    /// The function under test.
    pub run: Run,
}

/// Spans of the number-like tokens of `text` (digits with signs, points and exponents).
fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let is_num = |b: u8| b.is_ascii_digit() || b"+-.eE".contains(&b);
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if is_num(text[i]) {
            let start = i;
            while i < text.len() && is_num(text[i]) {
                i += 1;
            }
            if text[start..i].iter().any(u8::is_ascii_digit) {
                spans.push((start, i));
            }
        } else {
            i += 1;
        }
    }
    spans
}

/// One to four random edits of `seed`.
pub fn mutate(rng: &mut ChaCha8Rng, seed: &str) -> String {
    String::from_utf8_lossy(&mutate_bytes(rng, seed.as_bytes().to_vec())).into_owned()
}

/// One to four random edits of the bytes `b`: number substitutions (in text and in the ASCII
/// parts of a binary file), byte changes, deletions, duplicated lines and truncation.
pub fn mutate_bytes(rng: &mut ChaCha8Rng, mut b: Vec<u8>) -> Vec<u8> {
    for _ in 0..rng.random_range(1..=4) {
        let len = b.len();
        match rng.random_range(0..10) {
            0..=5 => {
                let spans = number_spans(&b);
                if spans.is_empty() {
                    continue;
                }
                let (s, e) = spans[rng.random_range(0..spans.len())];
                let with = EXTREMES[rng.random_range(0..EXTREMES.len())].as_bytes();
                b.splice(s..e, with.iter().copied());
            }
            6 if len > 0 => {
                let i = rng.random_range(0..len);
                b[i] = rng.random::<u8>();
            }
            7 if len > 0 => {
                let i = rng.random_range(0..len);
                let j = (i + rng.random_range(1..=16)).min(len);
                b.drain(i..j);
            }
            8 if len > 0 => {
                // Duplicate a line.
                let i = rng.random_range(0..len);
                let start = b[..i].iter().rposition(|&c| c == b'\n').map_or(0, |p| p + 1);
                let end = b[i..].iter().position(|&c| c == b'\n').map_or(len, |p| i + p + 1);
                let line: Vec<u8> = b[start..end].to_vec();
                b.splice(end..end, line);
            }
            _ if len > 0 => {
                b.truncate(rng.random_range(0..len));
            }
            _ => {}
        }
    }
    b
}

/// The non-finite numbers printed in a `Debug` text (`NaN`, `inf`, `-inf` as whole tokens).
pub fn non_finite_tokens(debug: &str) -> Vec<&str> {
    debug
        .split(|c: char| !(c.is_alphanumeric() || c == '-' || c == '.' || c == '_'))
        .filter(|t| matches!(*t, "NaN" | "inf" | "-inf"))
        .collect()
}

/// Runs `run(input)` on its own thread; `Err` describes a panic or a hang.
fn run_case(run: Run, input: String) -> Result<Result<String, String>, String> {
    run_job(move || run(&input))
}

/// Runs `job` on its own thread; `Err` describes a panic or a hang (more than [`CASE_LIMIT`]).
pub fn run_job(
    job: impl FnOnce() -> Result<String, String> + Send + std::panic::UnwindSafe + 'static,
) -> Result<Result<String, String>, String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let out = std::panic::catch_unwind(job);
        let _ = tx.send(out);
    });
    match rx.recv_timeout(CASE_LIMIT) {
        Ok(Ok(result)) => Ok(result),
        Ok(Err(panic)) => {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(format!("panicked: {msg}"))
        }
        Err(_) => Err(format!("took more than {} s", CASE_LIMIT.as_secs())),
    }
}

/// Fuzzes `target` for the configured time; panics with the input of the first failing case.
pub fn fuzz(target: &Target) -> usize {
    let (seconds, mut rng) = budget(target.name);
    let check = |case: usize, input: &str, outcome: Result<Result<String, String>, String>| match outcome {
        Err(why) => panic!("fuzz {} case {case} {why}; input:\n{input}", target.name),
        Ok(Ok(debug)) => {
            let bad = non_finite_tokens(&debug);
            assert!(
                bad.is_empty(),
                "fuzz {} case {case}: non-finite {bad:?} in a success; input:\n{input}",
                target.name
            );
        }
        Ok(Err(message)) => {
            assert!(
                !message.is_empty() && !message.contains('\n'),
                "fuzz {} case {case}: message {message:?}",
                target.name
            );
        }
    };
    for (k, s) in target.seeds.iter().enumerate() {
        let outcome = run_case(target.run, s.clone());
        assert!(matches!(outcome, Ok(Ok(_))), "fuzz {}: seed {k} fails: {outcome:?}", target.name);
        check(0, s, outcome);
    }
    let start = Instant::now();
    let mut cases = 0;
    while cases < MAX_CASES && start.elapsed().as_secs_f64() < seconds {
        cases += 1;
        let seed_text = &target.seeds[rng.random_range(0..target.seeds.len())];
        let input = mutate(&mut rng, seed_text);
        let outcome = run_case(target.run, input.clone());
        check(cases, &input, outcome);
    }
    cases
}

/// The time per target (`FUZZ_SECONDS`) and the target's random-number generator (from
/// `FUZZ_SEED` and its name).
pub fn budget(name: &str) -> (f64, ChaCha8Rng) {
    let seconds: f64 = std::env::var("FUZZ_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(DEFAULT_SECONDS);
    let seed: u64 = std::env::var("FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(20261216);
    (seconds, ChaCha8Rng::seed_from_u64(seed ^ name.bytes().fold(0u64, |h, b| h.rotate_left(5) ^ b as u64)))
}

/// The `key = value` numbers of an argument section (one per line; `#` starts a comment).
pub fn numbers(text: &str) -> Result<std::collections::HashMap<String, f64>, String> {
    let mut out = std::collections::HashMap::new();
    for line in text.lines().map(|l| l.split('#').next().unwrap_or("").trim()).filter(|l| !l.is_empty()) {
        let (k, v) = line.split_once('=').ok_or_else(|| format!("not key = value: {line}"))?;
        let v: f64 = v.trim().parse().map_err(|_| format!("not a number: {line}"))?;
        out.insert(k.trim().to_string(), v);
    }
    Ok(out)
}

/// Splits a multi-part input at its `#--- name ---` lines: the parts in order.
pub fn parts(text: &str, n: usize) -> Result<Vec<&str>, String> {
    let parts: Vec<&str> = text.split("#---\n").collect();
    if parts.len() == n { Ok(parts) } else { Err(format!("{} parts, expected {n}", parts.len())) }
}

/// Joins parts with the separator [`parts`] splits at.
pub fn join(parts: &[&str]) -> String {
    parts.join("#---\n")
}
