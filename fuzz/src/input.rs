//! Fuzz bytes read as numbers: a reader that never fails (past the end it yields zeros), and a
//! float decoding that reaches the ordinary range as often as the special values.

/// Reads numbers off the front of the fuzz input.
pub struct Bytes<'a>(&'a [u8]);

impl<'a> Bytes<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Self(data)
    }

    /// The next byte (0 past the end).
    pub fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }

    /// The next little-endian `u16`.
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }

    /// The next little-endian `u64`.
    pub fn u64(&mut self) -> u64 {
        let mut b = [0u8; 8];
        b.iter_mut().for_each(|x| *x = self.u8());
        u64::from_le_bytes(b)
    }

    /// One of `n` choices (`n > 0`).
    pub fn choose(&mut self, n: usize) -> usize {
        self.u8() as usize % n
    }

    /// A float: a tag byte picks a special value (zeros, ones, infinities, NaN, the extremes),
    /// a value of moderate size (a signed 16-bit integer / 2¹⁰, that is within ±32), a scaled
    /// one (±2^±64) or raw bits.
    pub fn f64(&mut self) -> f64 {
        const SPECIAL: [f64; 12] = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::EPSILON,
            std::f64::consts::PI,
        ];
        match self.u8() % 8 {
            0 => SPECIAL[self.choose(SPECIAL.len())],
            1..=4 => f64::from(self.u16() as i16) / 1024.0,
            5 | 6 => {
                let m = f64::from(self.u16() as i16) / 1024.0;
                let e = i32::from(self.u8() % 129) - 64;
                m * 2f64.powi(e)
            }
            _ => f64::from_bits(self.u64()),
        }
    }

    /// `n` floats.
    pub fn f64s(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.f64()).collect()
    }

    /// The bytes not read yet.
    pub fn rest(&self) -> &'a [u8] {
        self.0
    }
}
