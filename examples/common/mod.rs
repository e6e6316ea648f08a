//! Drawing helpers shared by the examples: grey panels of dots, saved as PNG.

/// A row-major grey image of `panels` square panels side by side.
pub struct Panels {
    /// Side of one panel in pixels.
    pub side: usize,
    /// Total width in pixels (panels and 8-pixel gutters).
    pub width: usize,
    /// Pixels, 0 black to 255 white.
    pub pixels: Vec<u8>,
}

const GUTTER: usize = 8;

impl Panels {
    /// White panels with grey gutters between them.
    pub fn new(panels: usize, side: usize) -> Panels {
        let width = panels * side + (panels - 1) * GUTTER;
        let mut pixels = vec![255u8; width * side];
        for k in 1..panels {
            let x0 = k * side + (k - 1) * GUTTER;
            for y in 0..side {
                pixels[y * width + x0..y * width + x0 + GUTTER].fill(128);
            }
        }
        Panels { side, width, pixels }
    }

    /// A dot of radius 2 pixels at (x, y) in [0, 1)², y up, in panel `k`.
    pub fn dot(&mut self, k: usize, x: f32, y: f32) {
        let x0 = (k * (self.side + GUTTER)) as i64;
        let (cx, cy) = (x0 + (x * self.side as f32) as i64, (self.side as f32 - 1.0 - y * self.side as f32) as i64);
        for dy in -2..=2i64 {
            for dx in -2..=2i64 {
                let (px, py) = (cx + dx, cy + dy);
                let inside = px >= x0 && px < x0 + self.side as i64 && py >= 0 && (py as usize) < self.side;
                if dx * dx + dy * dy <= 4 && inside {
                    self.pixels[py as usize * self.width + px as usize] = 0;
                }
            }
        }
    }

    /// Writes the image to `path` as an 8-bit grey PNG, creating its folder.
    pub fn save(&self, path: &str) -> Result<(), Box<dyn std::error::Error>> {
        if let Some(dir) = std::path::Path::new(path).parent() {
            std::fs::create_dir_all(dir)?;
        }
        let file = std::io::BufWriter::new(std::fs::File::create(path)?);
        let mut enc = png::Encoder::new(file, self.width as u32, self.side as u32);
        enc.set_color(png::ColorType::Grayscale);
        enc.set_depth(png::BitDepth::Eight);
        enc.write_header()?.write_image_data(&self.pixels)?;
        Ok(())
    }
}
