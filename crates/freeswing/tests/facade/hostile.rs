//! Every public function of every library crate, called with hostile inputs (empty, NaN,
//! infinite, zero, huge, mismatched sizes): each answers an error (or a documented answer such as
//! `None` or `false`), and nothing panics. Each call runs under `catch_unwind`, so a panic is
//! reported with the call that caused it.

use freeswing::gravity::{FailureWorkspace, GravityTorques, GravityWorkspace};
use freeswing::model::{
    Chain, ChainSpec, DhConvention, DhLink, DhParams, Failure, JointIndex, JointKind, JointSpec,
    Limits, LinkInertia, LoadOptions, Pose, Spring, UrdfOptions, Vec3, embedded, load,
    load_arm_file, load_urdf_file, parse_angle, parse_arm, parse_urdf,
};
use freeswing::picture::Scene;
use freeswing::picture::plots::{Marks, View, arms_scene};
use freeswing::polyroot::{Poly, real_roots, real_roots_with_bound, real_roots_with_tolerance};
use freeswing::regions::arrangement::{faces, inside, point_segment_distance, signed_area};
use freeswing::regions::{Grid, RegionOptions, classify};
use freeswing::rests::{MethodChoice, PointSolver};
use freeswing::rests::{PlanarArm, PlanarFailure};
use freeswing::rests::{Segment, SolveOptions, continue_solution, solve_zero_torque};
use freeswing::trace::{Plane, TraceOptions, trace};
use freeswing::{MapOptions, RegionsOptions, map, regions_of, solve_at};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

const NAN: f64 = f64::NAN;
const INF: f64 = f64::INFINITY;
const HUGE: f64 = 1e308;

/// Runs `f`, failing the test with `what` if it panics; returns whether it answered `Err`/`None`.
fn refused<T, E>(what: &str, f: impl FnOnce() -> Result<T, E>) {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(_)) => panic!("{what}: accepted"),
        Ok(Err(_)) => {}
        Err(_) => panic!("{what}: panicked"),
    }
}

fn no_panic<T>(what: &str, f: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|_| panic!("{what}: panicked"))
}

fn spec(f: impl FnOnce(&mut JointSpec)) -> ChainSpec {
    let mut j = JointSpec {
        name: None,
        kind: JointKind::Revolute,
        origin: Pose::identity(),
        axis: Vec3::z(),
        link_offset: Pose::translation(1.0, 0.0, 0.0),
        link: LinkInertia::point(1.0, Vec3::new(0.5, 0.0, 0.0)),
        spring: None,
        limits: None,
    };
    f(&mut j);
    ChainSpec {
        name: "hostile".into(),
        joints: vec![j],
        gravity: Vec3::new(0.0, -9.81, 0.0),
        tip: Vec3::zeros(),
    }
}

#[test]
fn models_and_loading() {
    // Chain construction.
    refused("no joints", || {
        let mut s = spec(|_| {});
        s.joints.clear();
        Chain::new(s)
    });
    refused("65 joints", || {
        let mut s = spec(|_| {});
        s.joints = vec![s.joints[0].clone(); 65];
        Chain::new(s)
    });
    for (what, f) in [
        (
            "NaN mass",
            Box::new(|j: &mut JointSpec| j.link.mass = NAN) as Box<dyn Fn(&mut JointSpec)>,
        ),
        ("infinite mass", Box::new(|j| j.link.mass = INF)),
        ("negative mass", Box::new(|j| j.link.mass = -1.0)),
        ("zero mass", Box::new(|j| j.link.mass = 0.0)),
        ("NaN centre of mass", Box::new(|j| j.link.com.x = NAN)),
        ("zero axis", Box::new(|j| j.axis = Vec3::zeros())),
        ("NaN axis", Box::new(|j| j.axis.y = NAN)),
        (
            "NaN origin",
            Box::new(|j| j.origin = Pose::translation(NAN, 0.0, 0.0)),
        ),
        (
            "NaN offset",
            Box::new(|j| j.link_offset = Pose::translation(0.0, INF, 0.0)),
        ),
        (
            "NaN spring",
            Box::new(|j| {
                j.spring = Some(Spring {
                    stiffness: NAN,
                    rest: 0.0,
                })
            }),
        ),
        (
            "negative spring",
            Box::new(|j| {
                j.spring = Some(Spring {
                    stiffness: -1.0,
                    rest: 0.0,
                })
            }),
        ),
        (
            "NaN limits",
            Box::new(|j| {
                j.limits = Some(Limits {
                    lower: NAN,
                    upper: 1.0,
                })
            }),
        ),
        (
            "reversed limits",
            Box::new(|j| {
                j.limits = Some(Limits {
                    lower: 1.0,
                    upper: 0.0,
                })
            }),
        ),
        (
            "NaN inertia",
            Box::new(|j| j.link.inertia = Some(nalgebra_matrix(NAN))),
        ),
        (
            "unphysical inertia",
            Box::new(|j| j.link.inertia = Some(nalgebra_matrix(-1.0))),
        ),
    ] {
        refused(what, || Chain::new(spec(|j| f(j))));
    }
    refused("huge mass", || Chain::new(spec(|j| j.link.mass = HUGE)));
    refused("huge link", || {
        Chain::new(spec(|j| j.link_offset = Pose::translation(HUGE, 0.0, 0.0)))
    });
    refused("huge gravity", || {
        let mut s = spec(|_| {});
        s.gravity = Vec3::new(HUGE, HUGE, HUGE);
        Chain::new(s)
    });
    refused("NaN gravity", || {
        let mut s = spec(|_| {});
        s.gravity.x = NAN;
        Chain::new(s)
    });
    refused("infinite tip", || {
        let mut s = spec(|_| {});
        s.tip.z = -INF;
        Chain::new(s)
    });
    refused("NaN D-H row", || {
        let row = DhLink::revolute(
            DhParams {
                a: NAN,
                ..Default::default()
            },
            1.0,
            Vec3::zeros(),
        );
        Chain::from_dh(
            "nan",
            DhConvention::Standard,
            vec![row],
            Vec3::zeros(),
            Vec3::zeros(),
        )
    });
    refused("empty D-H table", || {
        Chain::from_dh(
            "empty",
            DhConvention::Modified,
            vec![],
            Vec3::zeros(),
            Vec3::zeros(),
        )
    });

    let arm = embedded::load("paper-planar").unwrap();
    // Joint numbers and indices.
    assert!(no_panic("joint 99", || arm.joint(JointIndex::new(99))).is_none());
    refused("joint number 0", || arm.joint_number(0));
    refused("joint number 4", || arm.joint_number(4));
    refused("joint number huge", || arm.joint_number(usize::MAX));
    refused("check_joint 3", || arm.check_joint(JointIndex::new(3)));
    assert!(
        JointIndex::from_number(0, 3).is_none() && JointIndex::from_number(usize::MAX, 3).is_none()
    );
    // Configurations.
    for q in [
        vec![],
        vec![0.0; 2],
        vec![0.0; 4],
        vec![NAN, 0.0, 0.0],
        vec![0.0, INF, 0.0],
    ] {
        refused("check_configuration", || arm.check_configuration(&q));
        refused("tip_position", || arm.tip_position(&q));
        refused("wrap_configuration", || arm.wrap_configuration(&q));
        assert!(!no_panic("within_limits", || arm.within_limits(&q)));
    }
    assert!(
        no_panic("distance of mismatched sizes", || arm
            .configuration_distance(&[0.0], &[0.0; 3]))
        .is_infinite()
    );
    assert!(!no_panic("same of mismatched sizes", || arm
        .same_configuration(&[], &[0.0; 3], 1.0)));
    refused("NaN gravity override", || {
        arm.clone().with_gravity(Vec3::new(NAN, 0.0, 0.0))
    });
    // Limits never panic, even reversed ones built by hand.
    let reversed = Limits {
        lower: 1.0,
        upper: -1.0,
    };
    no_panic("clamp with reversed limits", || reversed.clamp(0.0));
    no_panic("clamp NaN", || {
        Limits {
            lower: -1.0,
            upper: 1.0,
        }
        .clamp(NAN)
    });
    assert!(
        !Limits {
            lower: -1.0,
            upper: 1.0
        }
        .contains(NAN)
    );
    // Kinematics.
    let mut kin = freeswing::model::Kinematics::new(&arm);
    refused("kinematics update short", || kin.update(&[0.0]));
    refused("kinematics update NaN", || kin.update(&[0.0, NAN, 0.0]));
    refused("dJ/dq of joint 9", || {
        kin.jacobian_derivative(JointIndex::new(9), freeswing::JacobianRows::Full)
    });
    assert!(kin.axis(JointIndex::new(3)).is_none());
    assert!(kin.com(JointIndex::new(3)).is_none());
    assert!(kin.joint_origin(JointIndex::new(3)).is_none());
    assert!(kin.link_pose(JointIndex::new(3)).is_none());
    // Failures.
    refused("failure of joint 4", || {
        Failure::new(&arm, JointIndex::new(3))
    });
    refused("failure number 0", || Failure::from_number(&arm, 0));
    for bound in [NAN, INF, -1.0, -0.0 - 1e-300] {
        refused("torque bound", || {
            Failure::from_number(&arm, 1)
                .unwrap()
                .with_torque_bound(bound)
        });
    }
    // Loading.
    refused("empty arm text", || parse_arm("", "empty"));
    refused("binary arm text", || parse_arm("\u{0}\u{1}[[[", "binary"));
    refused("missing arm file", || {
        load_arm_file(Path::new("/no/such/arm.toml"))
    });
    refused("empty URDF", || {
        parse_urdf("", "empty", &UrdfOptions::default())
    });
    refused("missing URDF", || {
        load_urdf_file(Path::new("/no/such.urdf"), &UrdfOptions::default())
    });
    refused("load empty name", || load("", &LoadOptions::default()));
    refused("load unknown name", || {
        load("no-such-arm", &LoadOptions::default())
    });
    refused("load a directory", || load("/", &LoadOptions::default()));
    refused("tip for a TOML arm", || {
        load(
            "paper-planar",
            &LoadOptions {
                tip: Some("x".into()),
                ..Default::default()
            },
        )
    });
    refused("NaN gravity at load", || {
        load(
            "paper-planar",
            &LoadOptions {
                gravity: Some(Vec3::new(0.0, NAN, 0.0)),
                ..Default::default()
            },
        )
    });
    refused("unknown embedded arm", || embedded::load("x"));
    for t in ["", "nan", "inf deg", "pi/0", "1e400"] {
        assert!(parse_angle(t).is_none(), "{t}");
    }
}

fn nalgebra_matrix(v: f64) -> freeswing::nalgebra::Matrix3<f64> {
    freeswing::nalgebra::Matrix3::from_diagonal_element(v)
}

#[test]
fn gravity_workspaces() {
    let arm = embedded::load("paper-spatial").unwrap();
    let mut ws = GravityWorkspace::new(&arm);
    refused("update short", || ws.update(&[0.0; 3]));
    refused("update long", || ws.update(&[0.0; 5]));
    refused("update NaN", || ws.update(&[NAN, 0.0, 0.0, 0.0]));
    let k = JointIndex::new(4);
    refused("tau of joint 5", || ws.tau(k));
    refused("stability of joint 5", || ws.stability(k));
    refused("hessian of joint 5", || ws.g_hessian(k));
    refused("tau gradient of joint 5", || ws.tau_gradient(k));
    refused("composite mass of joint 5", || ws.composite_mass(k));
    refused("first moment of joint 5", || ws.first_moment(k));
    refused("stiffness of joint 5", || ws.stiffness(k));
    let mut wrong = freeswing::nalgebra::DMatrix::zeros(1, 9);
    no_panic("gradient into a wrong-sized matrix", || {
        ws.g_gradient_into(&mut wrong)
    });
    assert_eq!(wrong.shape(), (4, 4));
    let mut rec = GravityTorques::new(&arm);
    refused("recursion short", || rec.torques(&[0.0]).map(|g| g.len()));
    refused("recursion infinite", || {
        rec.torques(&[0.0, INF, 0.0, 0.0]).map(|g| g.len())
    });
    let failure = Failure::from_number(&arm, 1).unwrap();
    let mut fw = FailureWorkspace::new(&failure);
    refused("failure workspace NaN", || fw.update(&[0.0, 0.0, NAN, 0.0]));
    // Joint values beyond the model's magnitude bound are refused; large ones within it are
    // angles like any other.
    refused("failure workspace huge", || {
        fw.update(&[HUGE, 0.0, 0.0, 0.0])
    });
    fw.update(&[1e50, -1e50, 1e15, 0.0]).unwrap();
    assert!(fw.tau().is_finite() && fw.boundary_specifier().unwrap().is_finite());
    // Too few joints for the specifier.
    let one = Chain::new(spec(|j| j.axis = Vec3::x())).unwrap();
    let f1 = Failure::from_number(&one, 1).unwrap();
    let mut w1 = FailureWorkspace::new(&f1);
    refused("specifier of a one-joint spatial arm", || {
        w1.boundary_specifier()
    });
    refused("singular triplet of a one-joint spatial arm", || {
        w1.smallest_singular_triplet().map(|t| t.sigma)
    });
}

#[test]
fn polynomials_and_the_planar_method() {
    assert!(Poly::new(&[1.0; 10]).is_none());
    assert!(Poly::from_roots(&[0.5; 9]).is_none());
    let five = Poly::new(&[1.0; 6]).unwrap();
    refused("product of degree 10", || five.checked_mul(&five));
    let mut p = Poly::ZERO;
    refused("coefficient 9", || p.set_coefficient(9, 1.0));
    refused("coefficient huge index", || {
        p.set_coefficient(usize::MAX, 1.0)
    });
    let q = Poly::quadratic(-0.25, 0.0, 1.0);
    refused("roots of zero", || real_roots(&Poly::ZERO, -1.0..=1.0));
    refused("reversed interval", || real_roots(&q, 1.0..=-1.0));
    refused("NaN interval", || real_roots(&q, NAN..=1.0));
    refused("infinite interval", || real_roots(&q, -INF..=INF));
    refused("NaN coefficient", || {
        real_roots(&Poly::new(&[NAN, 1.0]).unwrap(), -1.0..=1.0)
    });
    refused("infinite coefficient", || {
        real_roots(&Poly::new(&[INF, 1.0]).unwrap(), -1.0..=1.0)
    });
    refused("NaN tolerance", || {
        real_roots_with_tolerance(&q, -1.0..=1.0, NAN)
    });
    refused("negative tolerance", || {
        real_roots_with_tolerance(&q, -1.0..=1.0, -1.0)
    });
    refused("NaN bound", || {
        real_roots_with_bound(&q, &Poly::constant(NAN), -1.0..=1.0, 1e-12)
    });
    // Tiny and huge coefficients are polynomials like any other.
    let tiny = Poly::quadratic(-0.25e-310, 0.0, 1e-310);
    assert_eq!(real_roots(&tiny, -1.0..=1.0).unwrap().len(), 2);
    let huge = Poly::quadratic(-0.25 * HUGE, 0.0, HUGE);
    assert_eq!(real_roots(&huge, -1.0..=1.0).unwrap().len(), 2);

    let spatial = embedded::load("paper-spatial").unwrap();
    refused("planar arm from a spatial one", || {
        PlanarArm::from_chain(&spatial)
    });
    let arm = embedded::load("paper-planar").unwrap();
    let planar = PlanarArm::from_chain(&arm).unwrap();
    refused("pseudomasses of joint 4", || {
        planar.pseudomasses(JointIndex::new(3))
    });
    let partial = Failure::from_number(&arm, 2)
        .unwrap()
        .with_torque_bound(1.0)
        .unwrap();
    refused("polynomial method of a partial failure", || {
        PlanarFailure::new(&partial)
    });
    let spring = embedded::load("paper-planar-spring").unwrap();
    refused("polynomial method with a spring", || {
        PlanarFailure::new(&Failure::from_number(&spring, 2).unwrap())
    });
    let method = PlanarFailure::new(&Failure::from_number(&arm, 2).unwrap()).unwrap();
    for p in [[NAN, 0.0], [0.0, INF], [-INF, NAN]] {
        refused("solve at a non-finite point", || method.solve(p));
        refused("count at a non-finite point", || method.count(p));
        refused("polynomial at a non-finite point", || method.polynomial(p));
    }
    // A huge finite point is out of reach: no solutions, no error.
    assert_eq!(method.count([HUGE, HUGE]).unwrap().all, 0);
}

#[test]
fn tracer_and_solver() {
    let spatial = embedded::load("paper-spatial").unwrap();
    let planar_arm = embedded::load("paper-planar").unwrap();
    let fs = Failure::from_number(&spatial, 1).unwrap();
    let fp = Failure::from_number(&planar_arm, 2).unwrap();
    let z1 = Plane::new(Vec3::z(), 1.0).unwrap();
    // Planes.
    refused("zero normal", || Plane::new(Vec3::zeros(), 1.0));
    refused("NaN normal", || Plane::new(Vec3::new(NAN, 0.0, 1.0), 1.0));
    refused("infinite offset", || Plane::new(Vec3::z(), INF));
    refused("huge normal overflowing its length", || {
        Plane::new(Vec3::new(HUGE, HUGE, HUGE), 1.0)
    });
    for s in [
        "", "z=", "w=1", "z=nan", "1,2,3", "0,0,0,1", "a,b,c,d", "z=inf",
    ] {
        refused(s, || s.parse::<Plane>());
    }
    // Slices.
    refused("spatial arm without a slice", || {
        trace(&fs, None, &TraceOptions::default())
    });
    refused("planar arm with a slice", || {
        trace(&fp, Some(z1), &TraceOptions::default())
    });
    // Options.
    let bad = [
        TraceOptions {
            starts: 0,
            ..Default::default()
        },
        TraceOptions {
            starts: usize::MAX,
            ..Default::default()
        },
        TraceOptions {
            max_steps: 0,
            ..Default::default()
        },
        TraceOptions {
            max_steps: usize::MAX,
            ..Default::default()
        },
        TraceOptions {
            max_step: NAN,
            ..Default::default()
        },
        TraceOptions {
            max_step: 0.0,
            ..Default::default()
        },
        TraceOptions {
            max_tip_step: -1.0,
            ..Default::default()
        },
        TraceOptions {
            max_tip_step: INF,
            ..Default::default()
        },
        TraceOptions {
            kinds: vec![],
            ..Default::default()
        },
    ];
    for o in &bad {
        refused("trace options", || trace(&fp, None, o));
    }
    // The solver.
    for p in [
        vec![],
        vec![0.9],
        vec![0.9, -2.6],
        vec![0.0; 4],
        vec![0.9, NAN, 1.0],
        vec![INF, 0.0, 0.0],
    ] {
        refused("solve at a bad point", || {
            solve_zero_torque(&fs, &p, &SolveOptions::default())
        });
    }
    for o in [
        SolveOptions {
            starts: 0,
            ..Default::default()
        },
        SolveOptions {
            starts: usize::MAX,
            ..Default::default()
        },
        SolveOptions {
            max_iterations: 0,
            ..Default::default()
        },
        SolveOptions {
            max_iterations: usize::MAX,
            ..Default::default()
        },
    ] {
        refused("solve options", || {
            solve_zero_torque(&fs, &[0.9, -2.6, 1.0], &o)
        });
    }
    // A huge finite point is refused by name, beyond the magnitude bound; a far point within
    // it is solved: nothing reaches it, and the solver ends.
    let few = SolveOptions {
        starts: 5,
        ..Default::default()
    };
    let bound = match solve_zero_torque(&fs, &[HUGE, HUGE, HUGE], &few) {
        Err(freeswing::rests::RestsError::PointTooFar { bound, .. }) => bound,
        other => panic!("a point at 1e308 was not refused as too far: {other:?}"),
    };
    // The bound it names is the one it keeps: just beyond is refused, within is solved.
    assert!(bound.is_finite() && bound < 1e12, "{bound}");
    assert!(matches!(
        solve_zero_torque(&fs, &[1.01 * bound, 0.0, 0.0], &few),
        Err(freeswing::rests::RestsError::PointTooFar { .. })
    ));
    let far = solve_zero_torque(&fs, &[0.5 * bound, 0.0, 0.0], &few).unwrap();
    assert!(far.solutions.is_empty());
    // Continuation.
    let q = [0.1, 0.2, 0.3, 0.4];
    let (a, b) = ([0.9, -2.6, 1.0], [1.0, -2.5, 1.0]);
    let seg = |from: &'static [f64], to: &'static [f64], steps| Segment { from, to, steps };
    refused("continue from a short point", || {
        continue_solution(
            &fs,
            freeswing::Level::Free,
            &q,
            &seg(&[0.9], &[1.0, -2.5, 1.0], 10),
        )
    });
    refused("continue to a NaN point", || {
        continue_solution(
            &fs,
            freeswing::Level::Free,
            &q,
            &seg(&[0.9, -2.6, 1.0], &[NAN, 0.0, 1.0], 10),
        )
    });
    refused("continue a NaN configuration", || {
        continue_solution(
            &fs,
            freeswing::Level::Free,
            &[NAN; 4],
            &Segment {
                from: &a,
                to: &b,
                steps: 10,
            },
        )
    });
    refused("continue a short configuration", || {
        continue_solution(
            &fs,
            freeswing::Level::Free,
            &[0.0; 2],
            &Segment {
                from: &a,
                to: &b,
                steps: 10,
            },
        )
    });
    refused("continue in too many steps", || {
        continue_solution(
            &fs,
            freeswing::Level::Free,
            &q,
            &Segment {
                from: &a,
                to: &b,
                steps: usize::MAX,
            },
        )
    });
}

#[test]
fn maps_regions_and_arrangements() {
    // Grids.
    refused("grid of 0", || Grid::new(0, [0.0, 1.0, 0.0, 1.0]));
    refused("grid too large", || {
        Grid::new(usize::MAX, [0.0, 1.0, 0.0, 1.0])
    });
    refused("grid of NaN extent", || Grid::new(4, [0.0, NAN, 0.0, 1.0]));
    refused("grid of empty extent", || {
        Grid::new(4, [1.0, 1.0, 0.0, 1.0])
    });
    refused("grid of infinite extent", || {
        Grid::new(4, [-INF, INF, 0.0, 1.0])
    });
    refused("grid around a NaN reach", || Grid::around_reach(4, NAN));
    refused("grid around an overflowing reach", || {
        Grid::around_reach(4, HUGE * 10.0)
    });
    let g = Grid::new(4, [0.0, 1.0, 0.0, 1.0]).unwrap();
    assert!(g.cell_of(NAN, 0.5).is_none() && g.cell_of(INF, 0.5).is_none());
    // Arrangements.
    assert!(!no_panic("inside nothing", || inside(&[], [0.0, 0.0])));
    assert!(!no_panic("inside a NaN point", || inside(
        &[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
        [NAN, 0.1]
    )));
    assert_eq!(no_panic("area of nothing", || signed_area(&[])), 0.0);
    no_panic("distance to a point segment", || {
        point_segment_distance([0.0, 0.0], [1.0, 1.0], [1.0, 1.0])
    });
    let sq = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    for tol in [0.0, -1.0, NAN, INF, 1e-320] {
        refused("arrangement tolerance", || {
            faces(&[(sq.clone(), true)], tol)
        });
    }
    refused("arrangement NaN point", || {
        faces(&[(vec![[0.0, 0.0], [NAN, 1.0]], false)], 1e-9)
    });
    refused("arrangement infinite point", || {
        faces(&[(vec![[0.0, 0.0], [INF, 1.0]], false)], 1e-9)
    });
    assert!(faces(&[], 1e-9).unwrap().is_empty());
    // Point solves and classification.
    let arm = embedded::load("paper-planar").unwrap();
    let f2 = Failure::from_number(&arm, 2).unwrap();
    let solver = PointSolver::new(&f2, MethodChoice::Automatic, SolveOptions::default());
    refused("point solve with three coordinates", || {
        solver.solve(&[0.0, 0.0, 0.0])
    });
    refused("point solve at NaN", || solver.solve(&[NAN, 0.0]));
    let numeric = PointSolver::new(
        &f2,
        MethodChoice::Numeric,
        SolveOptions {
            starts: 0,
            ..Default::default()
        },
    );
    refused("numeric point solve without starts", || {
        numeric.solve(&[0.5, 0.5])
    });
    let t = trace(
        &f2,
        None,
        &TraceOptions {
            starts: 4,
            ..Default::default()
        },
    )
    .unwrap();
    let f1 = Failure::from_number(&arm, 1).unwrap();
    refused("classify another failure's trace", || {
        classify(&f1, &t, &RegionOptions::default())
    });
    refused("classify without curve kinds", || {
        classify(
            &f2,
            &t,
            &RegionOptions {
                kinds: vec![],
                ..Default::default()
            },
        )
    });
    refused("classify without starts", || {
        classify(
            &f2,
            &t,
            &RegionOptions {
                starts: 0,
                ..Default::default()
            },
        )
    });
}

#[test]
fn facade_and_pictures() {
    let spatial = embedded::load("paper-spatial").unwrap();
    let arm = embedded::load("paper-planar").unwrap();
    let fs = Failure::from_number(&spatial, 1).unwrap();
    let f2 = Failure::from_number(&arm, 2).unwrap();
    refused("map of a spatial arm", || {
        map(&fs, &MapOptions::default(), &|_, _| {})
    });
    refused("map of no cells", || {
        map(
            &f2,
            &MapOptions {
                cells: 0,
                extent: None,
            },
            &|_, _| {},
        )
    });
    refused("map of too many cells", || {
        map(
            &f2,
            &MapOptions {
                cells: usize::MAX,
                extent: None,
            },
            &|_, _| {},
        )
    });
    refused("map of a NaN extent", || {
        map(
            &f2,
            &MapOptions {
                cells: 4,
                extent: Some([NAN, 1.0, 0.0, 1.0]),
            },
            &|_, _| {},
        )
    });
    refused("regions of a spatial arm without a slice", || {
        regions_of(&fs, None, &RegionsOptions::default(), &|_, _, _| {})
    });
    refused("solve at NaN", || {
        solve_at(
            &f2,
            &[NAN, 0.0],
            MethodChoice::Automatic,
            &SolveOptions::default(),
        )
    });
    refused("solve with a wrong dimension", || {
        solve_at(
            &fs,
            &[0.0, 0.0],
            MethodChoice::Automatic,
            &SolveOptions::default(),
        )
    });
    // Pictures.
    let dir = std::env::temp_dir();
    refused("picture as .txt", || {
        Scene::new(10, 10).write(&dir.join("freeswing-hostile.txt"))
    });
    refused("picture into a missing folder", || {
        Scene::new(10, 10).write(Path::new("/no/such/folder/x.svg"))
    });
    refused("empty PNG", || Scene::new(0, 0).to_png());
    refused("enormous PNG", || Scene::new(u32::MAX, u32::MAX).to_png());
    refused("arm poses of the wrong size", || {
        arms_scene(&arm, &[vec![0.0; 2]], &Marks::default(), View::Top, "x")
    });
    refused("arm poses with NaN", || {
        arms_scene(&arm, &[vec![NAN; 3]], &Marks::default(), View::Top, "x")
    });
}

#[test]
fn limits_and_stops() {
    let arm = embedded::load("paper-planar-limited").unwrap();
    let f = Failure::from_number(&arm, 2).unwrap();
    // Limits.
    refused("NaN limits", || {
        arm.clone().with_limits(
            JointIndex::new(0),
            Some(Limits {
                lower: NAN,
                upper: 1.0,
            }),
        )
    });
    refused("reversed limits", || {
        arm.clone().with_limits(
            JointIndex::new(0),
            Some(Limits {
                lower: 1.0,
                upper: -1.0,
            }),
        )
    });
    refused("huge limits", || {
        arm.clone().with_limits(
            JointIndex::new(0),
            Some(Limits {
                lower: -HUGE,
                upper: 0.0,
            }),
        )
    });
    refused("limits on a joint of another chain", || {
        arm.clone().with_limits(JointIndex::new(9), None)
    });
    let l = Limits {
        lower: -1.0,
        upper: 1.0,
    };
    for v in [NAN, INF, -INF, HUGE] {
        assert!(no_panic("representative", || l.representative(v, true, false)).is_none());
        assert!(no_panic("representative", || l.representative(v, false, true)).is_none());
    }
    // Placing and stops.
    assert!(!no_panic("place short", || f
        .place(&mut [0.0], freeswing::RestKind::Free)));
    assert!(!no_panic("place NaN", || f
        .place(&mut [NAN, 0.0, 0.0], freeswing::RestKind::LowerStop)));
    assert!(no_panic("stop_at empty", || f.stop_at(&[])).is_none());
    assert!(no_panic("stop_at NaN", || f.stop_at(&[0.0, NAN, 0.0])).is_none());
    // Continuing a stop rest.
    let (a, b) = ([1.4, -1.0], [1.5, -1.0]);
    let seg = Segment {
        from: &a,
        to: &b,
        steps: 10,
    };
    let q = [0.78, -std::f64::consts::FRAC_PI_2, -0.78];
    refused("continue a free rest as a stop rest", || {
        freeswing::rests::continue_stop_rest(&f, freeswing::RestKind::Free, &q, &seg)
    });
    refused("continue a stop rest of a failure without stops", || {
        let plain = embedded::load("paper-planar").unwrap();
        let pf = Failure::from_number(&plain, 2).unwrap();
        freeswing::rests::continue_stop_rest(&pf, freeswing::RestKind::LowerStop, &q, &seg)
            .map(|_| ())
    });
    refused("continue a NaN stop rest", || {
        freeswing::rests::continue_stop_rest(&f, freeswing::RestKind::LowerStop, &[NAN; 3], &seg)
    });
    refused("continue a short stop rest", || {
        freeswing::rests::continue_stop_rest(&f, freeswing::RestKind::LowerStop, &[0.0], &seg)
    });
    // Numeric maps of arms that cannot be mapped.
    let spatial = embedded::load("paper-spatial").unwrap();
    let fs = Failure::from_number(&spatial, 1).unwrap();
    let solver = PointSolver::new(&fs, MethodChoice::Numeric, SolveOptions::default());
    refused("numeric map of a spatial arm", || {
        freeswing::regions::numeric_map(
            &solver,
            Grid::new(4, [0.0, 1.0, 0.0, 1.0]).unwrap(),
            &|_, _| {},
        )
    });
}
