//! Monte Carlo samples of a study's uncertain parameters: a seeded generator (SplitMix64,
//! Steele, Lea & Flood 2014) so that a seed gives the same samples on every machine, and the
//! distributions a study file names.

/// A distribution of one uncertain parameter, in the model file's units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Distribution {
    /// uniform on [low, high]
    Uniform {
        /// lower end
        low: f64,
        /// upper end
        high: f64,
    },
    /// uniform in the logarithm on [low, high] (low > 0)
    LogUniform {
        /// lower end
        low: f64,
        /// upper end
        high: f64,
    },
    /// normal of mean and standard deviation
    Normal {
        /// mean
        mean: f64,
        /// standard deviation
        std: f64,
    },
    /// log-normal of median and σ of the logarithm
    LogNormal {
        /// median
        median: f64,
        /// standard deviation of ln x
        sigma: f64,
    },
}

/// The SplitMix64 generator.
#[derive(Clone, Debug)]
pub struct Generator(u64);

impl Generator {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Generator {
        Generator(seed)
    }

    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform on (0, 1): 53 random bits, never 0.
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal, by Box–Muller.
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }

    /// One sample of `d`.
    pub fn sample(&mut self, d: &Distribution) -> f64 {
        match *d {
            Distribution::Uniform { low, high } => low + (high - low) * self.uniform(),
            Distribution::LogUniform { low, high } => (low.ln() + (high.ln() - low.ln()) * self.uniform()).exp(),
            Distribution::Normal { mean, std } => mean + std * self.normal(),
            Distribution::LogNormal { median, sigma } => median * (sigma * self.normal()).exp(),
        }
    }
}

/// Spearman's rank correlation of `x` and `y` (ties ranked in order; `None` with fewer than
/// three pairs or a constant one).
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    let rank = |v: &[f64]| {
        let mut idx: Vec<usize> = (0..v.len()).collect();
        idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        let mut r = vec![0.0; v.len()];
        for (k, &i) in idx.iter().enumerate() {
            r[i] = k as f64;
        }
        r
    };
    if x.len() < 3 || x.len() != y.len() {
        return None;
    }
    let (a, b) = (rank(x), rank(y));
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(&b).map(|(p, q)| (p - ma) * (q - mb)).sum();
    let (va, vb): (f64, f64) = (a.iter().map(|p| (p - ma).powi(2)).sum(), b.iter().map(|q| (q - mb).powi(2)).sum());
    let (sa, sb) = (x.iter().any(|v| *v != x[0]), y.iter().any(|v| *v != y[0]));
    (sa && sb).then(|| cov / (va * vb).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The generator's moments: uniform mean ½ and variance 1/12, normal mean 0 and variance 1
    /// (to 4 standard errors at 200 000 samples); a log-uniform sample stays in its range with
    /// its median at √(low·high); a seed repeats.
    #[test]
    fn samples_have_their_distributions_moments() {
        let n = 200_000;
        let mut g = Generator::new(7);
        let u: Vec<f64> = (0..n).map(|_| g.uniform()).collect();
        let mean = u.iter().sum::<f64>() / n as f64;
        let var = u.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() < 4.0 * (1.0 / 12.0f64 / n as f64).sqrt() && (var - 1.0 / 12.0).abs() < 1e-3);
        let z: Vec<f64> = (0..n).map(|_| g.normal()).collect();
        let mean = z.iter().sum::<f64>() / n as f64;
        let var = z.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 4.0 / (n as f64).sqrt() && (var - 1.0).abs() < 0.01, "{mean} {var}");
        let d = Distribution::LogUniform { low: 1e2, high: 1e6 };
        let mut s: Vec<f64> = (0..10_001).map(|_| g.sample(&d)).collect();
        s.sort_by(f64::total_cmp);
        assert!(s[0] >= 1e2 && s[10_000] <= 1e6 && (s[5000] / 1e4).ln().abs() < 0.1);
        let (mut a, mut b) = (Generator::new(3), Generator::new(3));
        assert!((0..10).all(|_| a.uniform() == b.uniform()));
    }

    #[test]
    fn spearman_of_monotone_data_is_one() {
        let x = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(spearman(&x, &[10.0, 20.0, 25.0, 100.0]), Some(1.0));
        assert_eq!(spearman(&x, &[4.0, 3.0, 2.0, 1.0]), Some(-1.0));
        assert_eq!(spearman(&x, &[1.0, 1.0, 1.0, 1.0]), None);
    }
}
