//! Regions as a dict with the keys of `freeswing regions --json` (docs/json.md).

use freeswing::regions::Regions;
use freeswing::{Failure, Plane};
use pyo3::prelude::*;

#[derive(IntoPyObject)]
struct EvidenceOut {
    method: &'static str,
    at_sample: (usize, usize),
    at_second_sample: (usize, usize),
    continued: usize,
    starts: usize,
}

#[derive(IntoPyObject)]
struct RegionOut {
    label: String,
    all: Option<usize>,
    stable: Option<usize>,
    neutral: Option<usize>,
    on_stop: Option<usize>,
    family_dimension: usize,
    reachable: &'static str,
    witness: Option<Vec<f64>>,
    area: f64,
    sample: [f64; 3],
    certain: bool,
    stable_certain: bool,
    neighbours: Vec<String>,
    evidence: EvidenceOut,
}

/// A regions document.
#[derive(IntoPyObject)]
pub(crate) struct RegionsOut {
    arm: String,
    failed_joint: usize,
    plane: Option<[f64; 4]>,
    seconds: f64,
    regions: Vec<RegionOut>,
    equal_neighbours: Vec<(String, String)>,
}

impl RegionsOut {
    /// The document of `r`, counted for `failure` in `plane`.
    pub(crate) fn of(
        failure: &Failure<'_>,
        plane: Option<Plane>,
        r: &Regions,
        seconds: f64,
    ) -> RegionsOut {
        RegionsOut {
            arm: failure.chain().name().into(),
            failed_joint: failure.joint().number(),
            plane: plane.map(|p| p.to_array()),
            seconds,
            regions: r
                .regions
                .iter()
                .map(|g| {
                    let count = |v: usize| (g.family_dimension == 0).then_some(v);
                    RegionOut {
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
                        evidence: EvidenceOut {
                            method: g.evidence.method.as_str(),
                            at_sample: g.evidence.at_sample,
                            at_second_sample: g.evidence.at_second_sample,
                            continued: g.evidence.continued,
                            starts: g.evidence.starts,
                        },
                    }
                })
                .collect(),
            equal_neighbours: r.equal_neighbours.clone(),
        }
    }
}
