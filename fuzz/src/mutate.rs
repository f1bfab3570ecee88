//! A seeded, structure-aware mutator for the test suite's short fuzz run:
//! byte flips and cuts, and, for text formats, the values that break
//! numeric code (NaN, infinities, 1e300, subnormals, huge integers) put in
//! place of numbers, lines duplicated or dropped, and seeds spliced. The
//! same seed gives the same inputs on every machine.

/// xorshift64*: small, fast and reproducible.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in [0, n) (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
}

/// Values that have broken numeric parsers and geometry before.
pub const INTERESTING: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e300",
    "-1e300",
    "1e-320",
    "0",
    "-0.0",
    "1",
    "-1",
    "0.5",
    "90.0000001",
    "180",
    "360",
    "1e17",
    "65536",
    "4294967296",
    "18446744073709551616",
    "3389500.001",
    "[]",
    "[1e300, 1e300, 1e300]",
    "[0, 0, 0]",
    "\"\"",
    "\"datum\"",
    "\"2015-06-30T23:59:60Z\"",
    "{}",
];

/// Byte spans of the numbers in `text` (digits with sign, dot, exponent).
fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = text[i].is_ascii_digit()
            || (text[i] == b'-' && text.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts {
            let start = i;
            i += 1;
            while i < text.len()
                && (text[i].is_ascii_digit() || matches!(text[i], b'.' | b'e' | b'E' | b'-' | b'+'))
            {
                i += 1;
            }
            spans.push((start, i));
        } else {
            i += 1;
        }
    }
    spans
}

fn line_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut start = 0;
    for (i, &b) in text.iter().enumerate() {
        if b == b'\n' {
            spans.push((start, i + 1));
            start = i + 1;
        }
    }
    if start < text.len() {
        spans.push((start, text.len()));
    }
    spans
}

/// One mutation of `input`; `other` is another seed for splicing.
pub fn mutate(rng: &mut Rng, input: &[u8], other: &[u8]) -> Vec<u8> {
    let mut out = input.to_vec();
    let textual = std::str::from_utf8(input).is_ok();
    let choice = rng.below(if textual { 9 } else { 5 });
    let len = out.len();
    match choice {
        // Flip a byte.
        0 if len > 0 => {
            let i = rng.below(len);
            out[i] ^= 1 << rng.below(8);
        }
        // Overwrite a byte with an extreme one.
        1 if len > 0 => {
            let i = rng.below(len);
            out[i] = [0x00, 0xff, 0x7f, 0x80, b'\n', b'"', b'['][rng.below(7)];
        }
        // Cut the tail or a middle range.
        2 if len > 0 => {
            let a = rng.below(len);
            let b = (a + 1 + rng.below(64)).min(len);
            if rng.below(2) == 0 {
                out.truncate(a);
            } else {
                out.drain(a..b);
            }
        }
        // Duplicate a range.
        3 if len > 0 => {
            let a = rng.below(len);
            let b = (a + 1 + rng.below(256)).min(len);
            let piece = out[a..b].to_vec();
            let at = rng.below(len);
            out.splice(at..at, piece);
        }
        // Splice another seed's tail onto this one's head.
        4 => {
            let a = rng.below(len + 1);
            let b = rng.below(other.len() + 1);
            out.truncate(a);
            out.extend_from_slice(&other[b..]);
        }
        // A number replaced by an interesting value.
        5 | 6 => {
            let spans = number_spans(&out);
            if !spans.is_empty() {
                let (a, b) = spans[rng.below(spans.len())];
                let v = INTERESTING[rng.below(INTERESTING.len())];
                out.splice(a..b, v.bytes());
            }
        }
        // A line dropped or doubled.
        7 => {
            let lines = line_spans(&out);
            if !lines.is_empty() {
                let (a, b) = lines[rng.below(lines.len())];
                if rng.below(2) == 0 {
                    out.drain(a..b);
                } else {
                    let piece = out[a..b].to_vec();
                    out.splice(b..b, piece);
                }
            }
        }
        // A line of another seed inserted.
        _ => {
            let lines = line_spans(other);
            if !lines.is_empty() {
                let (a, b) = lines[rng.below(lines.len())];
                let at = line_spans(&out).first().map_or(0, |_| {
                    let l = line_spans(&out);
                    l[rng.below(l.len())].0
                });
                out.splice(at..at, other[a..b].iter().copied());
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_found() {
        let spans = number_spans(b"a = 1.5e-3\nb = [-2, 3]");
        assert_eq!(spans, [(4, 10), (16, 18), (20, 21)]);
    }

    #[test]
    fn the_same_seed_gives_the_same_inputs() {
        let seed = b"x = 1.0\ny = [2, 3]\n";
        let run = |s| {
            let mut rng = Rng::new(s);
            (0..50)
                .map(|_| mutate(&mut rng, seed, b"z = 4\n"))
                .collect::<Vec<_>>()
        };
        assert_eq!(run(7), run(7));
        assert_ne!(run(7), run(8));
    }
}
