//! `freeswing.Arm`: a loaded arm, its description, its gravity torques and their derivatives,
//! its failures (`Arm.failure`) and its failure-tolerance report.

use super::convert::{Rows, rows};
use super::detach::{self, Stop};
use super::failure::{Failure, volume_options};
use super::to_py;
use super::{document, volume};
use freeswing::documents::InfoDoc;
use freeswing::model::LimitPolicy;
use freeswing::trace::{ExtremeOptions, TRACE_EXTREME_STARTS};
use freeswing::workspace::{ReportModes, ReportPart, Shard};
use freeswing::{Chain, LoadedArm, Plane, TraceOptions, WorkspaceOptions};
use numpy::ndarray::{Array2, Array3};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLikeDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Arc;

/// A serial arm loaded by `freeswing.load`.
#[pyclass(frozen, module = "freeswing")]
pub(crate) struct Arm {
    arm: Arc<LoadedArm>,
}

impl Arm {
    pub(crate) fn new(arm: LoadedArm) -> Arm {
        Arm { arm: Arc::new(arm) }
    }
    fn chain(&self) -> &Chain {
        &self.arm.chain
    }
    /// Part `shard` of the report's work, without the GIL.
    fn part(
        &self,
        py: Python<'_>,
        shard: Shard,
        opts: WorkspaceOptions,
        ignore_limits: bool,
        modes: ReportModes,
    ) -> PyResult<ReportPart> {
        let arm = Arc::clone(&self.arm);
        detach::run(py, move |stop: &Stop| {
            freeswing::workspace::report_part(
                &arm.chain,
                policy(ignore_limits),
                shard,
                &opts,
                &modes,
                &|_, _| stop.check(),
            )
            .map_err(|e| to_py(e.into()))
        })
    }
}

/// A task study's options from Python's arguments.
fn task_options(
    joints: Option<Vec<usize>>,
    rates: Option<Vec<f64>>,
    starts: Option<usize>,
    seed: Option<u64>,
) -> freeswing::task::TaskOptions {
    let defaults = freeswing::task::TaskOptions::default();
    freeswing::task::TaskOptions {
        joints,
        rates,
        numeric: freeswing::SolveOptions {
            starts: starts.unwrap_or(defaults.numeric.starts),
            seed: seed.unwrap_or(defaults.numeric.seed),
            ..defaults.numeric.clone()
        },
    }
}

/// The limit policy of `ignore_limits`.
fn policy(ignore_limits: bool) -> LimitPolicy {
    if ignore_limits {
        LimitPolicy::Ignore
    } else {
        LimitPolicy::Respect
    }
}

/// Per configuration of `rows`, `each(workspace)` after the workspace took it: `width` values.
fn per_row(
    chain: &Chain,
    q: &Rows,
    width: usize,
    mut each: impl FnMut(&freeswing::GravityWorkspace<'_>, &mut [f64]) -> Result<(), freeswing::Error>,
) -> Result<Vec<f64>, freeswing::Error> {
    let n = chain.dof();
    let mut ws = freeswing::GravityWorkspace::new(chain);
    let mut out = vec![0.0; q.values.len() / n * width];
    for (row, o) in q.values.chunks_exact(n).zip(out.chunks_exact_mut(width)) {
        ws.update(row)?;
        each(&ws, o)?;
    }
    Ok(out)
}

/// A `dof x dof` matrix into `out`, row-major.
fn matrix_into(m: &freeswing::nalgebra::DMatrix<f64>, out: &mut [f64]) {
    let n = m.nrows();
    for i in 0..n {
        for j in 0..m.ncols() {
            out[i * n + j] = m[(i, j)];
        }
    }
}

#[pymethods]
impl Arm {
    /// The chain's name (the arm file's `name`, the URDF's robot name).
    #[getter]
    fn name(&self) -> String {
        self.chain().name().to_string()
    }

    /// The number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.chain().dof()
    }

    /// The joints' names, base first (`None` for a joint without one).
    #[getter]
    fn joint_names(&self) -> Vec<Option<String>> {
        self.chain()
            .joints()
            .iter()
            .map(|j| j.name().map(str::to_string))
            .collect()
    }

    /// Each joint's limits `(lower, upper)` (rad or m), or `None`.
    #[getter]
    fn limits(&self) -> Vec<Option<(f64, f64)>> {
        self.chain()
            .joints()
            .iter()
            .map(|j| j.limits().map(|l| (l.lower, l.upper)))
            .collect()
    }

    /// The mass of every link, kg.
    #[getter]
    fn total_mass(&self) -> f64 {
        self.chain().total_mass()
    }

    /// An upper bound on the base-to-tip distance (m), `None` when a prismatic joint has no
    /// limits.
    #[getter]
    fn reach(&self) -> Option<f64> {
        self.chain().reach()
    }

    /// The arm's description: a dict with the keys of `freeswing info --json` (docs/json.md):
    /// its source, gravity, tip, total mass and reach, each joint's geometry, mass, spring and
    /// limits, and what the user should know (`warnings`).
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        document(py, &InfoDoc::of(&self.arm))
    }

    fn __repr__(&self) -> String {
        format!(
            "<freeswing.Arm {:?}: {} joints, {:.3} kg>",
            self.chain().name(),
            self.chain().dof(),
            self.chain().total_mass()
        )
    }

    /// The gravity torques `g(q)` (eqs. 22-23): what the actuators supply to hold the arm still,
    /// N m (revolute) or N (prismatic). `q`: `(dof,)`, or an `(N, dof)` batch for an `(N, dof)`
    /// result computed on every core without the GIL.
    fn gravity<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.chain().dof();
        let q = rows(&q, n)?;
        match q.batch {
            None => {
                let mut eval = freeswing::gravity::GravityTorques::new(self.chain());
                let g = eval.torques(&q.values).map_err(|e| to_py(e.into()))?;
                Ok(g.to_vec().into_pyarray(py).into_any())
            }
            Some(rows) => {
                let chain = self.chain();
                let g = py
                    .detach(|| freeswing::gravity_rows(chain, &q.values))
                    .map_err(to_py)?;
                let a = Array2::from_shape_vec((rows, n), g)
                    .map_err(|e| PyValueError::new_err(e.to_string()))?;
                Ok(a.into_pyarray(py).into_any())
            }
        }
    }

    /// The gravity gradient `G[i, j] = d g_i / d q_j` (eqs. 27-37), `(dof, dof)`; for an
    /// `(N, dof)` batch `(N, dof, dof)`.
    fn gravity_gradient<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let n = self.chain().dof();
        let q = rows(&q, n)?;
        let chain = self.chain();
        let out = py
            .detach(|| {
                per_row(chain, &q, n * n, |ws, o| {
                    matrix_into(&ws.g_gradient(), o);
                    Ok(())
                })
            })
            .map_err(to_py)?;
        square(py, out, n, q.batch)
    }

    /// The Hessian of the failed joint's torque, `H[i, j] = d^2 tau_K / dq_i dq_j`
    /// (eqs. 38-45; a spring adds no curvature), `(dof, dof)`; for an `(N, dof)` batch
    /// `(N, dof, dof)`. `failed_joint` is numbered from 1.
    fn torque_hessian<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        failed_joint: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        let chain = self.chain();
        let n = chain.dof();
        let k = chain
            .joint_number(failed_joint)
            .map_err(|e| to_py(e.into()))?;
        let q = rows(&q, n)?;
        let out = py
            .detach(|| {
                let mut h = freeswing::nalgebra::DMatrix::zeros(n, n);
                per_row(chain, &q, n * n, |ws, o| {
                    ws.tau_hessian_into(k, &mut h)?;
                    matrix_into(&h, o);
                    Ok(())
                })
            })
            .map_err(to_py)?;
        square(py, out, n, q.batch)
    }

    /// The failure of joint `joint` (from 1): a `freeswing.Failure`, whose methods (`solve`,
    /// `trace`, `regions`, `map`, `workspace`, `workspace_part`, `merge_workspace`) analyse it.
    /// `torque_bound`: a partial failure (the joint still holds `|tau| <= torque_bound`);
    /// `ignore_limits`: the paper's model, no limits and no stops. A mode other than free
    /// swinging: `.with_mode(...)` on the result.
    #[pyo3(signature = (joint, torque_bound=None, ignore_limits=false))]
    fn failure(
        &self,
        joint: usize,
        torque_bound: Option<f64>,
        ignore_limits: bool,
    ) -> PyResult<Failure> {
        Failure::new(
            Arc::clone(&self.arm),
            joint,
            policy(ignore_limits),
            torque_bound.unwrap_or(0.0),
            freeswing::FailureMode::Free,
        )
    }

    /// The failure-tolerance report: every joint's failure in turn against the healthy
    /// workspace, a dict with the keys of `freeswing report --json` (docs/json.md). Options as
    /// for `Failure.workspace`. `locked`: also each joint locking at a value nobody chooses,
    /// that many lock values swept; `braked`: also each joint braked, that many bins searched
    /// for lockable values (the library's `ReportModes`, docs/failure-modes.md). Releases the
    /// GIL; Ctrl-C stops it.
    #[pyo3(signature = (resolution=None, bounds=None, samples=None, rounds=12, seed=1, ignore_limits=false, locked=None, braked=None))]
    #[allow(clippy::too_many_arguments)]
    fn report<'py>(
        &self,
        py: Python<'py>,
        resolution: Option<f64>,
        bounds: Option<[(f64, f64); 3]>,
        samples: Option<usize>,
        rounds: usize,
        seed: u64,
        ignore_limits: bool,
        locked: Option<usize>,
        braked: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let part = self.part(
            py,
            Shard::whole(),
            volume_options(resolution, bounds, samples, rounds, seed),
            ignore_limits,
            ReportModes { locked, braked },
        )?;
        let report = freeswing::workspace::merge(vec![part]).map_err(|e| to_py(e.into()))?;
        document(py, &report)
    }

    /// A task study (docs/tasks.md, the library's `freeswing::task::study`): for each point of
    /// `targets` (a sequence of `(x, y)` or `(x, y, z)`), whether the healthy arm reaches it and
    /// whether the arm with each joint of `joints` (from 1; default every joint) swinging freely
    /// reaches it with a stable rest, at best a neutral one, only unstably or not, with a
    /// witness; with `rates` (one failure probability per joint, summing to at most 1) each
    /// target's probability of being reachable at the end of a mission. A dict with the keys of
    /// `freeswing task --json`. Releases the GIL; Ctrl-C stops it.
    #[pyo3(signature = (targets, joints=None, rates=None, starts=None, seed=None, ignore_limits=false))]
    #[allow(clippy::too_many_arguments)]
    fn task<'py>(
        &self,
        py: Python<'py>,
        targets: Vec<Vec<f64>>,
        joints: Option<Vec<usize>>,
        rates: Option<Vec<f64>>,
        starts: Option<usize>,
        seed: Option<u64>,
        ignore_limits: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let opts = task_options(joints, rates, starts, seed);
        let arm = Arc::clone(&self.arm);
        let s = detach::run(py, move |stop: &Stop| {
            freeswing::task::study(
                &arm.chain,
                policy(ignore_limits),
                &targets,
                &opts,
                &|_, _| stop.check(),
            )
            .map_err(to_py)
        })?;
        document(py, &s)
    }

    /// Base placement (docs/tasks.md, the library's `freeswing::task::place_base`): the task
    /// study of the world `targets` from each of `poses` (`(x, y, z, yaw)` or `(x, y, z, yaw,
    /// roll, pitch)`, metres and radians), ranked by the expected share of targets reachable
    /// (with `rates`), then by the share the worst joint keeps. A dict with the keys of
    /// `freeswing task --base-poses --json`: `candidates`, `best`, `ranking`, `study` (the best
    /// pose's). Releases the GIL; Ctrl-C stops it.
    #[pyo3(signature = (targets, poses, joints=None, rates=None, starts=None, seed=None, ignore_limits=false))]
    #[allow(clippy::too_many_arguments)]
    fn place_base<'py>(
        &self,
        py: Python<'py>,
        targets: Vec<Vec<f64>>,
        poses: Vec<Vec<f64>>,
        joints: Option<Vec<usize>>,
        rates: Option<Vec<f64>>,
        starts: Option<usize>,
        seed: Option<u64>,
        ignore_limits: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let poses = poses
            .iter()
            .map(|v| match v.as_slice() {
                [x, y, z, yaw] => Ok(freeswing::task::BasePose {
                    x: *x,
                    y: *y,
                    z: *z,
                    yaw: *yaw,
                    ..Default::default()
                }),
                [x, y, z, yaw, roll, pitch] => Ok(freeswing::task::BasePose {
                    x: *x,
                    y: *y,
                    z: *z,
                    yaw: *yaw,
                    roll: *roll,
                    pitch: *pitch,
                }),
                other => Err(PyValueError::new_err(format!(
                    "a base pose is (x, y, z, yaw) or (x, y, z, yaw, roll, pitch); got {} numbers",
                    other.len()
                ))),
            })
            .collect::<PyResult<Vec<_>>>()?;
        let opts = task_options(joints, rates, starts, seed);
        let arm = Arc::clone(&self.arm);
        let p = detach::run(py, move |stop: &Stop| {
            freeswing::task::place_base(
                &arm.chain,
                policy(ignore_limits),
                &targets,
                &poses,
                &opts,
                &|_, _| stop.check(),
            )
            .map_err(to_py)
        })?;
        document(py, &p)
    }

    /// Part `index` (from 1) of `count` of the report's work (the joints `j` with
    /// `(j - 1) mod count = index - 1`, the healthy arm in part 1), as a dict of plain data
    /// (the part document of docs/json.md; it pickles, so a Dask worker can hand it back);
    /// `freeswing.merge(parts)` joins every part of one count into exactly `report`'s result.
    /// `locked`, `braked` as for `report`.
    #[pyo3(signature = (index, count, resolution=None, bounds=None, samples=None, rounds=12, seed=1, ignore_limits=false, locked=None, braked=None))]
    #[allow(clippy::too_many_arguments)]
    fn report_part<'py>(
        &self,
        py: Python<'py>,
        index: usize,
        count: usize,
        resolution: Option<f64>,
        bounds: Option<[(f64, f64); 3]>,
        samples: Option<usize>,
        rounds: usize,
        seed: u64,
        ignore_limits: bool,
        locked: Option<usize>,
        braked: Option<usize>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let shard = Shard::new(index, count).map_err(|e| to_py(e.into()))?;
        let opts = volume_options(resolution, bounds, samples, rounds, seed);
        let part = self.part(
            py,
            shard,
            opts,
            ignore_limits,
            ReportModes { locked, braked },
        )?;
        document(py, &part)
    }
}

/// `dof x dof` matrices as `(dof, dof)` or `(N, dof, dof)`.
fn square(
    py: Python<'_>,
    values: Vec<f64>,
    n: usize,
    batch: Option<usize>,
) -> PyResult<Bound<'_, PyAny>> {
    let bad = |e: numpy::ndarray::ShapeError| PyValueError::new_err(e.to_string());
    Ok(match batch {
        None => Array2::from_shape_vec((n, n), values)
            .map_err(bad)?
            .into_pyarray(py)
            .into_any(),
        Some(rows) => Array3::from_shape_vec((rows, n, n), values)
            .map_err(bad)?
            .into_pyarray(py)
            .into_any(),
    })
}

/// The report every part of one count makes together (`Arm.report_part`'s dicts, in any
/// order): exactly what `Arm.report` returns for the same options. Raises `ValueError` for a
/// missing or repeated part and for parts of other arms or options.
#[pyfunction]
pub(crate) fn merge<'py>(
    py: Python<'py>,
    parts: Vec<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let parts: Vec<ReportPart> = parts
        .iter()
        .map(|p| volume::from_document(py, p, "report part"))
        .collect::<PyResult<_>>()?;
    let report = freeswing::workspace::merge(parts).map_err(|e| to_py(e.into()))?;
    document(py, &report)
}

/// A slice plane as Python gives it: `"z=1"` (or `x=`, `y=`, or `"nx,ny,nz,c"`), or a tuple
/// `(nx, ny, nz, c)` for `n . p = c`.
#[derive(FromPyObject)]
pub(crate) enum PlaneArg {
    Text(String),
    Numbers([f64; 4]),
}

impl PlaneArg {
    pub(crate) fn into_plane(self) -> PyResult<Plane> {
        match self {
            PlaneArg::Text(s) => s.parse::<Plane>().map_err(|e| to_py(e.into())),
            PlaneArg::Numbers([x, y, z, c]) => {
                Plane::new(freeswing::Vec3::new(x, y, z), c).map_err(|e| to_py(e.into()))
            }
        }
    }
}

/// The tracer's options: `starts` random starts of `seed`, starts aimed in `aimed` directions
/// (none for 0), the rest the library's defaults (as `freeswing trace` takes them).
pub(crate) fn trace_options(starts: usize, aimed: usize, seed: u64) -> TraceOptions {
    TraceOptions {
        starts,
        seed,
        extremes: (aimed > 0).then(|| ExtremeOptions {
            directions: aimed,
            seed,
            starts: TRACE_EXTREME_STARTS,
            ..ExtremeOptions::default()
        }),
        ..TraceOptions::default()
    }
}
