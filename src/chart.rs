//! Bar and line charts for `woven bench`, drawn with tiny-skia, labelled with a built-in 5×7
//! bitmap font (tiny-skia draws no text, and a chart without numbers is not honest).

use tiny_skia::{Color, FillRule, Paint, PathBuilder, Pixmap, Rect, Stroke, Transform};

/// 5×7 glyphs, one string of 7 rows of 5 cells each ('#' = ink).
fn glyph(c: char) -> [&'static str; 7] {
    match c.to_ascii_uppercase() {
        '0' => [" ### ", "#   #", "#  ##", "# # #", "##  #", "#   #", " ### "],
        '1' => ["  #  ", " ##  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "],
        '2' => [" ### ", "#   #", "    #", "   # ", "  #  ", " #   ", "#####"],
        '3' => ["#####", "   # ", "  #  ", "   # ", "    #", "#   #", " ### "],
        '4' => ["   # ", "  ## ", " # # ", "#  # ", "#####", "   # ", "   # "],
        '5' => ["#####", "#    ", "#### ", "    #", "    #", "#   #", " ### "],
        '6' => ["  ## ", " #   ", "#    ", "#### ", "#   #", "#   #", " ### "],
        '7' => ["#####", "    #", "   # ", "  #  ", " #   ", " #   ", " #   "],
        '8' => [" ### ", "#   #", "#   #", " ### ", "#   #", "#   #", " ### "],
        '9' => [" ### ", "#   #", "#   #", " ####", "    #", "   # ", " ##  "],
        'A' => [" ### ", "#   #", "#   #", "#####", "#   #", "#   #", "#   #"],
        'B' => ["#### ", "#   #", "#   #", "#### ", "#   #", "#   #", "#### "],
        'C' => [" ### ", "#   #", "#    ", "#    ", "#    ", "#   #", " ### "],
        'D' => ["###  ", "#  # ", "#   #", "#   #", "#   #", "#  # ", "###  "],
        'E' => ["#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#####"],
        'F' => ["#####", "#    ", "#    ", "#### ", "#    ", "#    ", "#    "],
        'G' => [" ### ", "#   #", "#    ", "# ###", "#   #", "#   #", " ####"],
        'H' => ["#   #", "#   #", "#   #", "#####", "#   #", "#   #", "#   #"],
        'I' => [" ### ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", " ### "],
        'J' => ["  ###", "   # ", "   # ", "   # ", "   # ", "#  # ", " ##  "],
        'K' => ["#   #", "#  # ", "# #  ", "##   ", "# #  ", "#  # ", "#   #"],
        'L' => ["#    ", "#    ", "#    ", "#    ", "#    ", "#    ", "#####"],
        'M' => ["#   #", "## ##", "# # #", "# # #", "#   #", "#   #", "#   #"],
        'N' => ["#   #", "#   #", "##  #", "# # #", "#  ##", "#   #", "#   #"],
        'O' => [" ### ", "#   #", "#   #", "#   #", "#   #", "#   #", " ### "],
        'P' => ["#### ", "#   #", "#   #", "#### ", "#    ", "#    ", "#    "],
        'Q' => [" ### ", "#   #", "#   #", "#   #", "# # #", "#  # ", " ## #"],
        'R' => ["#### ", "#   #", "#   #", "#### ", "# #  ", "#  # ", "#   #"],
        'S' => [" ####", "#    ", "#    ", " ### ", "    #", "    #", "#### "],
        'T' => ["#####", "  #  ", "  #  ", "  #  ", "  #  ", "  #  ", "  #  "],
        'U' => ["#   #", "#   #", "#   #", "#   #", "#   #", "#   #", " ### "],
        'V' => ["#   #", "#   #", "#   #", "#   #", "#   #", " # # ", "  #  "],
        'W' => ["#   #", "#   #", "#   #", "# # #", "# # #", "# # #", " # # "],
        'X' => ["#   #", "#   #", " # # ", "  #  ", " # # ", "#   #", "#   #"],
        'Y' => ["#   #", "#   #", " # # ", "  #  ", "  #  ", "  #  ", "  #  "],
        'Z' => ["#####", "    #", "   # ", "  #  ", " #   ", "#    ", "#####"],
        '.' => ["     ", "     ", "     ", "     ", "     ", " ##  ", " ##  "],
        ',' => ["     ", "     ", "     ", "     ", " ##  ", "  #  ", " #   "],
        ':' => ["     ", " ##  ", " ##  ", "     ", " ##  ", " ##  ", "     "],
        '-' => ["     ", "     ", "     ", "#####", "     ", "     ", "     "],
        '+' => ["     ", "  #  ", "  #  ", "#####", "  #  ", "  #  ", "     "],
        '/' => ["    #", "    #", "   # ", "  #  ", " #   ", "#    ", "#    "],
        '(' => ["   # ", "  #  ", " #   ", " #   ", " #   ", "  #  ", "   # "],
        ')' => [" #   ", "  #  ", "   # ", "   # ", "   # ", "  #  ", " #   "],
        '%' => ["##   ", "##  #", "   # ", "  #  ", " #   ", "#  ##", "   ##"],
        '=' => ["     ", "     ", "#####", "     ", "#####", "     ", "     "],
        '×' => ["     ", "#   #", " # # ", "  #  ", " # # ", "#   #", "     "],
        _ => ["     "; 7],
    }
}

/// Width in pixels of `text` at `scale` pixels per font cell.
pub fn text_width(text: &str, scale: f32) -> f32 {
    text.chars().count() as f32 * 6.0 * scale
}

/// A canvas with a white background and helpers to draw on it.
pub struct Canvas {
    pub pm: Pixmap,
}

impl Canvas {
    pub fn new(w: u32, h: u32) -> Canvas {
        let mut pm = Pixmap::new(w, h).expect("a chart has a positive size");
        pm.fill(Color::WHITE);
        Canvas { pm }
    }

    fn paint(rgb: [u8; 3]) -> Paint<'static> {
        let mut p = Paint::default();
        p.set_color_rgba8(rgb[0], rgb[1], rgb[2], 255);
        p
    }

    pub fn rect(&mut self, x: f32, y: f32, w: f32, h: f32, rgb: [u8; 3]) {
        if let Some(r) = Rect::from_xywh(x, y, w.max(0.5), h.max(0.5)) {
            self.pm.fill_rect(r, &Self::paint(rgb), Transform::identity(), None);
        }
    }

    pub fn line(&mut self, pts: &[(f32, f32)], width: f32, rgb: [u8; 3]) {
        let mut pb = PathBuilder::new();
        for (i, &(x, y)) in pts.iter().enumerate() {
            if i == 0 { pb.move_to(x, y) } else { pb.line_to(x, y) }
        }
        if let Some(path) = pb.finish() {
            let s = Stroke {
                width,
                ..Stroke::default()
            };
            self.pm
                .stroke_path(&path, &Self::paint(rgb), &s, Transform::identity(), None);
        }
    }

    pub fn dot(&mut self, x: f32, y: f32, r: f32, rgb: [u8; 3]) {
        if let Some(c) = PathBuilder::from_circle(x, y, r) {
            self.pm
                .fill_path(&c, &Self::paint(rgb), FillRule::Winding, Transform::identity(), None);
        }
    }

    /// Text with its top-left corner at (x, y), `scale` pixels per font cell.
    pub fn text(&mut self, x: f32, y: f32, text: &str, scale: f32, rgb: [u8; 3]) {
        for (k, c) in text.chars().enumerate() {
            let g = glyph(c);
            for (row, bits) in g.iter().enumerate() {
                for (col, b) in bits.chars().enumerate() {
                    if b == '#' {
                        let px = x + (k as f32 * 6.0 + col as f32) * scale;
                        self.rect(px, y + row as f32 * scale, scale, scale, rgb);
                    }
                }
            }
        }
    }

    pub fn png(&self) -> Vec<u8> {
        self.pm.encode_png().expect("encoding a PNG into memory cannot fail")
    }
}

/// One bar: its value, an optional interval drawn as a whisker, its colour.
pub struct Bar {
    pub value: f64,
    pub ci: Option<(f64, f64)>,
    pub rgb: [u8; 3],
}

/// One group of bars under a label.
pub struct BarGroup {
    pub label: String,
    pub bars: Vec<Bar>,
}

/// One line of a line chart.
pub struct Series {
    pub name: String,
    pub rgb: [u8; 3],
    pub points: Vec<(f64, f64)>,
}

/// A bar chart of groups, with a legend of (name, colour), a title and a y axis from 0.
pub fn bars(title: &str, groups: &[BarGroup], legend: &[(&str, [u8; 3])], unit: &str) -> Canvas {
    let (w, h) = (880.0f32, 480.0f32);
    let (left, right, top, bottom) = (70.0, 20.0, 60.0, 60.0);
    let mut c = Canvas::new(w as u32, h as u32);
    c.text(left, 16.0, title, 2.0, [20, 20, 30]);
    let max = groups
        .iter()
        .flat_map(|g| g.bars.iter().map(|b| b.ci.map_or(b.value, |ci| ci.1.max(b.value))))
        .fold(0.0f64, f64::max)
        .max(1e-9)
        * 1.15;
    let step = nice_step(max / 5.0);
    let y_of = |v: f64| top + (h - top - bottom) * (1.0 - (v / max) as f32);
    let mut t = 0.0;
    while t <= max {
        let y = y_of(t);
        c.line(&[(left, y), (w - right, y)], 1.0, [225, 225, 230]);
        let label = format!("{t:.2}");
        c.text(
            left - text_width(&label, 1.5) - 6.0,
            y - 5.0,
            &label,
            1.5,
            [90, 90, 100],
        );
        t += step;
    }
    c.text(8.0, top - 24.0, unit, 1.5, [90, 90, 100]);
    let gw = (w - left - right) / groups.len().max(1) as f32;
    for (gi, g) in groups.iter().enumerate() {
        let n = g.bars.len().max(1) as f32;
        let bw = (gw * 0.7) / n;
        let x0 = left + gi as f32 * gw + gw * 0.15;
        for (bi, &Bar { value: v, ci, rgb }) in g.bars.iter().enumerate() {
            let x = x0 + bi as f32 * bw;
            c.rect(x + 2.0, y_of(v), bw - 4.0, y_of(0.0) - y_of(v), rgb);
            if let Some((lo, hi)) = ci {
                let xm = x + bw / 2.0;
                c.line(&[(xm, y_of(lo)), (xm, y_of(hi))], 2.0, [20, 20, 30]);
                c.line(&[(xm - 6.0, y_of(lo)), (xm + 6.0, y_of(lo))], 2.0, [20, 20, 30]);
                c.line(&[(xm - 6.0, y_of(hi)), (xm + 6.0, y_of(hi))], 2.0, [20, 20, 30]);
            }
            let label = format!("{v:.3}");
            let above = ci.map_or(v, |c| c.1.max(v));
            c.text(
                x + (bw - text_width(&label, 1.5)) / 2.0,
                y_of(above) - 14.0,
                &label,
                1.5,
                [40, 40, 50],
            );
        }
        let lw = text_width(&g.label, 2.0);
        c.text(
            left + gi as f32 * gw + (gw - lw) / 2.0,
            h - bottom + 12.0,
            &g.label,
            2.0,
            [20, 20, 30],
        );
    }
    let mut x = w - right - 10.0;
    for (name, rgb) in legend.iter().rev() {
        x -= text_width(name, 1.5) + 26.0;
        c.rect(x, 20.0, 14.0, 14.0, *rgb);
        c.text(x + 20.0, 23.0, name, 1.5, [40, 40, 50]);
    }
    c.line(
        &[(left, top), (left, h - bottom), (w - right, h - bottom)],
        1.5,
        [60, 60, 70],
    );
    c
}

/// A line chart of series (name, colour, points (x, y)) with log-log axes.
pub fn lines(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> Canvas {
    let (w, h) = (880.0f32, 480.0f32);
    let (left, right, top, bottom) = (80.0, 20.0, 60.0, 60.0);
    let mut c = Canvas::new(w as u32, h as u32);
    c.text(left, 16.0, title, 2.0, [20, 20, 30]);
    let pts = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in pts {
        if x > 0.0 && y > 0.0 {
            x0 = x0.min(x.log10());
            x1 = x1.max(x.log10());
            y0 = y0.min(y.log10());
            y1 = y1.max(y.log10());
        }
    }
    if x0 > x1 {
        return c;
    }
    let (x0, x1) = (x0.floor(), x1.ceil().max(x0.floor() + 1.0));
    let (y0, y1) = (y0.floor(), y1.ceil().max(y0.floor() + 1.0));
    let px = |x: f64| left + (w - left - right) * ((x.log10() - x0) / (x1 - x0)) as f32;
    let py = |y: f64| h - bottom - (h - top - bottom) * ((y.log10() - y0) / (y1 - y0)) as f32;
    for d in (x0 as i32)..=(x1 as i32) {
        let x = px(10f64.powi(d));
        c.line(&[(x, top), (x, h - bottom)], 1.0, [225, 225, 230]);
        let l = format!("1E{d}");
        c.text(x - text_width(&l, 1.5) / 2.0, h - bottom + 8.0, &l, 1.5, [90, 90, 100]);
    }
    for d in (y0 as i32)..=(y1 as i32) {
        let y = py(10f64.powi(d));
        c.line(&[(left, y), (w - right, y)], 1.0, [225, 225, 230]);
        let l = format!("1E{d}");
        c.text(left - text_width(&l, 1.5) - 6.0, y - 5.0, &l, 1.5, [90, 90, 100]);
    }
    c.text(
        left + (w - left - right - text_width(x_label, 1.5)) / 2.0,
        h - 24.0,
        x_label,
        1.5,
        [40, 40, 50],
    );
    c.text(8.0, top - 24.0, y_label, 1.5, [40, 40, 50]);
    let mut lx = left + 10.0;
    for Series { name, rgb, points: p } in series {
        let poly: Vec<(f32, f32)> = p
            .iter()
            .filter(|q| q.0 > 0.0 && q.1 > 0.0)
            .map(|&(x, y)| (px(x), py(y)))
            .collect();
        c.line(&poly, 2.5, *rgb);
        for &(x, y) in &poly {
            c.dot(x, y, 4.0, *rgb);
        }
        c.rect(lx, top + 6.0, 14.0, 14.0, *rgb);
        c.text(lx + 20.0, top + 9.0, name, 1.5, [40, 40, 50]);
        lx += text_width(name, 1.5) + 44.0;
    }
    c.line(
        &[(left, top), (left, h - bottom), (w - right, h - bottom)],
        1.5,
        [60, 60, 70],
    );
    c
}

/// 1, 2 or 5 × a power of ten, at least `raw`.
fn nice_step(raw: f64) -> f64 {
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * p)
}
