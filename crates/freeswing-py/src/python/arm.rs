//! `freeswing.Arm`: a loaded arm, its description, its gravity torques and their derivatives,
//! and the analyses of one joint's failure.

use super::convert::{Rows, rows};
use super::detach::{self, Stop};
use super::to_py;
use super::{document, volume};
use freeswing::documents::{InfoDoc, RegionsDoc, SolveDoc, TraceDoc};
use freeswing::model::LimitPolicy;
use freeswing::regions::RegionOptions;
use freeswing::trace::{CurveKind, ExtremeOptions, TRACE_EXTREME_STARTS};
use freeswing::workspace::{Bounds, Label, Measure, Shard};
use freeswing::{
    Chain, Failure, Grid, LoadedArm, MethodChoice, Plane, RegionsOptions, SolveOptions,
    TraceOptions, WorkspaceOptions,
};
use numpy::ndarray::{Array2, Array3};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLikeDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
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
}

/// The failure of joint `number` (from 1) of `chain`, limits respected unless `ignore_limits`.
fn failure(
    chain: &Chain,
    number: usize,
    ignore_limits: bool,
) -> Result<Failure<'_>, freeswing::Error> {
    let policy = if ignore_limits {
        LimitPolicy::Ignore
    } else {
        LimitPolicy::Respect
    };
    Ok(Failure::with_policy(
        chain,
        chain.joint_number(number)?,
        policy,
    )?)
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

    /// Every rest of joint `failed_joint`'s failure with the tip at `point` (x, y for a planar
    /// arm; x, y, z for a spatial one): a dict with the keys of `freeswing solve --json`
    /// (docs/json.md). The paper's polynomial where it applies (every solution, certified), else
    /// homotopy continuation where it applies (with `intervals=True` the interval search
    /// first: no generic solve, milliseconds for one point), else (or with
    /// `numeric=True`) the numeric solver from `starts` seeded starts; when the rests form a
    /// family (a redundant arm) the counts are `None` and `solutions` holds up to `witnesses`
    /// of them, stable first.
    #[pyo3(signature = (failed_joint, point, numeric=false, starts=None, seed=None, witnesses=5, ignore_limits=false, intervals=false))]
    #[allow(clippy::too_many_arguments)]
    fn solve<'py>(
        &self,
        py: Python<'py>,
        failed_joint: usize,
        point: Vec<f64>,
        numeric: bool,
        starts: Option<usize>,
        seed: Option<u64>,
        witnesses: usize,
        ignore_limits: bool,
        intervals: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        if numeric && intervals {
            return Err(PyValueError::new_err(
                "numeric=True and intervals=True ask for two methods: give one",
            ));
        }
        let defaults = SolveOptions::default();
        let opts = SolveOptions {
            starts: starts.unwrap_or(defaults.starts),
            seed: seed.unwrap_or(defaults.seed),
            ..defaults
        };
        let choice = if numeric {
            MethodChoice::Numeric
        } else if intervals {
            MethodChoice::IntervalsFirst
        } else {
            MethodChoice::Automatic
        };
        let arm = Arc::clone(&self.arm);
        let doc = detach::run(py, move |_: &Stop| {
            let failure = failure(&arm.chain, failed_joint, ignore_limits).map_err(to_py)?;
            let rows = failure.task().count();
            if point.len() != rows {
                return Err(PyValueError::new_err(format!(
                    "point has {} coordinates; this arm's tip takes {rows} ({})",
                    point.len(),
                    if rows == 2 { "x, y" } else { "x, y, z" }
                )));
            }
            opts.validate().map_err(|e| to_py(e.into()))?;
            let found = freeswing::solve_at(&failure, &point, choice, &opts).map_err(to_py)?;
            Ok(SolveDoc::of(&failure, point, &found, witnesses))
        })?;
        document(py, &doc)
    }

    /// The boundary curves of joint `failed_joint`'s post-failure workspace by continuation
    /// (Figures 5-9), in the slice `plane` for a spatial arm (`"z=1"`, `"x=0.3"`, or
    /// `(nx, ny, nz, c)` for `n . p = c`): a dict with the keys of `freeswing trace --json`
    /// (docs/json.md). `starts` random starts per kind of curve, `aimed` in-plane directions of
    /// starts aimed at the boundary (0: none), `torque_bound` for a partial failure. Releases
    /// the GIL; Ctrl-C stops it.
    #[pyo3(signature = (failed_joint, plane=None, starts=64, aimed=16, seed=1, torque_bound=None, ignore_limits=false))]
    #[allow(clippy::too_many_arguments)]
    fn trace<'py>(
        &self,
        py: Python<'py>,
        failed_joint: usize,
        plane: Option<PlaneArg>,
        starts: usize,
        aimed: usize,
        seed: u64,
        torque_bound: Option<f64>,
        ignore_limits: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let plane = plane.map(PlaneArg::into_plane).transpose()?;
        let opts = trace_options(starts, aimed, seed);
        let arm = Arc::clone(&self.arm);
        let doc = detach::run(py, move |stop: &Stop| {
            let mut failure = failure(&arm.chain, failed_joint, ignore_limits).map_err(to_py)?;
            if let Some(t) = torque_bound {
                failure = failure.with_torque_bound(t).map_err(|e| to_py(e.into()))?;
            }
            let plane = Plane::check_for(&failure, plane).map_err(|e| to_py(e.into()))?;
            let start = std::time::Instant::now();
            let t =
                freeswing::trace::trace_with_progress(&failure, plane, &opts, &|_, _| stop.check())
                    .map_err(|e| to_py(e.into()))?;
            Ok(TraceDoc::of(
                &failure,
                &t,
                starts,
                seed,
                start.elapsed().as_secs_f64(),
            ))
        })?;
        document(py, &doc)
    }

    /// The regions between the boundary curves with their solution counts (Figure 9), in the
    /// slice `plane` for a spatial arm: a dict with the keys of `freeswing regions --json`
    /// (docs/json.md). `trace_starts` and `aimed` as `trace`'s `starts` and `aimed`, `starts`
    /// numeric starts per sample point; `with_stability`: stability-change curves bound regions
    /// too (always so for a redundant arm); `merge_equal`: merge neighbours with equal counts.
    /// Releases the GIL; Ctrl-C stops it.
    #[pyo3(signature = (failed_joint, plane=None, trace_starts=64, aimed=16, starts=200, seed=1, with_stability=false, merge_equal=false, max_regions=2000, ignore_limits=false))]
    #[allow(clippy::too_many_arguments)]
    fn regions<'py>(
        &self,
        py: Python<'py>,
        failed_joint: usize,
        plane: Option<PlaneArg>,
        trace_starts: usize,
        aimed: usize,
        starts: usize,
        seed: u64,
        with_stability: bool,
        merge_equal: bool,
        max_regions: usize,
        ignore_limits: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let plane = plane.map(PlaneArg::into_plane).transpose()?;
        let arm = Arc::clone(&self.arm);
        let doc = detach::run(py, move |stop: &Stop| {
            let failure = failure(&arm.chain, failed_joint, ignore_limits).map_err(to_py)?;
            let plane = Plane::check_for(&failure, plane).map_err(|e| to_py(e.into()))?;
            let mut classify = RegionOptions::for_failure(&failure);
            if with_stability && !classify.kinds.contains(&CurveKind::Stability) {
                classify.kinds.push(CurveKind::Stability);
            }
            let opts = RegionsOptions {
                trace: trace_options(trace_starts, aimed, seed),
                classify: RegionOptions {
                    starts,
                    seed,
                    merge_equal,
                    max_regions,
                    ..classify
                },
            };
            let start = std::time::Instant::now();
            let (_, r) = freeswing::regions_of(&failure, plane, &opts, &|_, _, _| stop.check())
                .map_err(to_py)?;
            Ok(RegionsDoc::of(
                &failure,
                plane,
                &r,
                start.elapsed().as_secs_f64(),
            ))
        })?;
        document(py, &doc)
    }

    /// The post-failure workspace of joint `failed_joint` as a voxel volume, and the healthy
    /// arm's on the same grid: a dict with the keys of `freeswing workspace --json`
    /// (docs/json.md), each fill's label grid as `labels`, a `uint8` array of shape
    /// `(nz, ny, nx)` (`(ny, nx)` for a planar arm), in place of `labels_rle`. `resolution`: the
    /// cell edge (m); `bounds`: `((xmin, xmax), (ymin, ymax), (zmin, zmax))`; `torque_bound`: a
    /// partial failure. Releases the GIL; Ctrl-C stops it.
    #[pyo3(signature = (failed_joint, resolution=None, bounds=None, samples=None, rounds=12, seed=1, torque_bound=None, ignore_limits=false))]
    #[allow(clippy::too_many_arguments)]
    fn workspace<'py>(
        &self,
        py: Python<'py>,
        failed_joint: usize,
        resolution: Option<f64>,
        bounds: Option<[(f64, f64); 3]>,
        samples: Option<usize>,
        rounds: usize,
        seed: u64,
        torque_bound: Option<f64>,
        ignore_limits: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let opts = WorkspaceOptions {
            resolution,
            bounds: bounds.map(|b| Bounds {
                min: b.map(|r| r.0),
                max: b.map(|r| r.1),
            }),
            samples_per_round: samples,
            max_rounds: rounds,
            seed,
            ..WorkspaceOptions::default()
        };
        let arm = Arc::clone(&self.arm);
        let start = std::time::Instant::now();
        let w = detach::run(py, move |stop: &Stop| {
            let mut failure = failure(&arm.chain, failed_joint, ignore_limits).map_err(to_py)?;
            if let Some(t) = torque_bound {
                failure = failure.with_torque_bound(t).map_err(|e| to_py(e.into()))?;
            }
            freeswing::workspace::workspace(&failure, &opts, &|_, _| stop.check())
                .map_err(|e| to_py(e.into()))
        })?;
        let seconds = start.elapsed().as_secs_f64();
        let chain = self.chain();
        let d = PyDict::new(py);
        d.set_item("arm", chain.name())?;
        d.set_item("fingerprint", chain.fingerprint().to_string())?;
        d.set_item("failed_joint", w.failed_joint)?;
        d.set_item("unit", if chain.is_planar() { "m^2" } else { "m^3" })?;
        d.set_item("grid", volume::grid_dict(py, &w.failed.grid)?)?;
        let healthy = Measure::of(&w.healthy, Label::Stable);
        let [s, h, r] = [Label::Stable, Label::Neutral, Label::Unstable]
            .map(|l| Measure::of(&w.failed, l).estimate);
        let [stable, held, reachable] = volume::measures(&w.failed);
        d.set_item("healthy", volume::MeasureOut::of(&healthy))?;
        d.set_item("stable", stable)?;
        d.set_item("held", held)?;
        d.set_item("reachable", reachable)?;
        d.set_item("neutral_only", h - s)?;
        d.set_item("unstable_only", r - h)?;
        d.set_item("retained", w.retained())?;
        d.set_item("failed_fill", volume::fill_dict(py, &w.failed)?)?;
        d.set_item("healthy_fill", volume::fill_dict(py, &w.healthy)?)?;
        d.set_item("seconds", seconds)?;
        Ok(d)
    }

    /// The failure-tolerance report: every joint's failure in turn against the healthy
    /// workspace, a dict with the keys of `freeswing report --json` (docs/json.md). Options as
    /// for `workspace`. Releases the GIL; Ctrl-C stops it.
    #[pyo3(signature = (resolution=None, samples=None, rounds=12, seed=1, ignore_limits=false))]
    fn report<'py>(
        &self,
        py: Python<'py>,
        resolution: Option<f64>,
        samples: Option<usize>,
        rounds: usize,
        seed: u64,
        ignore_limits: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let part = self.report_part(py, 1, 1, resolution, samples, rounds, seed, ignore_limits)?;
        merge_report(py, vec![part])
    }

    /// Part `index` (from 1) of `count` of the report's work (the joints `j` with
    /// `(j - 1) mod count = index - 1`, the healthy arm in part 1), as a dict of plain data
    /// (it pickles, so a Dask worker can hand it back); `freeswing.merge_report(parts)` joins
    /// every part of one count into exactly `report`'s result.
    #[pyo3(signature = (index, count, resolution=None, samples=None, rounds=12, seed=1, ignore_limits=false))]
    #[allow(clippy::too_many_arguments)]
    fn report_part(
        &self,
        py: Python<'_>,
        index: usize,
        count: usize,
        resolution: Option<f64>,
        samples: Option<usize>,
        rounds: usize,
        seed: u64,
        ignore_limits: bool,
    ) -> PyResult<volume::PartOut> {
        let shard = Shard::new(index, count).map_err(|e| to_py(e.into()))?;
        let opts = WorkspaceOptions {
            resolution,
            samples_per_round: samples,
            max_rounds: rounds,
            seed,
            ..WorkspaceOptions::default()
        };
        let chain = self.chain();
        let grid = freeswing::workspace::grid_for(chain, &opts).map_err(|e| to_py(e.into()))?;
        let head = PyDict::new(py);
        head.set_item("arm", chain.name())?;
        head.set_item("dof", chain.dof())?;
        head.set_item("unit", if chain.is_planar() { "m^2" } else { "m^3" })?;
        head.set_item("grid", volume::grid_dict(py, &grid)?)?;
        head.set_item("resolution", resolution)?;
        head.set_item("samples", samples)?;
        head.set_item("rounds", rounds)?;
        head.set_item("seed", seed)?;
        head.set_item("ignore_limits", ignore_limits)?;
        head.set_item("fingerprint", chain.fingerprint().to_string())?;
        let setup = format!(
            "{} {} resolution={resolution:?} samples={samples:?} rounds={rounds} seed={seed} ignore_limits={ignore_limits}",
            chain.name(),
            chain.fingerprint()
        );
        let policy = if ignore_limits {
            LimitPolicy::Ignore
        } else {
            LimitPolicy::Respect
        };
        let arm = Arc::clone(&self.arm);
        let part = detach::run(py, move |stop: &Stop| {
            freeswing::workspace::report_part(&arm.chain, policy, shard, &opts, &|_, _| {
                stop.check()
            })
            .map_err(|e| to_py(e.into()))
        })?;
        Ok(volume::PartOut::of(&part, setup, head.unbind()))
    }

    /// The solution-count map of joint `failed_joint`'s failure (Figures 2-3): a `(grid, grid)`
    /// `uint8` array of the number of `counts="stable"` (or `"all"`) rests reaching each cell
    /// centre, rows from the bottom (`y` up) as in `freeswing map --json`'s `stable_counts`.
    /// `extent` is `(xmin, xmax, ymin, ymax)` (default: the square holding the reach). The
    /// paper's polynomial where it applies, else (or with `numeric=True`) the numeric solver
    /// from `starts` seeded starts per cell (default `freeswing::MAP_STARTS`, 32, as the command
    /// line's). Planar arms only; releases the GIL, Ctrl-C stops it.
    #[pyo3(signature = (failed_joint, grid=160, extent=None, counts="stable", numeric=false, starts=None, seed=None, ignore_limits=false))]
    #[allow(clippy::too_many_arguments)]
    fn map<'py>(
        &self,
        py: Python<'py>,
        failed_joint: usize,
        grid: usize,
        extent: Option<[f64; 4]>,
        counts: &str,
        numeric: bool,
        starts: Option<usize>,
        seed: Option<u64>,
        ignore_limits: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let stable = match counts {
            "stable" => true,
            "all" => false,
            other => {
                return Err(PyValueError::new_err(format!(
                    "counts={other:?}: \"stable\" or \"all\""
                )));
            }
        };
        let arm = Arc::clone(&self.arm);
        let defaults = SolveOptions::default();
        let opts = SolveOptions {
            starts: starts.unwrap_or(freeswing::MAP_STARTS),
            seed: seed.unwrap_or(defaults.seed),
            ..defaults
        };
        let map = detach::run(py, move |stop: &Stop| {
            let failure = failure(&arm.chain, failed_joint, ignore_limits).map_err(to_py)?;
            let grid = match extent {
                Some(e) => Grid::new(grid, e).map_err(|e| to_py(e.into()))?,
                None => freeswing::default_map_grid(&failure, grid).map_err(to_py)?,
            };
            let choice = if numeric {
                MethodChoice::Numeric
            } else {
                MethodChoice::Automatic
            };
            let (map, _) =
                freeswing::count_map(&failure, grid, choice, &opts, &|_, _| stop.check())
                    .map_err(to_py)?;
            Ok(map)
        })?;
        let rows = if stable { &map.stable } else { &map.all };
        let n = rows.len();
        let flat: Vec<u8> = rows.iter().flatten().copied().collect();
        let a = Array2::from_shape_vec((n, flat.len() / n.max(1)), flat)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(a.into_pyarray(py).into_any())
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
pub(crate) fn merge_report<'py>(
    py: Python<'py>,
    parts: Vec<volume::PartOut>,
) -> PyResult<Bound<'py, PyDict>> {
    let (parts, head) = volume::parts_from(py, parts)?;
    let report = freeswing::workspace::merge(parts).map_err(|e| to_py(e.into()))?;
    volume::report_dict(py, head, &report)
}

/// A slice plane as Python gives it: `"z=1"` (or `x=`, `y=`, or `"nx,ny,nz,c"`), or a tuple
/// `(nx, ny, nz, c)` for `n . p = c`.
#[derive(FromPyObject)]
pub(crate) enum PlaneArg {
    Text(String),
    Numbers([f64; 4]),
}

impl PlaneArg {
    fn into_plane(self) -> PyResult<Plane> {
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
fn trace_options(starts: usize, aimed: usize, seed: u64) -> TraceOptions {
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
