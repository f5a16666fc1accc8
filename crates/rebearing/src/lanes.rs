//! Arithmetic on [`LANES`] `f64` values at once, the vocabulary of the vectorised
//! right-hand side ([`crate::BearingModel::rhs_f64`]): every operation of [`Lanes`] is a
//! loop over its lanes that compilers turn into one SIMD instruction (AVX2 under
//! [`pulp::Arch::dispatch`]), branches are [`Lanes::select_greater`], and [`Lanes::exp`] is a
//! polynomial instead of a call into libm.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// Values evaluated together (four `f64` fill an AVX2 register).
pub const LANES: usize = 4;

/// [`LANES`] values, one per lane; arithmetic acts lane by lane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Lanes(pub [f64; LANES]);

/// `[f(0), f(1), f(2), f(3)]`, written out: `std::array::from_fn` builds its array through
/// memory, which the optimiser does not always turn back into registers, and then every
/// lane operation becomes stores and loads.
#[inline(always)]
fn lanewise(f: impl Fn(usize) -> f64) -> Lanes {
    Lanes(std::array::from_fn(f))
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, rhs: Lanes) -> Lanes {
                lanewise(|l| self.0[l] $op rhs.0[l])
            }
        }
        impl $trait<f64> for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, rhs: f64) -> Lanes {
                lanewise(|l| self.0[l] $op rhs)
            }
        }
        impl $trait<Lanes> for f64 {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, rhs: Lanes) -> Lanes {
                lanewise(|l| self $op rhs.0[l])
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl Neg for Lanes {
    type Output = Lanes;
    #[inline(always)]
    fn neg(self) -> Lanes {
        self.map(|v| -v)
    }
}

impl Lanes {
    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(v: f64) -> Self {
        Self([v; LANES])
    }

    /// `f` applied lane by lane (vectorises when `f` is plain arithmetic).
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        lanewise(|l| f(self.0[l]))
    }

    /// `self · a + b`, fused where `FMA` (one instruction when the instruction set has it;
    /// without, `mul_add` would be a call into libm's exact software fma, so the plain
    /// product and sum are used).
    #[inline(always)]
    pub fn fused<const FMA: bool>(self, a: Lanes, b: Lanes) -> Self {
        if FMA {
            lanewise(|l| self.0[l].mul_add(a.0[l], b.0[l]))
        } else {
            self * a + b
        }
    }

    /// The larger of each lane and `v` (`f64::max`: a NaN lane gives `v`).
    #[inline(always)]
    pub fn max_splat(self, v: f64) -> Self {
        self.map(|x| x.max(v))
    }

    /// Square roots.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }

    /// Absolute values.
    #[inline(always)]
    pub fn abs(self) -> Self {
        self.map(f64::abs)
    }

    /// ±1 with the sign of each lane (of its sign bit, so −0 gives −1), as `f64::signum`
    /// except that a NaN gives ±1.
    #[inline(always)]
    pub fn sign(self) -> Self {
        self.map(|v| 1f64.copysign(v))
    }

    /// Per lane: `if_true` where `self > other`, else `if_false`.
    #[inline(always)]
    pub fn select_greater(self, other: Self, if_true: Self, if_false: Self) -> Self {
        lanewise(|l| {
            if self.0[l] > other.0[l] {
                if_true.0[l]
            } else {
                if_false.0[l]
            }
        })
    }

    /// The sum of the lanes.
    #[inline(always)]
    pub fn sum(self) -> f64 {
        self.0.iter().sum()
    }

    /// eˣ in every lane, by Cody–Waite range reduction x = k ln 2 + r (|r| ≤ ln 2 / 2), the
    /// degree-13 Taylor polynomial of eʳ (truncation below 2·10⁻¹⁶ of the result) and 2ᵏ
    /// from the exponent bits: no table and no branch, so it vectorises. Arguments below
    /// −708 give 0 (libm gives subnormals there), above 709 they are clamped, NaN stays NaN.
    /// Within 10⁻¹⁵ of libm's (the unit test). Without fused multiply–adds; see
    /// [`Lanes::exp_with`].
    #[inline(always)]
    pub fn exp(self) -> Self {
        self.exp_with::<false>()
    }

    /// [`Lanes::exp`], with fused multiply–adds where `FMA` (as [`Lanes::fused`]).
    #[inline(always)]
    pub fn exp_with<const FMA: bool>(self) -> Self {
        // 1.5·2⁵²: adding it rounds to an integer, which then sits in the low mantissa bits.
        const SHIFTER: f64 = 6755399441055744.0;
        const LN2_HI: f64 = 0.693_147_180_369_123_8;
        const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
        // (not `min`, which would turn a NaN into 709)
        let x = self.select_greater(Lanes::splat(709.0), Lanes::splat(709.0), self);
        let splat = Lanes::splat;
        let shifted = x.fused::<FMA>(splat(std::f64::consts::LOG2_E), splat(SHIFTER));
        let k = shifted - SHIFTER;
        let r = k.fused::<FMA>(splat(-LN2_LO), k.fused::<FMA>(splat(-LN2_HI), x));
        // The Taylor polynomial Σ rʲ/j! (j ≤ 13) by Estrin's scheme: pairs c₂ᵢ + c₂ᵢ₊₁ r, then
        // pairs of those in r², and so on, a dependency chain of four fused multiply-adds
        // instead of Horner's thirteen.
        let c = &INVERSE_FACTORIALS;
        let r2 = r * r;
        let r4 = r2 * r2;
        let r8 = r4 * r4;
        let pair = |j: usize| r.fused::<FMA>(splat(c[j + 1]), splat(c[j]));
        let quad = |j: usize| r2.fused::<FMA>(pair(j + 2), pair(j));
        let low = r4.fused::<FMA>(quad(4), quad(0));
        let high = r4.fused::<FMA>(pair(12), quad(8));
        let p = r8.fused::<FMA>(high, low);
        let scale = shifted.map(|v| {
            let k_bits = v.to_bits().wrapping_sub(SHIFTER.to_bits());
            f64::from_bits(k_bits.wrapping_add(1023) << 52)
        });
        Lanes::splat(-708.0).select_greater(x, Lanes::splat(0.0), p * scale)
    }
}

/// 1/j! for j = 0 … 13.
const INVERSE_FACTORIALS: [f64; 14] = {
    let mut c = [1.0; 14];
    let mut j = 1;
    while j < 14 {
        c[j] = c[j - 1] / j as f64;
        j += 1;
    }
    c
};

#[cfg(test)]
mod tests {
    use super::*;

    /// The lane exponential against libm's over the range the traction curve uses and beyond.
    #[test]
    fn exp_matches_libm() {
        let mut worst: f64 = 0.0;
        let mut x = -700.0;
        while x < 700.0 {
            let v = Lanes(std::array::from_fn(|l| x + 0.987 * l as f64 / LANES as f64));
            for e in [v.exp(), v.exp_with::<true>()] {
                for l in 0..LANES {
                    let reference = v.0[l].exp();
                    worst = worst.max(((e.0[l] - reference) / reference).abs());
                }
            }
            x += 0.731;
        }
        assert!(worst < 1e-15, "largest relative error {worst:e}");
        let special = [0.0, -800.0, -1e300, f64::NEG_INFINITY];
        let e = Lanes(std::array::from_fn(|l| special[l % 4])).exp();
        for l in 0..LANES {
            assert_eq!(e.0[l], [1.0, 0.0, 0.0, 0.0][l % 4]);
        }
        assert!(Lanes::splat(f64::NAN).exp().0[0].is_nan());
        let clamped = Lanes::splat(1e6).exp().0[0];
        assert!((clamped / 709f64.exp() - 1.0).abs() < 1e-15);
    }
}
