//! Just enough plotting for the report: axes with numbered ticks, dots and
//! lines, on an RGB canvas written as PNG (a 3×5 digit font, no text
//! beyond numbers; the report's captions say what the axes are).

pub struct Canvas {
    pub width: usize,
    pub height: usize,
    pixels: Vec<[u8; 3]>,
    /// Plot area in pixels: left, top, right, bottom.
    area: (f64, f64, f64, f64),
    x_range: (f64, f64),
    y_range: (f64, f64),
    log_y: bool,
}

const DIGITS: [[u8; 5]; 13] = [
    [7, 5, 5, 5, 7], // 0
    [2, 6, 2, 2, 7], // 1
    [7, 1, 7, 4, 7], // 2
    [7, 1, 7, 1, 7], // 3
    [5, 5, 7, 1, 1], // 4
    [7, 4, 7, 1, 7], // 5
    [7, 4, 7, 5, 7], // 6
    [7, 1, 1, 1, 1], // 7
    [7, 5, 7, 5, 7], // 8
    [7, 5, 7, 1, 7], // 9
    [0, 0, 7, 0, 0], // -
    [0, 0, 0, 0, 2], // .
    [0, 0, 0, 0, 0], // space
];

pub const GREY: [u8; 3] = [200, 200, 200];
pub const BLACK: [u8; 3] = [0, 0, 0];

impl Canvas {
    pub fn new(x_range: (f64, f64), y_range: (f64, f64), log_y: bool) -> Self {
        let (width, height) = (640, 400);
        Canvas {
            width,
            height,
            pixels: vec![[255; 3]; width * height],
            area: (60.0, 15.0, width as f64 - 15.0, height as f64 - 35.0),
            x_range,
            y_range,
            log_y,
        }
    }

    fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            self.pixels[y as usize * self.width + x as usize] = c;
        }
    }

    fn to_pixel(&self, x: f64, y: f64) -> (f64, f64) {
        let (l, t, r, b) = self.area;
        let fx = (x - self.x_range.0) / (self.x_range.1 - self.x_range.0);
        let (y0, y1, y) = if self.log_y {
            (
                self.y_range.0.log10(),
                self.y_range.1.log10(),
                y.max(1e-300).log10(),
            )
        } else {
            (self.y_range.0, self.y_range.1, y)
        };
        let fy = ((y - y0) / (y1 - y0)).clamp(-0.02, 1.02);
        (l + fx * (r - l), b - fy * (b - t))
    }

    fn segment(&mut self, a: (f64, f64), b: (f64, f64), c: [u8; 3]) {
        let n = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).max(1);
        for i in 0..=n {
            let f = i as f64 / n as f64;
            let x = a.0 + (b.0 - a.0) * f;
            let y = a.1 + (b.1 - a.1) * f;
            self.put(x.round() as i64, y.round() as i64, c);
        }
    }

    fn text(&mut self, s: &str, x: i64, y: i64) {
        for (i, ch) in s.chars().enumerate() {
            let g = match ch {
                '0'..='9' => DIGITS[ch as usize - '0' as usize],
                '-' => DIGITS[10],
                '.' => DIGITS[11],
                _ => DIGITS[12],
            };
            for (row, bits) in g.iter().enumerate() {
                for col in 0..3 {
                    if bits & (4 >> col) != 0 {
                        for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                            self.put(
                                x + 8 * i as i64 + 2 * col + dx,
                                y + 2 * row as i64 + dy,
                                BLACK,
                            );
                        }
                    }
                }
            }
        }
    }

    /// Axes with ticks at the given values (and grid lines).
    pub fn axes(&mut self, x_ticks: &[f64], y_ticks: &[f64]) {
        let (l, t, r, b) = self.area;
        for &x in x_ticks {
            let (px, _) = self.to_pixel(x, self.y_range.0);
            self.segment((px, t), (px, b), GREY);
            let s = format!("{x}");
            self.text(&s, px as i64 - 4 * s.len() as i64, b as i64 + 8);
        }
        for &y in y_ticks {
            let (_, py) = self.to_pixel(self.x_range.0, y);
            self.segment((l, py), (r, py), GREY);
            let s = if self.log_y {
                format!("{}", y.log10())
            } else {
                format!("{y}")
            };
            self.text(&s, 8, py as i64 - 5);
        }
        self.segment((l, b), (r, b), BLACK);
        self.segment((l, t), (l, b), BLACK);
    }

    pub fn line(&mut self, pts: &[(f64, f64)], c: [u8; 3]) {
        for w in pts.windows(2) {
            let (a, b) = (self.to_pixel(w[0].0, w[0].1), self.to_pixel(w[1].0, w[1].1));
            self.segment(a, b, c);
            self.segment((a.0, a.1 + 1.0), (b.0, b.1 + 1.0), c);
        }
    }

    pub fn dot(&mut self, x: f64, y: f64, c: [u8; 3]) {
        let (px, py) = self.to_pixel(x, y);
        for dy in -2..=2 {
            for dx in -2..=2 {
                if dx * dx + dy * dy <= 5 {
                    self.put(px as i64 + dx, py as i64 + dy, c);
                }
            }
        }
    }

    pub fn save(&self, path: &std::path::Path) -> anyhow::Result<()> {
        let raw: Vec<u8> = self.pixels.iter().flatten().copied().collect();
        image::save_buffer(
            path,
            &raw,
            self.width as u32,
            self.height as u32,
            image::ColorType::Rgb8,
        )?;
        Ok(())
    }
}

/// A colour per series index.
pub fn colour(i: usize) -> [u8; 3] {
    const C: [[u8; 3]; 9] = [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [23, 190, 207],
        [188, 189, 34],
    ];
    C[i % C.len()]
}
