//! A normal distribution to draw from (`rand` alone has none): Box–Muller,
//! `x = μ + σ √(−2 ln u₁) cos(2π u₂)` with `u₁` in [ε, 1) and `u₂` in [0, 1).

use rand::Rng;

/// N(mean, sd²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Normal {
    pub mean: f64,
    pub sd: f64,
}

impl Normal {
    pub fn new(mean: f64, sd: f64) -> Self {
        Normal { mean, sd }
    }

    /// One draw (two uniforms from `rng`).
    pub fn sample(&self, rng: &mut impl Rng) -> f64 {
        let u1: f64 = rng.random_range(f64::EPSILON..1.0);
        let u2: f64 = rng.random_range(0.0..1.0);
        self.mean + self.sd * (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn draws_have_the_mean_and_spread_asked_for() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let d = Normal::new(2.0, 0.5);
        let x: Vec<f64> = (0..20_000).map(|_| d.sample(&mut rng)).collect();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64).sqrt();
        assert!((mean - 2.0).abs() < 0.02 && (sd - 0.5).abs() < 0.02, "{mean} {sd}");
    }
}
