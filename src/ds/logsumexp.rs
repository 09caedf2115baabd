//! Numerically stable log-sum-exp, batch and streaming, written once for GMM likelihoods
//! and the responsibility-weighted sums of GMR (seed 002 eq. 5–6).

/// `ln Σᵢ exp(vᵢ)` without overflow; `-∞` for an empty slice.
#[inline]
pub fn log_sum_exp(v: &[f64]) -> f64 {
    let m = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !m.is_finite() {
        return m;
    }
    m + v.iter().map(|x| (x - m).exp()).sum::<f64>().ln()
}

/// Streaming `Σᵢ exp(lᵢ) yᵢ / Σᵢ exp(lᵢ)` in one pass without overflow: the running
/// maximum `m` of the `lᵢ` is kept and every weight is `exp(lᵢ − m)`; when a new maximum
/// arrives the sums so far are rescaled by `exp(m_old − m_new)`.
#[derive(Debug, Clone, Copy)]
pub struct StreamingLogWeights {
    max_log: f64,
    sum: f64,
}

impl Default for StreamingLogWeights {
    fn default() -> Self {
        Self::new()
    }
}

impl StreamingLogWeights {
    pub fn new() -> Self {
        Self { max_log: f64::NEG_INFINITY, sum: 0.0 }
    }

    /// Adds the log weight `l`. Returns `None` when its weight is zero (`l = −∞` or NaN),
    /// else `(rescale, w)`: multiply what was accumulated so far by `rescale` (1 unless
    /// `l` is a new maximum), then add this term with weight `w`.
    #[inline]
    pub fn push(&mut self, l: f64) -> Option<(f64, f64)> {
        if !(l > f64::NEG_INFINITY) {
            return None;
        }
        let mut rescale = 1.0;
        if l > self.max_log {
            rescale = (self.max_log - l).exp();
            self.sum *= rescale;
            self.max_log = l;
        }
        let w = (l - self.max_log).exp();
        self.sum += w;
        Some((rescale, w))
    }

    /// `1 / Σ wᵢ`, or `None` when no term had a weight.
    #[inline]
    pub fn inverse_total(&self) -> Option<f64> {
        (self.sum > 0.0).then(|| 1.0 / self.sum)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streaming_weighted_mean_equals_the_direct_one() {
        let logs = [-3.0, 700.0, 2.0, f64::NEG_INFINITY, 699.0];
        let ys = [1.0, 2.0, 3.0, 4.0, 5.0];
        let mut acc = StreamingLogWeights::new();
        let mut sum = 0.0;
        for (l, y) in logs.iter().zip(ys) {
            if let Some((rescale, w)) = acc.push(*l) {
                sum = sum * rescale + w * y;
            }
        }
        let lse = log_sum_exp(&logs);
        let direct: f64 = logs.iter().zip(ys).map(|(l, y)| (l - lse).exp() * y).sum();
        assert!((sum * acc.inverse_total().expect("weights") - direct).abs() < 1e-12);
        assert!(StreamingLogWeights::new().inverse_total().is_none());
    }

    #[test]
    fn matches_naive_sum_and_survives_large_values() {
        let v = [0.1, -2.0, 1.5];
        let naive: f64 = v.iter().map(|x: &f64| x.exp()).sum::<f64>().ln();
        assert!((log_sum_exp(&v) - naive).abs() < 1e-12);
        let big = [1000.0, 1000.0];
        assert!((log_sum_exp(&big) - (1000.0 + 2f64.ln())).abs() < 1e-12);
        assert_eq!(log_sum_exp(&[]), f64::NEG_INFINITY);
    }
}
