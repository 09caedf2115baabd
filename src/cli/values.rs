//! Parsers of the command-line options' numbers: each value a user types is checked here,
//! with a message that says what is wrong with it, before it reaches a `Duration`, a
//! division or a loop bound (`Duration::from_secs_f64` panics on a negative, infinite, NaN
//! or huge value; a rate of 0 is an infinite period).

/// The longest time an option may give (s): about 31 years, far inside `Duration`'s range.
const MAX_SECONDS: f64 = 1e9;

/// A finite number.
fn finite(s: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|_| format!("`{s}` is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{s}` is not a finite number"))
    }
}

/// A finite number in `[lo, hi]`.
fn within(s: &str, lo: f64, hi: f64) -> Result<f64, String> {
    let v = finite(s)?;
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v} is outside [{lo}, {hi}]"))
    }
}

/// A length of time > 0 (s).
pub fn seconds(s: &str) -> Result<f64, String> {
    let v = within(s, 0.0, MAX_SECONDS)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err("a length of time must be > 0".into())
    }
}

/// A wait ≥ 0 (s).
pub fn wait_seconds(s: &str) -> Result<f64, String> {
    within(s, 0.0, MAX_SECONDS)
}

/// A rate in Hz, from one message a day to 10 kHz.
pub fn rate_hz(s: &str) -> Result<f64, String> {
    within(s, 1.0 / 86_400.0, 10_000.0)
}

/// A playback speed factor, 0.001 to 1000.
pub fn speed(s: &str) -> Result<f64, String> {
    within(s, 1e-3, 1e3)
}

/// A distance ≥ 0 up to a metre (a margin, a tolerance of the robot's workspace).
pub fn metres(s: &str) -> Result<f64, String> {
    within(s, 0.0, 1.0)
}

/// A tolerance or step > 0 up to 1 (of a state, of seconds).
pub fn small_positive(s: &str) -> Result<f64, String> {
    let v = within(s, 0.0, 1.0)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err("must be > 0".into())
    }
}

/// A count ≥ 1.
pub fn count(s: &str) -> Result<usize, String> {
    let v: usize = s.trim().parse().map_err(|_| format!("`{s}` is not a whole number"))?;
    if v >= 1 {
        Ok(v)
    } else {
        Err("must be at least 1".into())
    }
}

/// Most Gaussian components a model may have (a bigger K is a typo, and its parameter
/// count would overflow the optimiser's sizes).
pub const MAX_COMPONENTS: usize = 1000;
/// Most iterations an optimiser may be given.
pub const MAX_ITERATIONS: u64 = 10_000_000;

/// A number of Gaussian components: 1 to [`MAX_COMPONENTS`].
pub fn components(s: &str) -> Result<usize, String> {
    let v = count(s)?;
    if v <= MAX_COMPONENTS {
        Ok(v)
    } else {
        Err(format!("at most {MAX_COMPONENTS} components"))
    }
}

/// An iteration budget: 1 to [`MAX_ITERATIONS`].
pub fn iterations(s: &str) -> Result<u64, String> {
    let v: u64 = s.trim().parse().map_err(|_| format!("`{s}` is not a whole number"))?;
    if (1..=MAX_ITERATIONS).contains(&v) {
        Ok(v)
    } else {
        Err(format!("must lie in 1..={MAX_ITERATIONS}"))
    }
}

/// `--refine-iterations` and `--warp-translations` act on the candidates of `--select-starts`
/// (`train ds`, `lasa`): either without any is refused rather than ignored.
pub fn candidates_are_selected(
    select_starts: u64,
    refine_iterations: u64,
    warp_translations: usize,
) -> anyhow::Result<()> {
    if (refine_iterations > 0 || warp_translations > 0) && select_starts == 0 {
        anyhow::bail!("--refine-iterations and --warp-translations need --select-starts (1 or more)");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_bad_number_is_refused_with_a_reason() {
        for bad in ["-1", "inf", "nan", "NaN", "1e300", "0", "", "x"] {
            let err = seconds(bad).expect_err(bad);
            assert!(!err.is_empty(), "{bad}");
        }
        assert_eq!(seconds("2.5"), Ok(2.5));
        assert_eq!(wait_seconds("0"), Ok(0.0));
        assert!(wait_seconds("inf").is_err() && wait_seconds("-0.5").is_err());
        assert!(rate_hz("0").is_err() && rate_hz("1e-9").is_err() && rate_hz("1e6").is_err());
        assert_eq!(rate_hz("100"), Ok(100.0));
        assert!(speed("0").is_err() && speed("2").is_ok());
        assert!(metres("-0.01").is_err() && metres("0.025").is_ok());
        assert!(small_positive("0").is_err() && small_positive("0.01").is_ok());
        assert!(count("0").is_err() && count("-3").is_err() && count("7") == Ok(7));
    }
}
