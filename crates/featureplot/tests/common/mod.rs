//! Helpers shared by the integration tests.

/// `n` uniform pseudo-random numbers in [0, 1) from `seed` (a 64-bit LCG with Knuth's MMIX
/// constants, the top 53 bits): reproducible inputs without a random-number crate.
pub fn lcg(seed: u64, n: usize) -> Vec<f64> {
    let mut state = seed;
    (0..n)
        .map(|_| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 * 2f64.powi(-53)
        })
        .collect()
}
