//! Numbers rounded to 15 significant digits: the last bits of a computed value
//! (14.999999999999998 for 15, from degrees to radians and back) are arithmetic noise, not
//! information, and the reader of a table should not see them.
//!
//! The rounding is decimal and exact, done once a number from its shortest digits (see
//! `Significant::of`): the text of a table's cell is built from those digits directly, with
//! no conversion back to binary and out again.

use std::io::Write;

/// The decimal digits of a finite nonzero number rounded to 15 significant digits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Significant {
    negative: bool,
    /// ASCII digits, the first nonzero, without trailing zeros: `len` of them.
    digits: [u8; 17],
    len: usize,
    /// The power of ten of the first digit.
    exponent: i32,
}

impl Significant {
    /// `None` for zero and for values that are not finite.
    ///
    /// The digits come from the shortest decimal that reads back as `x` (ryu's). For a
    /// normal number the 15-digit grid is more than four times coarser than the spacing of
    /// `f64`s, so the rounding of that decimal is the rounding of `x` itself, with one
    /// exception: a 16-digit decimal ending in 5, a tie that the exact value of `x` may break
    /// either way. That one, and numbers outside the normal range, are rounded by the
    /// standard library's exact `{:.14e}`.
    fn of(x: f64) -> Option<Self> {
        if x == 0.0 || !x.is_finite() {
            return None;
        }
        let normal = (f64::MIN_POSITIVE..1e308).contains(&x.abs());
        let mut buffer = ryu::Buffer::new();
        if let Some(mut s) = normal
            .then(|| Self::parse(buffer.format_finite(x).as_bytes()))
            .flatten()
        {
            if s.len <= 15 {
                return Some(s);
            }
            if !(s.len == 16 && s.digits[15] == b'5') {
                s.round_to_15();
                return Some(s);
            }
        }
        let mut text = [0u8; 32];
        let mut cursor = &mut text[..];
        // At most "-d." + 14 digits + "e-324": 23 bytes.
        write!(cursor, "{x:.14e}").ok()?;
        let n = 32 - cursor.len();
        Self::parse(&text[..n])
    }

    /// The digits of a decimal text: a sign, digits with a point or none, an exponent or
    /// none (`-0.00012`, `123.45`, `1.2e-7`, `1e16`); `None` past 17 significant digits.
    fn parse(text: &[u8]) -> Option<Self> {
        let negative = text.first() == Some(&b'-');
        let mut digits = [b'0'; 17];
        let mut len = 0;
        // Significant digits before the point, and zeros between the point and the first
        // significant digit.
        let (mut whole, mut zeros, mut point) = (0i32, 0i32, false);
        let mut rest = text[usize::from(negative)..].iter();
        for &b in rest.by_ref() {
            match b {
                b'0' if len == 0 => zeros += i32::from(point),
                b'0'..=b'9' => {
                    *digits.get_mut(len)? = b;
                    len += 1;
                    whole += i32::from(!point);
                }
                b'.' => point = true,
                b'e' | b'E' => break,
                _ => return None,
            }
        }
        let mut power = 0i32;
        let mut sign = 1;
        for &b in rest {
            match b {
                b'-' => sign = -1,
                b'+' => {}
                b'0'..=b'9' => power = power * 10 + i32::from(b - b'0'),
                _ => return None,
            }
        }
        if len == 0 {
            return None;
        }
        while len > 1 && digits[len - 1] == b'0' {
            len -= 1;
        }
        let first = if whole > 0 { whole - 1 } else { -(zeros + 1) };
        Some(Self {
            negative,
            digits,
            len,
            exponent: first + sign * power,
        })
    }

    /// Rounds 16 or 17 digits to 15, half up (the caller has excluded an exact tie).
    fn round_to_15(&mut self) {
        let up = self.digits[15] >= b'5';
        self.len = 15;
        if up {
            let mut i = 15;
            loop {
                if i == 0 {
                    // 999... carried over: one digit, a power of ten higher.
                    self.digits[0] = b'1';
                    self.len = 1;
                    self.exponent += 1;
                    break;
                }
                i -= 1;
                if self.digits[i] == b'9' {
                    self.digits[i] = b'0';
                } else {
                    self.digits[i] += 1;
                    break;
                }
            }
        }
        while self.len > 1 && self.digits[self.len - 1] == b'0' {
            self.len -= 1;
        }
    }

    /// The nearest `f64` to the rounded decimal.
    fn value(&self) -> f64 {
        let mut text = [0u8; 32];
        let mut n = 0;
        if self.negative {
            text[0] = b'-';
            n = 1;
        }
        text[n..n + self.len].copy_from_slice(&self.digits[..self.len]);
        n += self.len;
        let mut cursor = &mut text[n..];
        // The digits as an integer, so the exponent is that of the last one.
        let _ = write!(cursor, "e{}", self.exponent - self.len as i32 + 1);
        let n = 32 - cursor.len();
        fast_float2::parse(&text[..n]).unwrap_or(f64::NAN)
    }

    /// Appends the shortest text of the rounded value: positional for magnitudes in
    /// `[1e-4, 1e15)`, as `{}` prints an `f64`, and `{:e}`'s exponent form otherwise.
    fn push_text(&self, out: &mut String) {
        let digits = std::str::from_utf8(&self.digits[..self.len]).unwrap_or("0");
        if self.negative {
            out.push('-');
        }
        let e = self.exponent;
        if !(-4..=14).contains(&e) {
            out.push_str(&digits[..1]);
            if self.len > 1 {
                out.push('.');
                out.push_str(&digits[1..]);
            }
            out.push('e');
            out.push_str(itoa_exponent(e, &mut [0u8; 8]));
        } else if e < 0 {
            out.push_str("0.");
            for _ in 0..(-e - 1) {
                out.push('0');
            }
            out.push_str(digits);
        } else {
            let whole = e as usize + 1;
            if self.len <= whole {
                out.push_str(digits);
                for _ in self.len..whole {
                    out.push('0');
                }
            } else {
                out.push_str(&digits[..whole]);
                out.push('.');
                out.push_str(&digits[whole..]);
            }
        }
    }
}

/// The decimal text of an exponent (`-7`, `16`) in `buf`.
fn itoa_exponent(e: i32, buf: &mut [u8; 8]) -> &str {
    let mut cursor = &mut buf[..];
    let _ = write!(cursor, "{e}");
    let n = 8 - cursor.len();
    std::str::from_utf8(&buf[..n]).unwrap_or("0")
}

/// `x` rounded to 15 significant digits, and `-0` as `0`.
pub fn without_float_noise(x: f64) -> f64 {
    match Significant::of(x) {
        Some(s) => s.value(),
        None if x == 0.0 => 0.0,
        None => x,
    }
}

/// Appends the shortest text of `x` rounded to 15 significant digits ([`without_float_noise`])
/// to `out`: positional as `{}` prints it for magnitudes in `[1e-4, 1e15)` (`0.00015`,
/// `1500`, `20.9134`), in exponent form (`1.5e-7`, `2e20`) otherwise, `0` for either zero,
/// and `NaN`, `inf`, `-inf` for those.
pub fn push_without_float_noise(x: f64, out: &mut String) {
    match Significant::of(x) {
        // A subnormal number has fewer significant bits than 15 digits need, so its rounded
        // decimal need not be the shortest text of the value it parses to; at the top of the
        // range the rounding can overflow. Both print the parsed value (in exponent form).
        Some(s) if !(f64::MIN_POSITIVE..1e308).contains(&x.abs()) => {
            let _ = std::fmt::Write::write_fmt(out, format_args!("{:e}", s.value()));
        }
        Some(s) => s.push_text(out),
        None if x == 0.0 => out.push('0'),
        // `NaN`, `inf`, `-inf`.
        None => {
            let _ = std::fmt::Write::write_fmt(out, format_args!("{x}"));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The definition: the decimal rounding written out, parsed back, and printed shortest
    /// (what the tables printed before the digits were used directly).
    fn by_definition(x: f64) -> (f64, String) {
        let y = if x == 0.0 || !x.is_finite() {
            if x == 0.0 {
                0.0
            } else {
                x
            }
        } else {
            format!("{x:.14e}").parse().unwrap()
        };
        let a = y.abs();
        let text = if a != 0.0 && !(1e-4..1e15).contains(&a) {
            format!("{y:e}")
        } else {
            format!("{y}")
        };
        (y, text)
    }

    fn check(x: f64) {
        let (y, text) = by_definition(x);
        let mut out = String::new();
        push_without_float_noise(x, &mut out);
        assert_eq!(out, text, "text of {x:e}");
        let v = without_float_noise(x);
        assert!(
            v.to_bits() == y.to_bits() || (v.is_nan() && y.is_nan()),
            "{x:e}"
        );
    }

    #[test]
    fn the_digits_give_what_rounding_printing_and_parsing_give() {
        // Noise, boundaries of the positional range before and after rounding, powers of
        // ten, integers, the extremes and the special values.
        let special = [
            0.0,
            -0.0,
            14.999999999999998,
            0.1 + 0.2,
            1e-4,
            f64::from_bits(1e-4f64.to_bits() - 1),
            9.99999999999999e-5,
            1e15,
            999999999999999.9,
            999999999999999.4,
            1e15 - 1.0,
            123456789012345.67,
            1500.0,
            -2.5e16,
            1e-7,
            -1.5e-7,
            5e-324,
            f64::MIN_POSITIVE,
            f64::MAX,
            -f64::MAX,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            20.9134,
            1.0,
            -1.0,
            0.5,
            100.0,
        ];
        for x in special {
            check(x);
        }
        // A deterministic spread of magnitudes and digit patterns (xorshift bits).
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let mantissa = (state >> 11) as f64 / (1u64 << 53) as f64 + 0.5;
            let power = ((state & 0x3f) as i32) - 32;
            let sign = if state & 0x40 == 0 { 1.0 } else { -1.0 };
            let x = sign * mantissa * 10f64.powi(power);
            check(x);
            // The same value cut to fewer digits: trailing zeros, exact integers.
            check((x * 1e3).round() / 1e3);
            check(x.round());
            // Any bit pattern: every binary exponent, subnormals and the top of the range.
            let any = f64::from_bits(state);
            if any.is_finite() {
                check(any);
            }
        }
    }
}
