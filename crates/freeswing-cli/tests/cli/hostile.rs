//! Hostile input on the command line: every case ends quickly with exit code 2 and a message
//! that names the problem, or with a bounded answer; nothing is left half written.

use crate::common::{fixture, freeswing, tmp};
use std::io::Write;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// Runs the binary with a deadline: a hang fails the test instead of stalling the suite.
fn within(seconds: u64, args: &[&str]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_freeswing"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(seconds) {
            let _ = child.kill();
            panic!("{args:?} ran for more than {seconds} s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// Exit code 2 with `needle` in the message.
fn refused(out: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "{needle:?} not in {err}");
}

#[test]
fn files_that_are_not_regular_are_refused_without_reading_them() {
    let fifo = tmp("hostile", "arm.toml");
    let _ = std::fs::remove_file(&fifo);
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    refused(
        &within(10, &["info", fifo.to_str().unwrap()]),
        "not a regular file",
    );
    let fifo_urdf = tmp("hostile", "arm.urdf");
    let _ = std::fs::remove_file(&fifo_urdf);
    assert!(
        Command::new("mkfifo")
            .arg(&fifo_urdf)
            .status()
            .unwrap()
            .success()
    );
    refused(
        &within(10, &["info", fifo_urdf.to_str().unwrap()]),
        "not a regular file",
    );
    for dev in ["/dev/zero", "/dev/urandom"] {
        refused(&within(10, &["info", dev]), "not a regular file");
    }
    let xacro = tmp("hostile", "robot.urdf.xacro");
    std::fs::write(&xacro, "<robot name=\"x\"/>").unwrap();
    refused(
        &within(10, &["info", xacro.to_str().unwrap()]),
        "expand it first",
    );
    // A loop of symbolic links is named as one, for both kinds of arm file.
    for ext in ["urdf", "toml"] {
        let (a, b) = (
            tmp("hostile", &format!("loop-a.{ext}")),
            tmp("hostile", &format!("loop-b.{ext}")),
        );
        let _ = (std::fs::remove_file(&a), std::fs::remove_file(&b));
        std::os::unix::fs::symlink(&b, &a).unwrap();
        std::os::unix::fs::symlink(&a, &b).unwrap();
        refused(
            &within(10, &["info", a.to_str().unwrap()]),
            "loop of symbolic links",
        );
    }
    // A missing URDF with --tip is a missing file, not a misplaced option.
    refused(
        &within(10, &["info", "/no/such/robot.urdf", "--tip", "tool0"]),
        "cannot read the file",
    );
}

/// A URDF of `n` links: a chain of `movable` revolute joints from the base, the rest fixed
/// leaves on the base.
fn big_urdf(n: usize, movable: usize) -> String {
    let mut s = String::from("<robot name=\"big\"><link name=\"base\"/>\n");
    for i in 0..n {
        let parent = if i < movable && i > 0 {
            format!("l{}", i - 1)
        } else {
            "base".into()
        };
        let (kind, limit) = if i < movable {
            (
                "revolute",
                "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>",
            )
        } else {
            ("fixed", "")
        };
        s.push_str(&format!(
            "<link name=\"l{i}\"><inertial><mass value=\"0.1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\
             <joint name=\"j{i}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"l{i}\"/><origin xyz=\"0.1 0 0\"/><axis xyz=\"0 0 1\"/>{limit}</joint>\n"
        ));
    }
    s.push_str("</robot>\n");
    s
}

#[test]
fn large_urdf_files_load_in_linear_time_and_long_chains_are_refused() {
    // 40,000 links (12 MB, under the 16 MiB cap): a quadratic walk took minutes here.
    let wide = tmp("hostile", "wide.urdf");
    std::fs::write(&wide, big_urdf(40_000, 6)).unwrap();
    let out = within(60, &["info", wide.to_str().unwrap(), "--tip", "l5"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("joints     6"));
    // Without a tip, the list of 39,995 leaves is cut short.
    let out = within(60, &["info", wide.to_str().unwrap()]);
    refused(&out, "more");
    assert!(
        out.stderr.len() < 2000,
        "{} bytes of error",
        out.stderr.len()
    );
    // A chain of 100 movable joints is refused before the tree is walked.
    let deep = tmp("hostile", "deep.urdf");
    std::fs::write(&deep, big_urdf(100, 100)).unwrap();
    refused(
        &within(30, &["info", deep.to_str().unwrap(), "--tip", "l99"]),
        "more than 64 movable joints",
    );
}

#[test]
fn sizes_are_bounded_and_zero_is_refused() {
    for args in [
        &[
            "solve",
            "paper-spatial",
            "--failed-joint",
            "1",
            "--at",
            "0.9,-2.6,1",
            "--starts",
            "0",
        ][..],
        &[
            "solve",
            "paper-spatial",
            "--failed-joint",
            "1",
            "--at",
            "0.9,-2.6,1",
            "--starts",
            "1000000000",
        ],
        &[
            "trace",
            "paper-planar",
            "--failed-joint",
            "2",
            "--starts",
            "0",
        ],
        &[
            "trace",
            "paper-planar",
            "--failed-joint",
            "2",
            "--starts",
            "1000000000",
        ],
        &[
            "regions",
            "paper-planar",
            "--failed-joint",
            "2",
            "--trace-starts",
            "0",
        ],
        &[
            "regions",
            "paper-spatial",
            "--failed-joint",
            "1",
            "--plane",
            "z=1",
            "--starts",
            "0",
        ],
    ] {
        refused(&within(20, args), "starts");
    }
    for args in [
        &[
            "trace",
            "paper-planar",
            "--failed-joint",
            "2",
            "--aimed",
            "1000000",
        ][..],
        &[
            "regions",
            "paper-planar",
            "--failed-joint",
            "2",
            "--aimed",
            "1000000",
        ],
    ] {
        refused(&within(20, args), "extreme directions");
    }
    refused(
        &within(
            10,
            &[
                "map",
                "paper-planar",
                "--failed-joint",
                "2",
                "--grid",
                "20000",
            ],
        ),
        "4000",
    );
    refused(
        &within(
            10,
            &["map", "paper-planar", "--failed-joint", "2", "--grid", "0"],
        ),
        "at least one cell",
    );
}

#[test]
fn numbers_that_would_overflow_are_refused_with_the_field_named() {
    refused(
        &within(
            10,
            &[
                "torque",
                "paper-planar",
                "--q",
                "0,0,0",
                "--gravity",
                "1e308,1e308,1e308",
            ],
        ),
        "`gravity`",
    );
    refused(
        &within(10, &["torque", "paper-planar", "--q", "1e308,0,0"]),
        "joint 1",
    );
    let text = std::fs::read_to_string(format!(
        "{}/../freeswing-model/arms/paper-planar.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let heavy = tmp("hostile", "heavy.toml");
    std::fs::write(&heavy, text.replacen("mass = 1.0", "mass = 1e308", 1)).unwrap();
    refused(&within(10, &["info", heavy.to_str().unwrap()]), "`mass`");
    let long = tmp("hostile", "long.toml");
    std::fs::write(&long, text.replacen("a = 1.0", "a = 1e308", 1)).unwrap();
    let out = within(10, &["info", long.to_str().unwrap()]);
    refused(&out, "too large");
    assert!(!String::from_utf8_lossy(&out.stderr).contains("zero length"));
    // An extent whose width overflows names the option, not a point at infinity.
    let png = tmp("hostile", "huge-extent.png");
    let out = within(
        10,
        &[
            "map",
            "paper-planar",
            "--failed-joint",
            "2",
            "--extent",
            "-1e308,1e308,-1e308,1e308",
            "--out",
            png.to_str().unwrap(),
        ],
    );
    refused(&out, "--extent");
    assert!(!String::from_utf8_lossy(&out.stderr).contains("inf"));
    assert!(!png.exists());
    // A point beyond the magnitude bound is refused as every other number is.
    let out = within(
        10,
        &[
            "solve",
            "paper-spatial",
            "--failed-joint",
            "2",
            "--at",
            "1e308,0,0",
        ],
    );
    refused(&out, "too far out");
    // A plane whose normal is zero says so.
    let out = within(
        10,
        &[
            "trace",
            "paper-spatial",
            "--failed-joint",
            "2",
            "--plane",
            "0,0,0,1",
        ],
    );
    refused(&out, "normal is zero");
}

#[test]
fn nothing_is_left_half_written() {
    let png = tmp("hostile", "good.png");
    let _ = std::fs::remove_file(&png);
    // A bad JSON path is found before the map is computed: no picture either.
    let out = freeswing(&[
        "map",
        "paper-planar",
        "--failed-joint",
        "2",
        "--out",
        png.to_str().unwrap(),
        "--json",
        "/no/such/folder/map.json",
    ]);
    assert_ne!(out.status.code(), Some(0));
    assert!(
        !png.exists(),
        "the picture was written although the JSON could not be"
    );
    // Two outputs to one file.
    let same = tmp("hostile", "same.svg");
    for cmd in [
        &["map", "paper-planar", "--failed-joint", "2"][..],
        &["trace", "paper-planar", "--failed-joint", "2"],
        &["regions", "paper-planar", "--failed-joint", "2"],
    ] {
        let mut args = cmd.to_vec();
        args.extend([
            "--out",
            same.to_str().unwrap(),
            "--json",
            same.to_str().unwrap(),
        ]);
        refused(&freeswing(&args), "same file");
    }
    // A folder or a device is never written over.
    let dir = std::env::temp_dir();
    refused(
        &freeswing(&[
            "map",
            "paper-planar",
            "--failed-joint",
            "2",
            "--json",
            dir.to_str().unwrap(),
        ]),
        "not a regular file",
    );
    refused(
        &freeswing(&["info", "paper-planar", "--json", "/dev/null"]),
        "not a regular file",
    );
    // A good run writes both whole and says so.
    let svg = tmp("hostile", "map.svg");
    let json = tmp("hostile", "map.json");
    let out = freeswing(&[
        "map",
        "paper-planar",
        "--failed-joint",
        "2",
        "--grid",
        "40",
        "--out",
        svg.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains(&format!("wrote {}", svg.display())), "{text}");
    assert!(std::fs::read_to_string(&svg).unwrap().ends_with("</svg>\n"));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    assert_eq!(v["schema"], "freeswing/2");
}

#[test]
fn errors_name_the_right_problem() {
    refused(
        &freeswing(&["map", "paper-spatial", "--failed-joint", "2"]),
        "regions ARM --failed-joint K --plane",
    );
    // Control characters in names are shown, not obeyed, in text and in pictures.
    let arm = tmp("hostile", "bell.toml");
    let mut f = std::fs::File::create(&arm).unwrap();
    write!(
        f,
        "name = \"bell\\u0007\\u001b[31mred\"\nconvention = \"standard\"\ngravity = [0.0, -9.81, 0.0]\ntip = [0.0, 0.0, 0.0]\n[[links]]\njoint = \"revolute\"\ndh = {{ a = 1.0, alpha = 0.0, d = 0.0, theta = 0.0 }}\nmass = 1.0\ncom = [-0.5, 0.0, 0.0]\n"
    )
    .unwrap();
    let out = freeswing(&["info", arm.to_str().unwrap()]);
    assert!(out.status.success());
    assert!(!out.stdout.contains(&0x07) && !out.stdout.contains(&0x1b));
    assert!(String::from_utf8_lossy(&out.stdout).contains("bell\\u{7}"));
    let svg = tmp("hostile", "bell.svg");
    let out = freeswing(&[
        "draw",
        arm.to_str().unwrap(),
        "--q",
        "0",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let picture = std::fs::read(&svg).unwrap();
    assert!(!picture.contains(&0x07) && !picture.contains(&0x1b));
    // A URDF with a torque option typo names the file, line and joint.
    let out = freeswing(&["info", &fixture("urdf/ur5/ur5_robot.urdf"), "--tip", "nope"]);
    refused(&out, "nope");
}

#[test]
fn long_computations_end_with_a_result_or_a_message() {
    // The UR5 in a vertical slice once ran six minutes and took 20 GB (every segment pair of
    // 16 dense curves kept in memory); the paper's spatial arm with joint 2 failed, whose torque
    // vanishes on a whole set, aborted on an 8 GiB allocation.
    let out = within(
        120,
        &[
            "regions",
            &fixture("urdf/ur5/ur5_robot.urdf"),
            "--tip",
            "tool0",
            "--failed-joint",
            "2",
            "--plane",
            "y=0",
        ],
    );
    assert!(
        matches!(out.status.code(), Some(0 | 2)),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = within(
        120,
        &[
            "regions",
            "paper-spatial",
            "--failed-joint",
            "2",
            "--plane",
            "z=1",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A budget ends a classification that would count too many regions, with the count.
    let out = within(
        120,
        &[
            "regions",
            "paper-spatial",
            "--failed-joint",
            "1",
            "--plane",
            "z=1",
            "--max-regions",
            "5",
        ],
    );
    refused(&out, "more than the 5 to be counted");
}

#[test]
fn pictures_label_their_axes_by_the_slice_and_the_view() {
    let svg = tmp("hostile", "panda-y0.svg");
    let out = freeswing(&[
        "trace",
        &fixture("urdf/franka_panda/panda.urdf"),
        "--tip",
        "panda_hand_tcp",
        "--failed-joint",
        "2",
        "--plane",
        "y=0",
        "--starts",
        "4",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.contains(">x [m]<") && text.contains(">z [m]<"),
        "slice y = 0 shows x and z"
    );
    assert!(text.contains("healthy reach"));
    let svg = tmp("hostile", "iiwa.svg");
    let out = freeswing(&[
        "draw",
        &fixture("urdf/kuka_iiwa/model.urdf"),
        "--q",
        "0,0.5,0,-1,0,0.5,0",
        "--failed-joint",
        "4",
        "--at",
        "0.5,0,0.6",
        "--out",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("front view") && text.contains(">z [m]<"));
    for mark in ["centre of mass", "target point", "failed joint 4"] {
        assert!(text.contains(mark), "legend lacks {mark}");
    }
    // A PNG is a real PNG.
    let png = tmp("hostile", "iiwa.png");
    let out = freeswing(&[
        "draw",
        &fixture("urdf/kuka_iiwa/model.urdf"),
        "--q",
        "0,0.5,0,-1,0,0.5,0",
        "--view",
        "side",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
}
