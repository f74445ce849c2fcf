//! Gravity torques of the Franka Panda and their gradient, and what a failure of joint 4 means
//! at one configuration: its torque, stability and the boundary specifier.
//!
//! `cargo run --release -p freeswing --example panda_gravity [PATH/TO/panda.urdf]`

use freeswing::{Failure, FailureWorkspace, GravityWorkspace, LoadOptions, load};

fn main() -> Result<(), freeswing::Error> {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/urdf/franka_panda/panda.urdf"
        )
        .to_string()
    });
    let arm = load(
        &path,
        &LoadOptions {
            tip: Some("panda_hand_tcp".into()),
            ..Default::default()
        },
    )?;
    let chain = &arm.chain;
    let q = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8];
    let mut ws = GravityWorkspace::new(chain);
    ws.update(&q)?;
    println!(
        "{} ({} joints, {:.2} kg)",
        chain.name(),
        chain.dof(),
        chain.total_mass()
    );
    println!("q      = {q:?}");
    println!("g      = {:.4?}  (N m, the holding torques)", ws.g());
    let grad = ws.g_gradient();
    for (i, row) in grad.row_iter().enumerate() {
        let row: Vec<f64> = row.iter().copied().collect();
        println!("dg{}/dq = {row:.4?}", i + 1);
    }
    let failure = Failure::from_number(chain, 4)?;
    let mut fw = FailureWorkspace::new(&failure);
    fw.update(&q)?;
    let stability = fw.stability();
    println!(
        "{failure}: tau = {:.4} N m, {} (margin {:.4}), boundary specifier {:.4e} ({})",
        fw.tau(),
        stability.stability.as_str(),
        stability.margin,
        fw.boundary_specifier()?,
        fw.specifier_kind().as_str()
    );
    Ok(())
}
