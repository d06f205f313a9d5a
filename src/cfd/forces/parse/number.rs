//! The fast number parser of data rows: Clinger's fast path, exact for the decimals OpenFOAM
//! writes (up to 19 significant digits, exponents within ±22), with a full parser behind it.

use super::row::{C_SEP, CLASS};

/// Exact powers of ten 10^0 … 10^22 (all representable in binary64).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Clinger's fast path: a decimal m·10^e with m ≤ 2^53 and |e| ≤ 22 is correctly rounded by
/// one multiplication or division of exact binary64 values. Parses `[+-]d*[.d*][(e|E)[+-]d+]`
/// from `b[*pos..]`, advancing `pos`; `None` (pos unspecified) when the text is outside the
/// fast path, for the caller to fall back on a full parser.
#[inline]
pub(super) fn parse_fast(b: &[u8], pos: &mut usize) -> Option<f64> {
    let n = b.len();
    let mut p = *pos;
    let neg = sign(b, &mut p);
    let mut mant: u64 = 0;
    let mut nd = 0usize;
    while p < n && b[p].is_ascii_digit() {
        mant = mant.wrapping_mul(10).wrapping_add(u64::from(b[p] - b'0'));
        nd += 1;
        p += 1;
    }
    let mut frac = 0i64;
    if p < n && b[p] == b'.' {
        p += 1;
        while p < n && b[p].is_ascii_digit() {
            mant = mant.wrapping_mul(10).wrapping_add(u64::from(b[p] - b'0'));
            nd += 1;
            frac += 1;
            p += 1;
        }
    }
    if nd == 0 || nd > 19 {
        return None;
    }
    let e10 = if p < n && (b[p] | 0x20) == b'e' {
        p += 1;
        exponent(b, &mut p)?
    } else {
        0
    };
    if p < n && CLASS[b[p] as usize] != C_SEP {
        return None; // token continues: not a plain number
    }
    let v = scale(mant, e10 - frac)?;
    *pos = p;
    Some(if neg { -v } else { v })
}

/// An optional sign at `b[*p]`, stepped over: whether it is `-`.
#[inline(always)]
fn sign(b: &[u8], p: &mut usize) -> bool {
    match b.get(*p) {
        Some(b'-') => {
            *p += 1;
            true
        }
        Some(b'+') => {
            *p += 1;
            false
        }
        _ => false,
    }
}

/// The exponent after `e`: a sign and 1 to 5 digits (`None` without digits).
#[inline(always)]
fn exponent(b: &[u8], p: &mut usize) -> Option<i64> {
    let neg = sign(b, p);
    let st = *p;
    let mut e10 = 0i64;
    while *p < b.len() && b[*p].is_ascii_digit() && *p - st < 5 {
        e10 = e10 * 10 + i64::from(b[*p] - b'0');
        *p += 1;
    }
    if *p == st {
        return None;
    }
    Some(if neg { -e10 } else { e10 })
}

/// m·10^e in one correctly rounded operation, when m ≤ 2^53 and |e| ≤ 22 (else `None`).
#[inline(always)]
fn scale(mant: u64, e: i64) -> Option<f64> {
    if mant > (1u64 << 53) {
        return None;
    }
    let m = mant as f64;
    if mant == 0 {
        Some(0.0)
    } else if (0..=22).contains(&e) {
        Some(m * POW10[e as usize])
    } else if (-22..0).contains(&e) {
        Some(m / POW10[(-e) as usize])
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_path_is_correctly_rounded() {
        // Against the standard library's correctly rounded parser, on OpenFOAM-style and
        // arbitrary decimal texts (xorshift-generated).
        let mut seed: u64 = 0x1234_5678_9abc_def1;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        let mut checked = 0;
        for k in 0..200_000 {
            let r = next();
            let digits = 1 + (r % 17) as usize;
            let mant: String = (0..digits)
                .map(|j| char::from(b'0' + ((r >> (j * 3)) % 10) as u8))
                .collect();
            let exp = (next() % 60) as i32 - 30;
            let sign = if k % 2 == 0 { "-" } else { "" };
            let text = match k % 3 {
                0 => format!("{sign}{}.{}e{:+03}", &mant[..1], &mant[1..], exp),
                1 => format!("{sign}{mant}"),
                _ => format!("{sign}0.{mant}E{exp}"),
            };
            let mut pos = 0;
            if let Some(v) = parse_fast(text.as_bytes(), &mut pos) {
                let want: f64 = text.parse().unwrap();
                assert_eq!(v.to_bits(), want.to_bits(), "{text}");
                assert_eq!(pos, text.len());
                checked += 1;
            }
        }
        assert!(checked > 100_000, "fast path taken only {checked} times");
        for bad in ["", "-", ".", "e5", "1e", "1e+", "nan", "1.5x", "inf"] {
            let mut pos = 0;
            assert!(parse_fast(bad.as_bytes(), &mut pos).is_none(), "{bad}");
        }
    }
}
