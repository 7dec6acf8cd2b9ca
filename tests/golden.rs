//! Every golden in `golden/manifest.toml` renders to exactly its PNG, with the tiled pipeline
//! in every instruction set this machine has (`math::simd`) and with the naive oracle, for any
//! thread count and tile size.
//!
//! `WOVEN_BLESS=1 cargo test --release --test golden` rewrites the PNGs instead (never in CI).

use std::path::{Path, PathBuf};
use woven::golden::{self, Manifest, Outcome};
use woven::math::simd::Simd;
use woven::render::RenderOptions;

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("golden")
}

fn diff_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("target/golden-diff")
}

#[test]
fn goldens_match_exactly() {
    let bless = std::env::var("WOVEN_BLESS").is_ok_and(|v| v == "1");
    assert!(!(bless && std::env::var("CI").is_ok()), "blessing is never done in CI");
    let manifest = Manifest::load(&dir()).unwrap();
    assert!(manifest.golden.len() >= 26);
    let figures = woven::figures::all(golden::FIGURE_SCALE);
    assert_eq!(figures.len(), 12, "Figs. 2a, 2b, 2c, 4, 6, 7a-d, 10, 11a, 11b");
    let mut outcomes = Vec::new();
    // Blessing writes the baseline's renders; the other sets are then held to them.
    for (pass, simd) in Simd::available().into_iter().enumerate() {
        let opts = RenderOptions {
            simd,
            ..RenderOptions::default()
        };
        let bless = bless && pass == 0;
        for e in &manifest.golden {
            let name = format!("{} ({})", e.name, simd.name());
            outcomes.push((name, golden::check(e, &dir(), &diff_dir(), bless, &opts).unwrap()));
        }
        for f in &figures {
            let name = format!("figure-{} ({})", f.name, simd.name());
            outcomes.push((
                name,
                golden::check_figure(f, &dir(), &diff_dir(), bless, &opts).unwrap(),
            ));
        }
    }
    let mut failures = Vec::new();
    for (name, outcome) in outcomes {
        match outcome {
            Outcome::Match | Outcome::Blessed => {}
            Outcome::Missing => failures.push(format!("{name}: no golden PNG")),
            Outcome::SizeMismatch { expected, actual } => {
                failures.push(format!("{name}: golden {expected:?} vs render {actual:?}"))
            }
            Outcome::Differs { diff, diff_png } => failures.push(format!(
                "{}: {} pixels differ, by at most {} (see {})",
                name,
                diff.pixels,
                diff.max,
                diff_png.display()
            )),
        }
    }
    assert!(failures.is_empty(), "goldens differ:\n  {}", failures.join("\n  "));
}

#[test]
fn naive_oracle_matches_tiled_on_every_golden() {
    let manifest = Manifest::load(&dir()).unwrap();
    for e in &manifest.golden {
        let tiled = e.render(&dir(), &RenderOptions::default()).unwrap();
        let naive = e
            .render(
                &dir(),
                &RenderOptions {
                    naive: true,
                    threads: 1,
                    simd: Simd::Baseline,
                    ..Default::default()
                },
            )
            .unwrap();
        let d = golden::compare(&tiled, &naive).unwrap();
        assert_eq!(
            d.pixels, 0,
            "{}: naive and tiled differ in {} pixels (max {})",
            e.name, d.pixels, d.max
        );
    }
}

#[test]
fn same_bytes_for_every_thread_count_and_tile_size() {
    let manifest = Manifest::load(&dir()).unwrap();
    for name in [
        "cloth-phong",
        "sphere-gouraud",
        "near-clip-uv",
        "cloth-overdraw",
        "swatch-fabric",
        "denim-sphere-fabric",
    ] {
        let e = manifest.golden.iter().find(|e| e.name == name).unwrap();
        let mut reference: Option<Vec<u8>> = None;
        for threads in [1, 2, 7] {
            for tile in [16, 32, 64, 128] {
                let img = e
                    .render(
                        &dir(),
                        &RenderOptions {
                            threads,
                            tile,
                            ..RenderOptions::default()
                        },
                    )
                    .unwrap();
                let bytes = woven::output::png_bytes(&img);
                match &reference {
                    None => reference = Some(bytes),
                    Some(r) => assert!(r == &bytes, "{name}: threads {threads}, tile {tile} gives other bytes"),
                }
            }
        }
    }
}

#[test]
fn a_changed_pixel_is_caught_and_shown() {
    let manifest = Manifest::load(&dir()).unwrap();
    let e = &manifest.golden[0];
    let expected = image::open(e.png(&dir())).unwrap().to_rgb8();
    let mut actual = expected.clone();
    let p = actual.get_pixel_mut(3, 4);
    p.0[1] = p.0[1].wrapping_add(5);
    assert_eq!(
        golden::compare(&expected, &actual),
        Some(golden::Diff { pixels: 1, max: 5 })
    );
    let d = golden::diff_image(&expected, &actual);
    assert_eq!(d.width(), 3 * expected.width());
    assert_eq!(d.get_pixel(2 * expected.width() + 3, 4).0, [0, 80, 0]);
    assert_eq!(d.get_pixel(2 * expected.width() + 4, 4).0, [0, 0, 0]);
}
