//! A seeded source of Gaussian noise: xoshiro256++ seeded by SplitMix64, and
//! normal deviates by the Box-Muller transform.
//!
//! Written here rather than taken from a crate so that the sequence a seed
//! gives is fixed by this file, not by a dependency's version: a study that
//! names a seed gets the same flights in every later release. Its state is
//! plain data, saved with the FMU state, so that a rollback replays the noise.
//!
//! Each sensor draws from a stream of its own: the seed's generator jumped
//! ahead by 2^128 draws once per stream (the xoshiro authors' `jump`), so the
//! streams never overlap and the IMU's (stream 0, no jump) is the one the
//! seed always gave.

use serde::{Deserialize, Serialize};

use crate::math;

/// Whether every one of `values` is +-0 (a sensor's noise parameters, all
/// zero for an ideal sensor): their bits, sign bits shifted out, all zero,
/// one test instead of a branch each, on the simulator's every step.
pub fn all_zero<const N: usize>(values: [f64; N]) -> bool {
    values.iter().fold(0, |bits, v| bits | v.to_bits()) << 1 == 0
}

/// The generator's whole state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct GaussianNoise {
    s: [u64; 4],
}

impl GaussianNoise {
    /// A generator for `seed`; different seeds give independent streams
    /// (SplitMix64 spreads the seed over the 256-bit state, as the
    /// xoshiro authors recommend).
    pub fn new(seed: u64) -> Self {
        let mut x = seed;
        let mut next = || {
            x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        Self {
            s: [next(), next(), next(), next()],
        }
    }

    /// Stream `stream` of `seed`: the generator of [`Self::new`] advanced by
    /// `stream` times 2^128 draws, non-overlapping subsequences of one
    /// period-2^256 sequence (stream 0 is `new(seed)` itself).
    pub fn stream(seed: u64, stream: u32) -> Self {
        let mut g = Self::new(seed);
        for _ in 0..stream {
            g.jump();
        }
        g
    }

    /// Advances the state by 2^128 draws: the reference implementation's
    /// `jump` (xoshiro256plusplus.c), which multiplies the state by the
    /// polynomial x^(2^128) modulo the generator's characteristic polynomial,
    /// whose coefficients are these four words.
    fn jump(&mut self) {
        const JUMP: [u64; 4] = [
            0x180e_c6d3_3cfd_0aba,
            0xd5a6_1266_f0c9_392c,
            0xa958_2618_e03f_c9aa,
            0x39ab_dc45_29b1_661c,
        ];
        let mut jumped = [0u64; 4];
        for word in JUMP {
            for bit in 0..64 {
                if word & (1 << bit) != 0 {
                    for (j, s) in jumped.iter_mut().zip(self.s) {
                        *j ^= s;
                    }
                }
                self.next_u64();
            }
        }
        self.s = jumped;
    }

    /// The next 64 random bits (xoshiro256++).
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in (0, 1]: 53 random bits, never 0 (Box-Muller takes its log).
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Two independent standard normal deviates (Box-Muller).
    pub fn normal_pair(&mut self) -> (f64, f64) {
        let radius = (-2.0 * math::ln(self.uniform())).sqrt();
        let (sin, cos) = math::sin_cos(std::f64::consts::TAU * self.uniform());
        (radius * cos, radius * sin)
    }

    /// Three independent standard normal deviates.
    pub fn normal3(&mut self) -> [f64; 3] {
        let (a, b) = self.normal_pair();
        let (c, _) = self.normal_pair();
        [a, b, c]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xoshiro256pp_matches_its_reference_output() {
        // The reference implementation (xoshiro256plusplus.c) from the state
        // s = {1, 2, 3, 4} gives 41943041, 58720359, 3588806011781223, ...
        let mut g = GaussianNoise { s: [1, 2, 3, 4] };
        let first: Vec<u64> = (0..3).map(|_| g.next_u64()).collect();
        assert_eq!(first, [41943041, 58720359, 3588806011781223]);
    }

    #[test]
    fn jump_matches_the_reference_implementation() {
        // rand_xoshiro 0.6 (a port of the reference C code) from the state
        // s = {1, 2, 3, 4}: one jump, then three draws; two jumps, one draw.
        let mut g = GaussianNoise { s: [1, 2, 3, 4] };
        g.jump();
        let first: Vec<u64> = (0..3).map(|_| g.next_u64()).collect();
        assert_eq!(
            first,
            [17043750140134683703, 2364973248208838314, 13951431646535487319]
        );
        g = GaussianNoise { s: [1, 2, 3, 4] };
        g.jump();
        g.jump();
        assert_eq!(g.next_u64(), 9826989201832135316);
    }

    #[test]
    fn stream_zero_is_the_seed_itself() {
        assert_eq!(GaussianNoise::stream(42, 0), GaussianNoise::new(42));
        assert_ne!(GaussianNoise::stream(42, 1), GaussianNoise::new(42));
    }

    #[test]
    fn normal_deviates_have_unit_variance_and_zero_mean() {
        let mut g = GaussianNoise::new(7);
        let n = 200_000;
        let xs: Vec<f64> = (0..n / 2)
            .flat_map(|_| {
                let (a, b) = g.normal_pair();
                [a, b]
            })
            .collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        // Standard errors: 1/sqrt(n) = 0.0022 for the mean, sqrt(2/n) = 0.0032
        // for the variance; 5 of them.
        assert!(mean.abs() < 0.011, "mean {mean}");
        assert!((var - 1.0).abs() < 0.016, "variance {var}");
    }
}
