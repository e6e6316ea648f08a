//! Building blocks shared by every sampler: fixed-point conversions and the
//! bit tricks the thesis relies on.
//!
//! Naming: a fixed-point value `x: u32` stands for `x / 2^32` in `[0, 1)`;
//! a `u64` one for `x / 2^64`.

/// `x / 2^32` as `f32`, truncated (never rounded up), so always `< 1.0`.
///
/// f32 holds 24 significant bits; the low 8 bits of `x` are dropped rather
/// than rounded, which is what keeps `u32::MAX` below one.
#[inline]
#[must_use]
pub const fn to_f32(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / 16_777_216.0)
}

/// `x / 2^32` as `f64`; exact, so always `< 1.0`.
#[inline]
#[must_use]
pub const fn to_f64(x: u32) -> f64 {
    x as f64 * (1.0 / 4_294_967_296.0)
}

/// `x / 2^64` as `f64`, truncated to 53 bits, so always `< 1.0`.
#[inline]
#[must_use]
pub const fn to_f64_from_u64(x: u64) -> f64 {
    (x >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
}

/// Base-2 radical inverse φ(i) of thesis Eq. 4.4 in 32-bit fixed point.
///
/// Mirroring the binary digits of `i` around the binary point is exactly a
/// bit reversal of the 32-bit word.
#[inline]
#[must_use]
pub const fn van_der_corput(i: u32) -> u32 {
    i.reverse_bits()
}

/// The `i`-th letter of the Thue–Morse word: the parity of `i`'s one bits.
#[inline]
#[must_use]
pub const fn thue_morse(i: u32) -> u32 {
    i.count_ones() & 1
}

/// The Thue–Morse word T as a 32-bit pattern: bit j (LSB first) is T(j).
const TM_BLOCK: u32 = {
    let mut w = 0u32;
    let mut j = 0;
    while j < 32 {
        w |= thue_morse(j) << j;
        j += 1;
    }
    w
};

/// Block q of 32 letters of T, LSB first.
const fn tm_block(q: u32) -> u32 {
    if thue_morse(q) == 1 {
        !TM_BLOCK
    } else {
        TM_BLOCK
    }
}

/// The `n` letters of the Thue–Morse word ending at position `x`,
/// T(x − n + 1) … T(x), read as a binary number with T(x − n + 1) the most
/// significant bit — the string-based ID of column `x` (thesis §5.3, e.g.
/// `0b01101` = A of Table 5.1 at x = 4, n = 5). Positions wrap modulo 2³²,
/// which keeps every window a factor of T. `n` is clamped to 1..=32.
///
/// O(1): the 32-letter block q of T is the block at 0 complemented when
/// T(q) = 1, so a window depends only on x mod 32 and the parities of the
/// two blocks it spans.
///
/// ```
/// use bluegrid::parts::thue_morse_window;
/// assert_eq!(thue_morse_window(4, 5), 0b01101);
/// assert_eq!(thue_morse_window(5, 5), 0b11010);
/// ```
#[inline]
#[must_use]
pub const fn thue_morse_window(x: u32, n: u32) -> u32 {
    let n = if n == 0 {
        1
    } else if n > 32 {
        32
    } else {
        n
    };
    let (q, r) = (x >> 5, x & 31);
    // Blocks q − 1 and q side by side, LSB first: bit 32 + r is T(x).
    let pair = (tm_block(q.wrapping_sub(1) & (u32::MAX >> 5)) as u64) | ((tm_block(q) as u64) << 32);
    let bits = (pair >> (32 + r + 1 - n)) as u32;
    // LSB-first window to MSB-first string.
    bits.reverse_bits() >> (32 - n)
}

/// SplitMix64 (Steele, Lea & Flood 2014): a bijective 64-bit mix, how every
/// sampler turns a `u64` seed into origins, shifts and scrambles.
///
/// ```
/// use bluegrid::parts::splitmix64;
/// assert_ne!(splitmix64(1), splitmix64(2));
/// assert_eq!(splitmix64(0), 0xe220_a839_7b1d_cdaf);
/// ```
#[inline]
#[must_use]
pub const fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Word `k` of a GPU form's fixed-size table, 0 past its end. Every index
/// the GPU forms compute is in range by construction; the test makes that
/// visible to the compiler, so there is no panic path.
#[inline]
pub(crate) const fn gpu_word<const W: usize>(words: &[u32; W], k: u32) -> u32 {
    if (k as usize) < W {
        words[k as usize]
    } else {
        0
    }
}

/// The direction numbers of Sobol's second dimension (the Pascal matrix
/// mod 2), as byte tables: entry `k·256 + b` is the XOR of the columns of
/// the set bits of byte b at bits 8k…8k+7 of the index.
const PASCAL: [u32; 1024] = {
    let mut v = [0u32; 32];
    v[0] = 1 << 31;
    let mut j = 1;
    while j < 32 {
        v[j] = v[j - 1] ^ (v[j - 1] >> 1);
        j += 1;
    }
    let mut t = [0u32; 1024];
    let mut k = 0;
    while k < 4 {
        let mut b = 0;
        while b < 256 {
            let mut acc = 0;
            let mut bit = 0;
            while bit < 8 {
                if b & (1 << bit) != 0 {
                    acc ^= v[8 * k + bit];
                }
                bit += 1;
            }
            t[k * 256 + b] = acc;
            b += 1;
        }
        k += 1;
    }
    t
};

/// Sobol's second dimension of index `i` (32-bit fixed point): the Pascal
/// matrix mod 2 times i's bits, by four byte lookups. With
/// [`van_der_corput`] the first dimension, every aligned block of 2^m
/// indices is a (0, m, 2)-net in base 2.
#[inline]
#[must_use]
pub const fn sobol_pascal(i: u32) -> u32 {
    PASCAL[(i & 255) as usize]
        ^ PASCAL[256 + ((i >> 8) & 255) as usize]
        ^ PASCAL[512 + ((i >> 16) & 255) as usize]
        ^ PASCAL[768 + (i >> 24) as usize]
}

/// The generator matrices of Sobol' dimensions 2 to 5, 32 columns each
/// (column k for index bit k), from Joe & Kuo's direction numbers (the
/// lines of their dimensions 3 to 6: s = 2, 3, 3, 4; a = 1, 1, 2, 1; m =
/// 1 3, 1 3 1, 1 1 1, 1 1 3 3), by their recurrence.
const SOBOL_2_5: [[u32; 32]; 4] = {
    const S: [usize; 4] = [2, 3, 3, 4];
    const A: [u32; 4] = [1, 1, 2, 1];
    const M: [[u32; 4]; 4] = [[1, 3, 0, 0], [1, 3, 1, 0], [1, 1, 1, 0], [1, 1, 3, 3]];
    let mut out = [[0u32; 32]; 4];
    let mut d = 0;
    while d < 4 {
        let s = S[d];
        let mut i = 0;
        while i < 32 {
            out[d][i] = if i < s {
                M[d][i] << (31 - i)
            } else {
                let mut v = out[d][i - s] ^ (out[d][i - s] >> s);
                let mut k = 1;
                while k < s {
                    if (A[d] >> (s - 1 - k)) & 1 == 1 {
                        v ^= out[d][i - k];
                    }
                    k += 1;
                }
                v
            };
            i += 1;
        }
        d += 1;
    }
    out
};

/// Sobol' dimension `d` (2..=5; others read as 2 + d mod 4) of index `i`,
/// 32-bit fixed point: the XOR of its matrix's columns at i's set bits.
/// With [`van_der_corput`] and [`sobol_pascal`], every aligned block of
/// 2^m indices is stratified in all six dimensions jointly, as Sobol's
/// (t, m, 6)-net.
#[inline]
#[must_use]
pub const fn sobol_dim(d: u32, i: u32) -> u32 {
    let m = &SOBOL_2_5[(d.wrapping_sub(2) & 3) as usize];
    let (mut v, mut i) = (0, i);
    while i != 0 {
        v ^= m[(i.trailing_zeros() & 31) as usize];
        i &= i - 1;
    }
    v
}

/// Column `k` (< 128) of [`sobol_dim`]'s matrices, dimension 2 + k/32
/// column k mod 32, for a GPU; 0 past the end.
#[must_use]
pub const fn sobol_dim_column(k: usize) -> u32 {
    if k < 128 {
        SOBOL_2_5[k / 32][k % 32]
    } else {
        0
    }
}

/// Word `k` (< 1,024) of [`sobol_pascal`]'s four byte tables, for a GPU
/// buffer; 0 past the end.
#[must_use]
pub const fn pascal_word(k: usize) -> u32 {
    if k < PASCAL.len() {
        PASCAL[k]
    } else {
        0
    }
}

/// A nested (Owen) scramble of 32-bit fixed point `v` by `seed`: each bit
/// is flipped by a hash of the bits above it, so it maps every elementary
/// interval onto one of the same shape and keeps a (0, m, 2)-net a net.
/// The hash-based form of Laine & Karras (2011), on the reversed value.
#[inline]
#[must_use]
pub const fn owen_scramble(v: u32, seed: u32) -> u32 {
    let mut x = v.reverse_bits();
    x ^= x.wrapping_mul(0x3d20_adea);
    x = x.wrapping_add(seed);
    x = x.wrapping_mul((seed >> 16) | 1);
    x ^= x.wrapping_mul(0x0552_6c56);
    x ^= x.wrapping_mul(0x53a2_2864);
    x.reverse_bits()
}

#[cfg(test)]
mod sobol_dim_tests {
    /// The first 16 columns of Sobol' dimensions 2..5, bit-reversed, as
    /// `sobol_burley`'s build generates them from Joe & Kuo's file: the
    /// recurrence here gives the same matrices. The control: dimension 1's
    /// (the Pascal matrix) differs.
    #[test]
    fn sobol_dims_2_to_5_are_joe_and_kuo_s() {
        let want: [[u32; 16]; 4] = [
            [1, 3, 6, 9, 23, 58, 113, 163, 278, 825, 1655, 2474, 5633, 14595, 30470, 43529],
            [1, 3, 4, 10, 31, 46, 69, 201, 283, 676, 1946, 2919, 4126, 12333, 16449, 41155],
            [1, 2, 4, 13, 31, 59, 94, 185, 346, 1012, 1669, 3343, 4443, 9206, 18049, 56578],
            [1, 2, 6, 12, 19, 36, 106, 223, 263, 526, 1557, 3112, 4985, 9467, 27501, 56785],
        ];
        for (d, cols) in want.iter().enumerate() {
            for (k, &c) in cols.iter().enumerate() {
                assert_eq!(super::sobol_dim(d as u32 + 2, 1 << k).reverse_bits(), c, "dimension {} column {k}", d + 2);
                assert_eq!(super::sobol_dim_column(32 * d + k), super::sobol_dim(d as u32 + 2, 1 << k));
            }
        }
        assert_eq!(super::sobol_dim(3, 5), super::sobol_dim(3, 1) ^ super::sobol_dim(3, 4));
        assert_ne!(super::sobol_pascal(1 << 3).reverse_bits(), want[0][3], "the control");
        assert_eq!(super::sobol_dim_column(128), 0);
    }
}
