//! `freeswing.Failure`: one joint's failure of a loaded arm (which joint, whether limits hold,
//! the torque it still holds), mirroring the library's `Failure`, and the analyses of it.

use super::arm::{PlaneArg, trace_options};
use super::detach::{self, Stop};
use super::{document, to_py, volume};
use freeswing::documents::{RegionsDoc, SolveDoc, TraceDoc};
use freeswing::model::LimitPolicy;
use freeswing::regions::RegionOptions;
use freeswing::trace::CurveKind;
use freeswing::workspace::{Bounds, Shard, WorkspacePart};
use freeswing::{
    Chain, Grid, LoadedArm, MethodChoice, Plane, RegionsOptions, SolveOptions, WorkspaceOptions,
};
use numpy::IntoPyArray;
use numpy::ndarray::Array2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::Arc;

/// Which failure: the joint (from 1), the limit policy, the torque bound, the mode.
#[derive(Clone, Copy, Debug)]
struct Which {
    joint: usize,
    policy: LimitPolicy,
    torque_bound: f64,
    mode: freeswing::FailureMode,
}

impl Which {
    /// The library's failure of `chain`.
    fn of<'c>(&self, chain: &'c Chain) -> Result<freeswing::Failure<'c>, freeswing::Error> {
        Ok(
            freeswing::Failure::with_policy(chain, chain.joint_number(self.joint)?, self.policy)?
                .with_torque_bound(self.torque_bound)?
                .with_mode(self.mode)?,
        )
    }
}

/// The failure of one joint of an arm (`Arm.failure`): the joint swings freely under gravity
/// (or, with a torque bound, still holds `|tau| <= torque_bound`), every other joint actuated
/// within its limits unless limits are ignored.
#[pyclass(frozen, module = "freeswing")]
pub(crate) struct Failure {
    arm: Arc<LoadedArm>,
    which: Which,
}

impl Failure {
    /// The failure of joint `joint` (from 1) of `arm`, checked.
    pub(crate) fn new(
        arm: Arc<LoadedArm>,
        joint: usize,
        policy: LimitPolicy,
        torque_bound: f64,
        mode: freeswing::FailureMode,
    ) -> PyResult<Failure> {
        let which = Which {
            joint,
            policy,
            torque_bound,
            mode,
        };
        which.of(&arm.chain).map_err(to_py)?;
        Ok(Failure { arm, which })
    }

    /// Runs `work` on the library's failure without the GIL (Ctrl-C stops it).
    fn run<T: Send + 'static>(
        &self,
        py: Python<'_>,
        work: impl FnOnce(&freeswing::Failure<'_>, &Stop) -> PyResult<T> + Send + 'static,
    ) -> PyResult<T> {
        let arm = Arc::clone(&self.arm);
        let which = self.which;
        detach::run(py, move |stop: &Stop| {
            let failure = which.of(&arm.chain).map_err(to_py)?;
            work(&failure, stop)
        })
    }
}

/// A volume's options: `resolution` (the cell edge, m), `bounds`
/// (`((xmin, xmax), (ymin, ymax), (zmin, zmax))`), samples per round, rounds and seed.
pub(crate) fn volume_options(
    resolution: Option<f64>,
    bounds: Option<[(f64, f64); 3]>,
    samples: Option<usize>,
    rounds: usize,
    seed: u64,
) -> WorkspaceOptions {
    WorkspaceOptions {
        resolution,
        bounds: bounds.map(|b| Bounds {
            min: b.map(|r| r.0),
            max: b.map(|r| r.1),
        }),
        samples_per_round: samples,
        max_rounds: rounds,
        seed,
        ..WorkspaceOptions::default()
    }
}

#[pymethods]
impl Failure {
    /// The failed joint, numbered from 1.
    #[getter]
    fn joint(&self) -> usize {
        self.which.joint
    }

    /// The torque the joint still holds (N m, or N for a prismatic joint; 0 when it swings
    /// freely).
    #[getter]
    fn torque_bound(&self) -> f64 {
        self.which.torque_bound
    }

    /// Whether the analyses ignore the joint limits and stops (the paper's model).
    #[getter]
    fn ignore_limits(&self) -> bool {
        self.which.policy == LimitPolicy::Ignore
    }

    /// The same failure as a partial one: the joint still holds `|tau| <= bound`.
    fn with_torque_bound(&self, bound: f64) -> PyResult<Failure> {
        Failure::new(
            Arc::clone(&self.arm),
            self.which.joint,
            self.which.policy,
            bound,
            self.which.mode,
        )
    }

    /// How the joint fails (docs/failure-modes.md): `"free"`, `"locked=A"`, `"locked"` or
    /// `"braked"`.
    #[getter]
    fn mode(&self) -> String {
        self.which.mode.to_string()
    }

    /// The number of lock values a `"locked"` sweep takes, or of bins `"braked"` seeks
    /// lockable values in; `None` for the other modes.
    #[getter]
    fn lock_values(&self) -> Option<usize> {
        self.which.mode.lock_values()
    }

    /// The same failure in another mode (docs/failure-modes.md, the library's
    /// `Failure::with_mode`): `"free"`, `"locked=A"` (held at `A`, radians or metres, or an
    /// angle such as `"pi/2"`), `"locked"` (at a value nobody chooses; `lock_values` values
    /// swept over the limits, 36 by default) or `"braked"` (`lock_values` bins searched for the
    /// values gravity brings the joint to). Every method of the result answers that mode or
    /// says it does not.
    #[pyo3(signature = (mode, lock_values=None))]
    fn with_mode(&self, mode: &str, lock_values: Option<usize>) -> PyResult<Failure> {
        let mode = mode
            .parse::<freeswing::FailureMode>()
            .and_then(|m| m.with_lock_values(lock_values))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Failure::new(
            Arc::clone(&self.arm),
            self.which.joint,
            self.which.policy,
            self.which.torque_bound,
            mode,
        )
    }

    fn __repr__(&self) -> String {
        format!(
            "<freeswing.Failure of joint {} of {:?}{}{}{}>",
            self.which.joint,
            self.arm.chain.name(),
            if self.which.mode.is_free() {
                String::new()
            } else {
                format!(", {}", self.which.mode)
            },
            if self.which.torque_bound > 0.0 {
                format!(", holding {} N m", self.which.torque_bound)
            } else {
                String::new()
            },
            if self.ignore_limits() {
                ", limits ignored"
            } else {
                ""
            }
        )
    }

    /// The rests of the failed arm whose tip reaches `point` (x, y for a planar arm; x, y, z for
    /// a spatial one): a dict with the keys of `freeswing solve --json` (docs/json.md). The
    /// paper's polynomial where it applies (every solution, certified), else homotopy
    /// continuation where it applies (the interval search where that was not complete; with
    /// `intervals=True` the interval search first), else (or with `numeric=True`) the numeric
    /// solver from `starts` seeded starts; when the rests form a family (a redundant arm) the
    /// counts are `None` and `solutions` holds up to `witnesses` of them, stable first. A failure
    /// locked at a value (`with_mode("locked=A")`) gives the locked arm's configurations, each
    /// held as on a stop (`"rest": "locked"`, stable).
    #[pyo3(signature = (point, numeric=false, starts=None, seed=None, witnesses=5, intervals=false))]
    #[allow(clippy::too_many_arguments)]
    fn solve<'py>(
        &self,
        py: Python<'py>,
        point: Vec<f64>,
        numeric: bool,
        starts: Option<usize>,
        seed: Option<u64>,
        witnesses: usize,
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
        let doc = self.run(py, move |failure, _| {
            let rows = failure.task().count();
            if point.len() != rows {
                return Err(PyValueError::new_err(format!(
                    "point has {} coordinates; this arm's tip takes {rows} ({})",
                    point.len(),
                    if rows == 2 { "x, y" } else { "x, y, z" }
                )));
            }
            opts.validate().map_err(|e| to_py(e.into()))?;
            let found = freeswing::solve_at(failure, &point, choice, &opts).map_err(to_py)?;
            Ok(SolveDoc::of(failure, point, &found, witnesses))
        })?;
        document(py, &doc)
    }

    /// The boundary curves of the post-failure workspace by continuation (Figures 5-9), in the
    /// slice `plane` for a spatial arm (`"z=1"`, `"x=0.3"`, or `(nx, ny, nz, c)` for
    /// `n . p = c`): a dict with the keys of `freeswing trace --json` (docs/json.md). `starts`
    /// random starts per kind of curve, `aimed` in-plane directions of starts aimed at the
    /// boundary (0: none). Releases the GIL; Ctrl-C stops it.
    #[pyo3(signature = (plane=None, starts=64, aimed=16, seed=1))]
    fn trace<'py>(
        &self,
        py: Python<'py>,
        plane: Option<PlaneArg>,
        starts: usize,
        aimed: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let plane = plane.map(PlaneArg::into_plane).transpose()?;
        let opts = trace_options(starts, aimed, seed);
        let doc = self.run(py, move |failure, stop| {
            let plane = Plane::check_for(failure, plane).map_err(|e| to_py(e.into()))?;
            let start = std::time::Instant::now();
            let t =
                freeswing::trace::trace_with_progress(failure, plane, &opts, &|_, _| stop.check())
                    .map_err(|e| to_py(e.into()))?;
            Ok(TraceDoc::of(
                failure,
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
    #[pyo3(signature = (plane=None, trace_starts=64, aimed=16, starts=200, seed=1, with_stability=false, merge_equal=false, max_regions=2000))]
    #[allow(clippy::too_many_arguments)]
    fn regions<'py>(
        &self,
        py: Python<'py>,
        plane: Option<PlaneArg>,
        trace_starts: usize,
        aimed: usize,
        starts: usize,
        seed: u64,
        with_stability: bool,
        merge_equal: bool,
        max_regions: usize,
    ) -> PyResult<Bound<'py, PyAny>> {
        let plane = plane.map(PlaneArg::into_plane).transpose()?;
        let doc = self.run(py, move |failure, stop| {
            let plane = Plane::check_for(failure, plane).map_err(|e| to_py(e.into()))?;
            let mut classify = RegionOptions::for_failure(failure);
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
            let (_, r) = freeswing::regions_of(failure, plane, &opts, &|_, _, _| stop.check())
                .map_err(to_py)?;
            Ok(RegionsDoc::of(
                failure,
                plane,
                &r,
                start.elapsed().as_secs_f64(),
            ))
        })?;
        document(py, &doc)
    }

    /// The solution-count map (Figures 2-3): a `(grid, grid)` `uint8` array of the number of
    /// `counts="stable"` (or `"all"`) rests reaching each cell centre, rows from the bottom
    /// (`y` up) as in `freeswing map --json`'s `stable_counts`. `extent` is
    /// `(xmin, xmax, ymin, ymax)` (default: the square holding the reach). The paper's
    /// polynomial where it applies, else (or with `numeric=True`) the numeric solver from
    /// `starts` seeded starts per cell (default `freeswing::MAP_STARTS`, 32, as the command
    /// line's). Planar arms only; releases the GIL, Ctrl-C stops it.
    #[pyo3(signature = (grid=160, extent=None, counts="stable", numeric=false, starts=None, seed=None))]
    #[allow(clippy::too_many_arguments)]
    fn map<'py>(
        &self,
        py: Python<'py>,
        grid: usize,
        extent: Option<[f64; 4]>,
        counts: &str,
        numeric: bool,
        starts: Option<usize>,
        seed: Option<u64>,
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
        let defaults = SolveOptions::default();
        let opts = SolveOptions {
            starts: starts.unwrap_or(freeswing::MAP_STARTS),
            seed: seed.unwrap_or(defaults.seed),
            ..defaults
        };
        let choice = if numeric {
            MethodChoice::Numeric
        } else {
            MethodChoice::Automatic
        };
        let map = self.run(py, move |failure, stop| {
            let grid = match extent {
                Some(e) => Grid::new(grid, e).map_err(|e| to_py(e.into()))?,
                None => freeswing::default_map_grid(failure, grid).map_err(to_py)?,
            };
            let (map, _) = freeswing::count_map(failure, grid, choice, &opts, &|_, _| stop.check())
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

    /// The post-failure workspace as a voxel volume, and the healthy arm's on the same grid: a
    /// dict with the keys of `freeswing workspace --json` (docs/json.md), each fill's label
    /// grid as `labels`, a `uint8` array of shape `(nz, ny, nx)` (`(ny, nx)` for a planar arm),
    /// in place of `labels_rle`. `resolution`: the cell edge (m); `bounds`:
    /// `((xmin, xmax), (ymin, ymax), (zmin, zmax))`. In the failure's mode (`with_mode`): for a
    /// locked or braked joint the post-failure grid labels what the arm reaches as stable.
    /// Releases the GIL; Ctrl-C stops it.
    #[pyo3(signature = (resolution=None, bounds=None, samples=None, rounds=12, seed=1))]
    fn workspace<'py>(
        &self,
        py: Python<'py>,
        resolution: Option<f64>,
        bounds: Option<[(f64, f64); 3]>,
        samples: Option<usize>,
        rounds: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let opts = volume_options(resolution, bounds, samples, rounds, seed);
        let start = std::time::Instant::now();
        let w = self.run(py, move |failure, stop| {
            freeswing::workspace::workspace(failure, &opts, &|_, _| stop.check())
                .map_err(|e| to_py(e.into()))
        })?;
        volume::workspace_dict(py, &w, start.elapsed().as_secs_f64())
    }

    /// Part `index` (from 1) of `count` of `workspace`'s work (a share of every round's
    /// samples), as a dict of plain data (the part document of docs/json.md; it pickles, so a
    /// Dask worker can hand it back); `merge_workspace(parts, ...)` with the same options joins
    /// every part of one count into exactly `workspace`'s result.
    #[pyo3(signature = (index, count, resolution=None, bounds=None, samples=None, rounds=12, seed=1))]
    #[allow(clippy::too_many_arguments)]
    fn workspace_part<'py>(
        &self,
        py: Python<'py>,
        index: usize,
        count: usize,
        resolution: Option<f64>,
        bounds: Option<[(f64, f64); 3]>,
        samples: Option<usize>,
        rounds: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let shard = Shard::new(index, count).map_err(|e| to_py(e.into()))?;
        let opts = volume_options(resolution, bounds, samples, rounds, seed);
        let part = self.run(py, move |failure, stop| {
            freeswing::workspace::workspace_part(failure, &opts, shard, &|_, _| stop.check())
                .map_err(|e| to_py(e.into()))
        })?;
        document(py, &part)
    }

    /// The workspace every part of one count makes together (`workspace_part`'s dicts, in any
    /// order), with the options they were computed with: exactly `workspace`'s result. Raises
    /// `ValueError` for a missing or repeated part and for a part of another arm, failure or
    /// options.
    #[pyo3(signature = (parts, resolution=None, bounds=None, samples=None, rounds=12, seed=1))]
    #[allow(clippy::too_many_arguments)]
    fn merge_workspace<'py>(
        &self,
        py: Python<'py>,
        parts: Vec<Bound<'py, PyAny>>,
        resolution: Option<f64>,
        bounds: Option<[(f64, f64); 3]>,
        samples: Option<usize>,
        rounds: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let parts: Vec<WorkspacePart> = parts
            .iter()
            .map(|p| volume::from_document(py, p, "workspace part"))
            .collect::<PyResult<_>>()?;
        let opts = volume_options(resolution, bounds, samples, rounds, seed);
        let start = std::time::Instant::now();
        let w = self.run(py, move |failure, stop| {
            freeswing::workspace::merge_workspace(failure, &opts, parts, &|_, _| stop.check())
                .map_err(|e| to_py(e.into()))
        })?;
        volume::workspace_dict(py, &w, start.elapsed().as_secs_f64())
    }
}
