//! The paper's Figure 3: the numbers of stable rest configurations of its planar arm with joint
//! 2 failed, over a grid, by the polynomial method; written as a picture.
//!
//! `cargo run --release -p freeswing --example figure3_map [OUT.svg|OUT.png]`

use freeswing::picture::plots::map_scene;
use freeswing::{Failure, LoadOptions, MapOptions, load, map};

fn main() -> Result<(), freeswing::Error> {
    let out = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::env::temp_dir().join("figure3.svg"));
    let arm = load("paper-planar", &LoadOptions::default())?;
    let failure = Failure::from_number(&arm.chain, 2)?;
    let counts = map(&failure, &MapOptions::default(), &|_, _| {})?;
    let h = counts.stable_histogram();
    let cells: usize = h.iter().sum();
    for (c, n) in h.iter().enumerate().filter(|(_, n)| **n > 0) {
        println!(
            "{c} stable configurations: {n} cells ({:.1} %)",
            100.0 * *n as f64 / cells as f64
        );
    }
    map_scene(
        &counts,
        &arm.chain,
        true,
        "paper-planar: stable solutions, joint 2 failed",
    )
    .write(&out)?;
    println!("wrote {}", out.display());
    Ok(())
}
