//! Results as documents: plain data with the field names of `docs/json.md`, built from the
//! library's values, for the tools that hand them on (the command line writes them as JSON, the
//! Python package returns them as dicts). With the `serde` feature each derives `Serialize`.
//!
//! ```
//! use freeswing::documents::SolveDoc;
//! use freeswing::{Failure, MethodChoice, load, solve_at};
//! let arm = load("paper-planar", &Default::default())?;
//! let failure = Failure::from_number(&arm.chain, 2)?;
//! let found = solve_at(&failure, &[0.41, -1.01], MethodChoice::Automatic, &Default::default())?;
//! let doc = SolveDoc::of(&failure, vec![0.41, -1.01], &found, 5);
//! assert_eq!(doc.n_stable, Some(2));
//! # Ok::<(), freeswing::Error>(())
//! ```
//!
//! Each field means what `docs/json.md` says under its command; the field names are those.

// The fields are documented once, in docs/json.md, with their units and values.
#![allow(missing_docs)]

use freeswing_gravity::Stability;
use freeswing_model::{Failure, LimitPolicy, LoadedArm, Vec3};
use freeswing_regions::Regions;
use freeswing_rests::{Answered, Method, PointSolutions, Rest};
use freeswing_trace::{AtLimit, Curve, Plane, Trace, held_reason};
use freeswing_workspace::FailureDoc;

fn arr3(v: &Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// `freeswing info`: an arm's description.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct InfoDoc {
    pub name: String,
    pub origin: String,
    pub format: &'static str,
    pub convention: Option<&'static str>,
    pub root_link: Option<String>,
    pub tip_link: Option<String>,
    pub branch_values: Vec<(String, f64)>,
    pub dof: usize,
    pub gravity: [f64; 3],
    pub tip: [f64; 3],
    pub total_mass: f64,
    /// Upper bound on the base-to-tip distance; `None` when a prismatic joint is unlimited.
    pub reach: Option<f64>,
    pub joints: Vec<JointDoc>,
    pub warnings: Vec<String>,
}

/// A D-H row.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct DhDoc {
    pub a: f64,
    pub alpha: f64,
    pub d: f64,
    pub theta: f64,
}

/// A fixed transform: translation and roll-pitch-yaw.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct OriginDoc {
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
}

/// A joint's spring.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SpringDoc {
    pub stiffness: f64,
    pub rest: f64,
}

/// One joint of [`InfoDoc`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct JointDoc {
    pub number: usize,
    pub name: Option<String>,
    pub kind: &'static str,
    pub dh: Option<DhDoc>,
    pub origin: OriginDoc,
    pub axis: [f64; 3],
    pub mass: f64,
    pub com: [f64; 3],
    pub spring: Option<SpringDoc>,
    pub limits: Option<[f64; 2]>,
}

impl InfoDoc {
    /// The description of `file`.
    pub fn of(file: &LoadedArm) -> InfoDoc {
        let chain = &file.chain;
        let joints = chain
            .joint_indices()
            .zip(chain.joints())
            .map(|(j, joint)| {
                let (r, p, y) = joint.origin().rotation.euler_angles();
                JointDoc {
                    number: j.number(),
                    name: joint.name().map(str::to_owned),
                    kind: joint.kind().as_str(),
                    dh: file.dh.get(j.get()).copied().flatten().map(|d| DhDoc {
                        a: d.a,
                        alpha: d.alpha,
                        d: d.d,
                        theta: d.theta,
                    }),
                    origin: OriginDoc {
                        xyz: arr3(&joint.origin().translation.vector),
                        rpy: [r, p, y],
                    },
                    axis: arr3(&joint.axis().into_inner()),
                    mass: joint.link().mass,
                    com: arr3(&joint.link().com),
                    spring: joint.spring().map(|s| SpringDoc {
                        stiffness: s.stiffness,
                        rest: s.rest,
                    }),
                    limits: joint.limits().map(|l| [l.lower, l.upper]),
                }
            })
            .collect();
        InfoDoc {
            name: chain.name().into(),
            origin: file.origin.clone(),
            format: file.format.as_str(),
            convention: file.convention.map(|c| c.as_str()),
            root_link: file.urdf.as_ref().map(|u| u.root_link.clone()),
            tip_link: file.urdf.as_ref().map(|u| u.tip_link.clone()),
            branch_values: file
                .urdf
                .as_ref()
                .map(|u| u.branch_values.clone())
                .unwrap_or_default(),
            dof: chain.dof(),
            gravity: arr3(chain.gravity()),
            tip: arr3(chain.tip()),
            total_mass: chain.total_mass(),
            reach: chain.reach(),
            joints,
            warnings: file.notes(),
        }
    }
}

/// One rest of [`SolveDoc`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SolutionDoc {
    pub q: Vec<f64>,
    pub psi: Option<[f64; 3]>,
    pub rest: &'static str,
    pub torque: f64,
    pub stable: bool,
    pub stability: &'static str,
    pub margin: f64,
    pub residual: f64,
    pub within_limits: bool,
    pub multiplicity: usize,
}

impl SolutionDoc {
    fn of(r: &Rest) -> SolutionDoc {
        SolutionDoc {
            q: r.q.clone(),
            psi: r.psi,
            rest: r.rest.as_str(),
            torque: r.torque,
            stable: r.stability == Stability::Stable,
            stability: r.stability.as_str(),
            margin: r.margin,
            residual: r.residual,
            within_limits: r.within_limits,
            multiplicity: r.multiplicity,
        }
    }
}

/// `freeswing solve`: the rests reaching a point (the counts `None` for a family, whose
/// `solutions` are witnesses).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct SolveDoc {
    pub arm: String,
    pub failed_joint: usize,
    pub failure: FailureDoc,
    pub point: Vec<f64>,
    pub method: &'static str,
    pub answered: &'static str,
    pub answered_note: Option<String>,
    pub complete: bool,
    pub paths: Option<usize>,
    pub uncertain_paths: Option<usize>,
    pub boxes: Option<usize>,
    pub starts: Option<usize>,
    pub converged: Option<usize>,
    pub dropped: Option<usize>,
    pub limits: bool,
    pub redundant: Option<bool>,
    pub family: bool,
    pub family_dimension: usize,
    pub reachable: &'static str,
    pub infinite: bool,
    pub n_stable: Option<usize>,
    pub n_neutral: Option<usize>,
    pub n_all: Option<usize>,
    pub n_on_stop: Option<usize>,
    pub solutions: Vec<SolutionDoc>,
}

impl SolveDoc {
    /// The answer `found` at `point` for `failure`, with at most `witnesses` witnesses of a
    /// family.
    pub fn of(
        failure: &Failure<'_>,
        point: Vec<f64>,
        found: &PointSolutions,
        witnesses: usize,
    ) -> SolveDoc {
        let chain = failure.chain();
        let family = found.is_family();
        let count = |v: usize| (!family).then_some(v);
        let shown: Vec<&Rest> = if family {
            found.witnesses(chain, witnesses)
        } else {
            found.rests.iter().collect()
        };
        SolveDoc {
            arm: chain.name().into(),
            failed_joint: failure.joint().number(),
            failure: FailureDoc::of(failure.mode()),
            point,
            method: found.method.as_str(),
            answered: found.answered.as_str(),
            answered_note: (found.answered != Answered::Chosen).then(|| found.answered.to_string()),
            complete: found.complete,
            paths: found.paths.map(|p| p.0),
            uncertain_paths: found.paths.map(|p| p.1),
            boxes: found.boxes,
            starts: found.starts.map(|s| s.0),
            converged: found.starts.map(|s| s.1),
            dropped: found.dropped,
            limits: failure.limit_policy() == LimitPolicy::Respect && failure.has_limits(),
            redundant: (found.method == Method::Numeric).then_some(found.redundant),
            family,
            family_dimension: found.family_dimension,
            reachable: found.reach().as_str(),
            infinite: found.infinite,
            n_stable: count(found.stable_count()),
            n_neutral: count(found.neutral_count()),
            n_all: count(found.count()),
            n_on_stop: count(found.on_stop_count()),
            solutions: shown.into_iter().map(SolutionDoc::of).collect(),
        }
    }
}

/// A point of a traced curve.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PointDoc {
    pub q: Vec<f64>,
    pub tip: [f64; 3],
    pub stable: bool,
}

/// An actuated joint at a limit.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct LimitDoc {
    pub joint: usize,
    pub value: f64,
}

impl LimitDoc {
    fn of(l: &AtLimit) -> LimitDoc {
        LimitDoc {
            joint: l.joint.number(),
            value: l.value,
        }
    }
}

/// How many starts of each origin converged onto a curve.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FoundByDoc {
    pub random: usize,
    pub extremes: usize,
    pub ends: usize,
    pub releases: usize,
    pub fold_crossings: usize,
}

/// One traced curve.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct CurveDoc {
    pub kind: &'static str,
    /// `"free"`, `"lower_stop"` or `"upper_stop"`: how the failed joint rests along the curve.
    pub rest: &'static str,
    /// The torque level of the curve's torque equation; `None` for stop and stop-limit curves.
    pub alpha: Option<f64>,
    /// The first of `at_limits` (kept for readers of freeswing/2 before `at_limits`).
    pub at_limit: Option<LimitDoc>,
    /// The actuated joints held at a limit.
    pub at_limits: Vec<LimitDoc>,
    pub closed: bool,
    pub status: &'static str,
    /// How each end ended.
    pub ends: [&'static str; 2],
    /// At each end where an actuated joint reached a limit: that joint and limit.
    pub end_limits: [Option<LimitDoc>; 2],
    pub starts: usize,
    pub found_by: FoundByDoc,
    pub points: Vec<PointDoc>,
}

impl CurveDoc {
    fn of(c: &Curve) -> CurveDoc {
        CurveDoc {
            kind: c.kind.as_str(),
            rest: c.rest.as_str(),
            alpha: c.torque,
            at_limit: c.at_limits.first().map(LimitDoc::of),
            at_limits: c.at_limits.iter().map(LimitDoc::of).collect(),
            closed: c.closed(),
            status: c.status.as_str(),
            ends: c.ends.map(|e| e.as_str()),
            end_limits: c.end_limits.map(|l| l.as_ref().map(LimitDoc::of)),
            starts: c.starts,
            found_by: FoundByDoc {
                random: c.found_by.random,
                extremes: c.found_by.extremes,
                ends: c.found_by.ends,
                releases: c.found_by.releases,
                fold_crossings: c.found_by.fold_crossings,
            },
            points: c
                .points
                .iter()
                .map(|p| PointDoc {
                    q: p.q.clone(),
                    tip: p.tip,
                    stable: p.stable,
                })
                .collect(),
        }
    }
}

/// A joint the tracer holds, and why (`"inert"` or `"negligible"`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct HeldDoc {
    pub joint: usize,
    pub why: &'static str,
}

/// The joints the tracer holds for `failure`, base first.
pub fn held_joints(failure: &Failure<'_>) -> Vec<HeldDoc> {
    failure
        .chain()
        .joint_indices()
        .filter_map(|j| {
            held_reason(failure, j).map(|why| HeldDoc {
                joint: j.number(),
                why: why.as_str(),
            })
        })
        .collect()
}

/// `freeswing trace`: the curves of a trace.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TraceDoc {
    pub arm: String,
    pub failed_joint: usize,
    pub failure: FailureDoc,
    pub plane: Option<[f64; 4]>,
    pub held_joints: Vec<HeldDoc>,
    pub starts: usize,
    pub seed: u64,
    pub starts_converged: usize,
    pub seconds: f64,
    pub curves: Vec<CurveDoc>,
}

impl TraceDoc {
    /// The document of `t`, traced for `failure` with `starts` random starts of `seed` in
    /// `seconds`.
    pub fn of(
        failure: &Failure<'_>,
        t: &Trace,
        starts: usize,
        seed: u64,
        seconds: f64,
    ) -> TraceDoc {
        TraceDoc {
            arm: failure.chain().name().into(),
            failed_joint: failure.joint().number(),
            failure: FailureDoc::of(failure.mode()),
            plane: t.plane.map(|p| p.to_array()),
            held_joints: held_joints(failure),
            starts,
            seed,
            starts_converged: t.starts_converged,
            seconds,
            curves: t.curves.iter().map(CurveDoc::of).collect(),
        }
    }
}

/// How a region's counts were found.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct EvidenceDoc {
    pub method: &'static str,
    pub at_sample: (usize, usize),
    pub at_second_sample: (usize, usize),
    pub spread_samples: Vec<(usize, usize)>,
    pub continued: usize,
    pub starts: usize,
    pub complete: bool,
}

/// One region of [`RegionsDoc`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RegionDoc {
    pub label: String,
    /// Counts at the sample; `None` when the rests form a family.
    pub all: Option<usize>,
    pub stable: Option<usize>,
    pub neutral: Option<usize>,
    /// Rests on a stop of the failed joint (counted in `all` and `stable`).
    pub on_stop: Option<usize>,
    /// The rests at the sample form a family of this dimension (0: isolated).
    pub family_dimension: usize,
    /// `"stable"`, `"unstable_only"` or `"none_found"`.
    pub reachable: &'static str,
    /// A configuration reaching the sample, stable when there is one.
    pub witness: Option<Vec<f64>>,
    pub area: f64,
    pub sample: [f64; 3],
    pub certain: bool,
    pub stable_certain: bool,
    pub neighbours: Vec<String>,
    pub evidence: EvidenceDoc,
    pub pieces: Vec<PieceDoc>,
}

/// One face of a region: its outer ring and holes, in slice coordinates and in the base frame.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PieceDoc {
    pub boundary: Vec<[f64; 2]>,
    pub holes: Vec<Vec<[f64; 2]>>,
    pub boundary_base: Vec<[f64; 3]>,
    pub holes_base: Vec<Vec<[f64; 3]>>,
}

impl PieceDoc {
    /// The document of `piece`, lifted to the base frame through `plane` (a planar arm's slice
    /// coordinates are x and y, at z = 0).
    pub fn of(piece: &freeswing_regions::Piece, plane: Option<Plane>) -> PieceDoc {
        let base = |ring: &[[f64; 2]]| -> Vec<[f64; 3]> {
            ring.iter()
                .map(|c| match plane {
                    Some(pl) => arr3(&pl.lift(*c)),
                    None => [c[0], c[1], 0.0],
                })
                .collect()
        };
        PieceDoc {
            boundary: piece.boundary.clone(),
            holes: piece.holes.clone(),
            boundary_base: base(&piece.boundary),
            holes_base: piece.holes.iter().map(|h| base(h)).collect(),
        }
    }
}

/// `freeswing regions`: the regions between the curves with their counts.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct RegionsDoc {
    pub arm: String,
    pub failed_joint: usize,
    pub failure: FailureDoc,
    pub plane: Option<[f64; 4]>,
    pub seconds: f64,
    pub regions: Vec<RegionDoc>,
    pub equal_neighbours: Vec<(String, String)>,
}

impl RegionsDoc {
    /// The document of `r`, counted for `failure` in `plane` in `seconds`.
    pub fn of(
        failure: &Failure<'_>,
        plane: Option<Plane>,
        r: &Regions,
        seconds: f64,
    ) -> RegionsDoc {
        RegionsDoc {
            arm: failure.chain().name().into(),
            failed_joint: failure.joint().number(),
            failure: FailureDoc::of(failure.mode()),
            plane: plane.map(|p| p.to_array()),
            seconds,
            regions: r
                .regions
                .iter()
                .map(|g| {
                    let count = |v: usize| (g.family_dimension == 0).then_some(v);
                    RegionDoc {
                        label: g.label.clone(),
                        all: count(g.all),
                        stable: count(g.stable),
                        neutral: count(g.neutral),
                        on_stop: count(g.on_stop),
                        family_dimension: g.family_dimension,
                        reachable: g.reach.as_str(),
                        witness: g.witness.clone(),
                        area: g.area,
                        sample: g.sample,
                        certain: g.certain,
                        stable_certain: g.stable_certain,
                        neighbours: g
                            .neighbours
                            .iter()
                            .map(|&n| r.regions[n].label.clone())
                            .collect(),
                        evidence: EvidenceDoc {
                            method: g.evidence.method.as_str(),
                            at_sample: g.evidence.at_sample,
                            at_second_sample: g.evidence.at_second_sample,
                            spread_samples: g.evidence.spread.clone(),
                            continued: g.evidence.continued,
                            starts: g.evidence.starts,
                            complete: g.evidence.complete,
                        },
                        pieces: g.pieces.iter().map(|pc| PieceDoc::of(pc, plane)).collect(),
                    }
                })
                .collect(),
            equal_neighbours: r.equal_neighbours.clone(),
        }
    }
}
