//! The paper's Figure 9: the spatial arm with joint 1 failed, traced in the slice z = 1, and the
//! regions between the boundary curves with their numbers of rest configurations.
//!
//! `cargo run --release -p freeswing --example figure9_regions`

use freeswing::{Failure, LoadOptions, Plane, RegionsOptions, Vec3, load, regions_of};

fn main() -> Result<(), freeswing::Error> {
    let arm = load("paper-spatial", &LoadOptions::default())?;
    let failure = Failure::from_number(&arm.chain, 1)?;
    let slice = Plane::new(Vec3::z(), 1.0)?;
    let (trace, regions) = regions_of(
        &failure,
        Some(slice),
        &RegionsOptions::default(),
        &|_, _, _| {},
    )?;
    println!(
        "{}: {failure}, slice z = 1: {} curves, {} regions",
        arm.chain.name(),
        trace.curves.len(),
        regions.regions.len()
    );
    println!("label   all  stable    area  sample");
    for r in &regions.regions {
        println!(
            "{:<5} {:>5} {:>7} {:>7.3}  ({:.3}, {:.3}){}",
            r.label,
            r.all,
            r.stable,
            r.area,
            r.sample[0],
            r.sample[1],
            if r.certain { "" } else { "  uncertain" }
        );
    }
    for (a, b) in &regions.equal_neighbours {
        println!("{a} and {b} have equal counts: the curve between them changes none");
    }
    Ok(())
}
