//! The voxel workspace and the failure-tolerance report as Python objects: dicts whose keys are
//! those of `freeswing workspace --json` and `freeswing report --json` (docs/json.md), with the
//! label grids as NumPy arrays; report parts as dicts too (plain data, so they pickle and travel
//! between processes, as Dask hands them back), and back again for the merge.

use freeswing::workspace::{
    Fill, HealthySummary, JointSummary, Label, LabelGrid, Measure, Report, ReportPart, Round, Shard,
};
use numpy::IntoPyArray;
use numpy::ndarray::Array3;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A measure (`estimate`, `error`, `covered`, `cells`).
#[derive(IntoPyObject, FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct MeasureOut {
    estimate: f64,
    error: f64,
    covered: f64,
    cells: usize,
}

impl MeasureOut {
    pub(crate) fn of(m: &Measure) -> MeasureOut {
        MeasureOut {
            estimate: m.estimate,
            error: m.error,
            covered: m.covered,
            cells: m.cells,
        }
    }
    fn to_measure(&self) -> Measure {
        Measure {
            estimate: self.estimate,
            error: self.error,
            covered: self.covered,
            cells: self.cells,
        }
    }
}

/// One round of a fill.
#[derive(IntoPyObject, FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct RoundOut {
    samples: u64,
    solves: u64,
    solved: u64,
    stable: f64,
    neutral: f64,
    unstable: f64,
}

impl RoundOut {
    fn of(r: &Round) -> RoundOut {
        RoundOut {
            samples: r.samples,
            solves: r.solves,
            solved: r.solved,
            stable: r.stable,
            neutral: r.neutral,
            unstable: r.unstable,
        }
    }
    fn to_round(&self) -> Round {
        Round {
            samples: self.samples,
            solves: self.solves,
            solved: self.solved,
            stable: self.stable,
            neutral: self.neutral,
            unstable: self.unstable,
        }
    }
}

/// How a grid was filled.
#[derive(IntoPyObject, FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct FillOut {
    converged: bool,
    rounds: Vec<RoundOut>,
}

impl FillOut {
    fn of(f: &Fill) -> FillOut {
        FillOut {
            converged: f.converged,
            rounds: f.rounds.iter().map(RoundOut::of).collect(),
        }
    }
    fn to_fill(&self) -> Fill {
        Fill {
            converged: self.converged,
            rounds: self.rounds.iter().map(RoundOut::to_round).collect(),
        }
    }
}

/// The healthy arm's line.
#[derive(IntoPyObject, FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct HealthyOut {
    measure: MeasureOut,
    fill: FillOut,
}

/// One joint's line of a part.
#[derive(IntoPyObject, FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct JointOut {
    joint: usize,
    stable: MeasureOut,
    held: MeasureOut,
    reachable: MeasureOut,
    fill: FillOut,
}

impl JointOut {
    fn of(j: &JointSummary) -> JointOut {
        JointOut {
            joint: j.joint,
            stable: MeasureOut::of(&j.stable),
            held: MeasureOut::of(&j.held),
            reachable: MeasureOut::of(&j.reachable),
            fill: FillOut::of(&j.fill),
        }
    }
    fn to_summary(&self) -> JointSummary {
        JointSummary {
            joint: self.joint,
            stable: self.stable.to_measure(),
            held: self.held.to_measure(),
            reachable: self.reachable.to_measure(),
            fill: self.fill.to_fill(),
        }
    }
}

/// A report part as a dict: `part` (`(I, N)`), `setup` (what every part of one report must
/// share: the arm's name, its fingerprint, the options), `head` (the report's
/// keys before `healthy`), `healthy` (part 1, else `None`), `joints`.
#[derive(IntoPyObject, FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct PartOut {
    part: (usize, usize),
    setup: String,
    head: Py<PyDict>,
    healthy: Option<HealthyOut>,
    joints: Vec<JointOut>,
}

impl PartOut {
    pub(crate) fn of(p: &ReportPart, setup: String, head: Py<PyDict>) -> PartOut {
        PartOut {
            part: (p.shard.index(), p.shard.count()),
            setup,
            head,
            healthy: p.healthy.as_ref().map(|h| HealthyOut {
                measure: MeasureOut::of(&h.measure),
                fill: FillOut::of(&h.fill),
            }),
            joints: p.joints.iter().map(JointOut::of).collect(),
        }
    }
}

/// What a part was computed for, from its head keys (`fingerprint`, `ignore_limits`,
/// `resolution`, `samples`, `rounds`, `seed`), as the library's merge checks it.
fn identity_of(head: &Bound<'_, PyDict>) -> PyResult<freeswing::workspace::PartIdentity> {
    let item = |key: &str| {
        head.get_item(key)?
            .ok_or_else(|| PyValueError::new_err(format!("a report part without `{key}`")))
    };
    let print: String = item("fingerprint")?.extract()?;
    let ignore: bool = item("ignore_limits")?.extract()?;
    Ok(freeswing::workspace::PartIdentity {
        fingerprint: print.parse().map_err(|_| {
            PyValueError::new_err(format!("the fingerprint {print:?} is not 16 hex digits"))
        })?,
        policy: if ignore {
            freeswing::LimitPolicy::Ignore
        } else {
            freeswing::LimitPolicy::Respect
        },
        options: freeswing::WorkspaceOptions {
            resolution: item("resolution")?.extract()?,
            samples_per_round: item("samples")?.extract()?,
            max_rounds: item("rounds")?.extract()?,
            seed: item("seed")?.extract()?,
            ..Default::default()
        },
    })
}

/// The library's parts from their dicts, checked to share one setup; returns the first part's
/// head keys too.
pub(crate) fn parts_from(
    py: Python<'_>,
    parts: Vec<PartOut>,
) -> PyResult<(Vec<ReportPart>, Bound<'_, PyDict>)> {
    let (setup, head) = parts
        .first()
        .map(|p| (p.setup.clone(), p.head.bind(py).copy()))
        .ok_or_else(|| PyValueError::new_err("no parts given"))?;
    let head = head?;
    let mut out = Vec::with_capacity(parts.len());
    for p in parts {
        if p.setup != setup {
            return Err(PyValueError::new_err(format!(
                "part {}/{} is of another arm or other options ({} vs {setup})",
                p.part.0, p.part.1, p.setup
            )));
        }
        out.push(ReportPart {
            shard: Shard::new(p.part.0, p.part.1).map_err(|e| super::to_py(e.into()))?,
            identity: identity_of(p.head.bind(py))?,
            healthy: p.healthy.map(|h| HealthySummary {
                measure: h.measure.to_measure(),
                fill: h.fill.to_fill(),
            }),
            joints: p.joints.iter().map(JointOut::to_summary).collect(),
        });
    }
    Ok((out, head))
}

/// A report as `report --json`'s document: `healthy`, `joints` (with `neutral_only`,
/// `unstable_only`, `retained`), `worst_joint`, after the `head` keys.
pub(crate) fn report_dict<'py>(
    py: Python<'py>,
    head: Bound<'py, PyDict>,
    report: &Report,
) -> PyResult<Bound<'py, PyDict>> {
    head.set_item(
        "healthy",
        HealthyOut {
            measure: MeasureOut::of(&report.healthy.measure),
            fill: FillOut::of(&report.healthy.fill),
        },
    )?;
    let mut joints = Vec::with_capacity(report.joints.len());
    for j in &report.joints {
        let d = PyDict::new(py);
        d.set_item("joint", j.joint)?;
        d.set_item("stable", MeasureOut::of(&j.stable))?;
        d.set_item("held", MeasureOut::of(&j.held))?;
        d.set_item("reachable", MeasureOut::of(&j.reachable))?;
        d.set_item("neutral_only", j.held.estimate - j.stable.estimate)?;
        d.set_item("unstable_only", j.reachable.estimate - j.held.estimate)?;
        d.set_item("retained", report.retained(j))?;
        d.set_item("fill", FillOut::of(&j.fill))?;
        joints.push(d);
    }
    head.set_item("joints", joints)?;
    head.set_item("worst_joint", report.worst().map(|j| j.joint))?;
    Ok(head)
}

/// The grid keys: `origin`, `resolution`, `dims`, `planar`.
pub(crate) fn grid_dict<'py>(
    py: Python<'py>,
    g: &freeswing::workspace::VoxelGrid,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("origin", g.origin())?;
    d.set_item("resolution", g.step())?;
    d.set_item("dims", g.dims())?;
    d.set_item("planar", g.is_planar())?;
    Ok(d)
}

/// A fill as a dict: `converged`, `rounds`, and `labels`, the label grid as a `uint8` array of
/// shape `(nz, ny, nx)` (`(ny, nx)` for a planar grid): 0 unreachable, 1 only unstably, 2 at
/// best neutrally, 3 stably (for the healthy arm 3 is reached).
pub(crate) fn fill_dict<'py>(py: Python<'py>, g: &LabelGrid) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("converged", g.converged)?;
    d.set_item(
        "rounds",
        g.rounds.iter().map(RoundOut::of).collect::<Vec<_>>(),
    )?;
    let [nx, ny, nz] = g.grid.dims();
    let a = Array3::from_shape_vec((nz, ny, nx), g.labels.clone())
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let labels = if g.grid.is_planar() {
        a.into_shape_with_order((ny, nx))
            .map_err(|e| PyValueError::new_err(e.to_string()))?
            .into_pyarray(py)
            .into_any()
    } else {
        a.into_pyarray(py).into_any()
    };
    d.set_item("labels", labels)?;
    Ok(d)
}

/// The measures of a workspace's post-failure grid: `stable`, `held`, `reachable`.
pub(crate) fn measures(g: &LabelGrid) -> [MeasureOut; 3] {
    [Label::Stable, Label::Neutral, Label::Unstable].map(|l| MeasureOut::of(&Measure::of(g, l)))
}
