//! A small deterministic pseudo-random generator for simulation noise and Monte-Carlo runs.
//!
//! [`SplitMix64`] (Steele, Lea and Flood) expands a 64-bit seed into the 256-bit state of
//! [`Rng`], which is xoshiro256** (Blackman and Vigna, 2018): period 2^256 - 1, passes BigCrush,
//! a few ns per draw. Uniform floats take the top 53 bits; standard normals use Marsaglia's polar
//! method (two normals per accepted pair, the second one cached). Same seed, same stream, on every
//! platform: only integer arithmetic and IEEE-754 `ln`/`sqrt` are involved.
//!
//! Independent streams: seed each run with its own `u64` (SplitMix64 decorrelates neighbouring
//! seeds), or take one seed and call [`Rng::jump`] between runs (2^128 draws apart).

/// SplitMix64: a 64-bit-state generator, used to seed [`Rng`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator starting at `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// The next 64-bit output.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

/// xoshiro256** with uniform and standard-normal draws. `Clone` copies the stream position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rng {
    s: [u64; 4],
    spare: Option<f64>,
}

impl Rng {
    /// A generator whose state is four SplitMix64 outputs from `seed` (never all zero).
    pub fn new(seed: u64) -> Self {
        let mut sm = SplitMix64::new(seed);
        let s = [sm.next_u64(), sm.next_u64(), sm.next_u64(), sm.next_u64()];
        Self::from_state(s)
    }

    /// A generator with the raw state `s`; an all-zero state (a fixed point) is replaced by the
    /// state of seed 0.
    pub fn from_state(s: [u64; 4]) -> Self {
        if s == [0; 4] {
            return Self::new(0);
        }
        Self { s, spare: None }
    }

    /// The next 64-bit output.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform on [0, 1), a multiple of 2^-53.
    #[inline]
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform on [lo, hi).
    #[inline]
    pub fn uniform_range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A standard normal draw (mean 0, variance 1), Marsaglia's polar method.
    #[inline]
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        loop {
            let u = 2.0 * self.uniform() - 1.0;
            let v = 2.0 * self.uniform() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * s.ln() / s).sqrt();
                self.spare = Some(v * f);
                return u * f;
            }
        }
    }

    /// A normal draw with mean `mean` and standard deviation `std`.
    #[inline]
    pub fn normal_with(&mut self, mean: f64, std: f64) -> f64 {
        mean + std * self.normal()
    }

    /// Advances the stream by 2^128 draws (and drops a cached normal): 2^128 non-overlapping
    /// sub-streams for parallel runs. The polynomial is the published one of xoshiro256.
    pub fn jump(&mut self) {
        const JUMP: [u64; 4] = [
            0x180e_c6d3_3cfd_0aba,
            0xd5a6_1266_f0c9_392c,
            0xa958_2618_e03f_c9aa,
            0x39ab_dc45_29b1_661c,
        ];
        let mut acc = [0u64; 4];
        for word in JUMP {
            for b in 0..64 {
                if word & (1u64 << b) != 0 {
                    for (a, s) in acc.iter_mut().zip(self.s.iter()) {
                        *a ^= *s;
                    }
                }
                self.next_u64();
            }
        }
        self.s = acc;
        self.spare = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Published outputs of splitmix64.c for the seed 1234567.
    #[test]
    fn splitmix_reference_vector() {
        let mut sm = SplitMix64::new(1_234_567);
        let expected = [
            6_457_827_717_110_365_317u64,
            3_203_168_211_198_807_973,
            9_817_491_932_198_370_423,
            4_593_380_528_125_082_431,
            16_408_922_859_458_223_821,
        ];
        for e in expected {
            assert_eq!(sm.next_u64(), e);
        }
        assert_eq!(SplitMix64::new(0).next_u64(), 0xe220_a839_7b1d_cdaf);
    }

    /// Published outputs of xoshiro256starstar.c from the state (1, 2, 3, 4).
    #[test]
    fn xoshiro_reference_vector() {
        let mut r = Rng::from_state([1, 2, 3, 4]);
        let expected = [
            11_520u64,
            0,
            1_509_978_240,
            1_215_971_899_390_074_240,
            1_216_172_134_540_287_360,
            607_988_272_756_665_600,
            16_172_922_978_634_559_625,
            8_476_171_486_693_032_832,
            10_595_114_339_597_558_777,
            2_904_607_092_377_533_576,
        ];
        for e in expected {
            assert_eq!(r.next_u64(), e);
        }
    }

    /// Sample moments against the exact ones, with 5-sigma tolerances from the sample size.
    #[test]
    fn uniform_and_normal_moments() {
        let n = 200_000;
        let nf = n as f64;
        let mut r = Rng::new(42);
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let u = r.uniform();
            assert!((0.0..1.0).contains(&u));
            s1 += u;
            s2 += u * u;
        }
        let mean = s1 / nf;
        let var = s2 / nf - mean * mean;
        // Uniform: mean 1/2, sd 1/sqrt(12); the sample variance has sd sqrt(1/180)/sqrt(n).
        assert!((mean - 0.5).abs() < 5.0 * (1.0f64 / 12.0).sqrt() / nf.sqrt());
        assert!((var - 1.0 / 12.0).abs() < 5.0 * (1.0f64 / 180.0).sqrt() / nf.sqrt());
        let (mut m1, mut m2, mut m4, mut inside) = (0.0, 0.0, 0.0, 0usize);
        for _ in 0..n {
            let z = r.normal();
            m1 += z;
            m2 += z * z;
            m4 += z.powi(4);
            inside += usize::from(z.abs() < 1.0);
        }
        let (m1, m2, m4) = (m1 / nf, m2 / nf, m4 / nf);
        // N(0,1): E z = 0 (sd 1/sqrt n), E z^2 = 1 (sd sqrt 2/sqrt n), E z^4 = 3 (sd sqrt 96/sqrt n),
        // P(|z| < 1) = 0.682689.
        assert!(m1.abs() < 5.0 / nf.sqrt(), "{m1}");
        assert!((m2 - 1.0).abs() < 5.0 * 2f64.sqrt() / nf.sqrt(), "{m2}");
        assert!((m4 - 3.0).abs() < 5.0 * 96f64.sqrt() / nf.sqrt(), "{m4}");
        let p = 0.682_689_492;
        let frac = inside as f64 / nf;
        assert!(
            (frac - p).abs() < 5.0 * (p * (1.0 - p) / nf).sqrt(),
            "{frac}"
        );
    }

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: Vec<u64> = {
            let mut r = Rng::new(7);
            (0..8).map(|_| r.next_u64()).collect()
        };
        let mut r = Rng::new(7);
        assert!(a.iter().all(|&x| x == r.next_u64()));
        let mut other = Rng::new(8);
        assert!(a.iter().all(|&x| x != other.next_u64()));
        let mut j = Rng::new(7);
        j.jump();
        let mut j2 = Rng::new(7);
        j2.jump();
        assert_eq!(j, j2);
        assert!(a.iter().all(|&x| x != j.next_u64()));
        assert_eq!(Rng::from_state([0; 4]), Rng::new(0));
        let mut r = Rng::new(1);
        let x = r.normal_with(3.0, 0.0);
        assert_eq!(x, 3.0);
        assert!((2.0..5.0).contains(&r.uniform_range(2.0, 5.0)));
    }
}
