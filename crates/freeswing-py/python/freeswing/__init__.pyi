"""Type stubs of freeswing (the extension module ``freeswing._freeswing``)."""

from os import PathLike
from typing import Literal, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike

def load(
    source: Union[str, PathLike[str]],
    tip: Optional[str] = None,
    branch_q: Optional[Mapping[str, float]] = None,
    gravity: Optional[Sequence[float]] = None,
    freeze_mimic: bool = False,
    exact_torque: bool = False,
) -> Arm:
    """Loads an arm: a TOML or URDF arm file, or an embedded arm's name (``embedded_arms()``).

    ``tip``: URDF arms, the link at the chain's tip; ``branch_q``: values of movable joints off
    the chain (fingers), lumped rigidly; ``gravity``: physical gravity in the base frame, m/s^2;
    ``exact_torque``: keep the exact model of a base joint whose gravity torque is negligible
    (by default gravity is turned onto its axis and the joint is neutral).
    Raises ``ValueError`` naming the file, field and problem.
    """

def embedded_arms() -> list[str]:
    """The names of the arms built into the library."""

Bounds = Tuple[Tuple[float, float], Tuple[float, float], Tuple[float, float]]

def locate(regions: dict, point: Sequence[float]) -> Optional[str]:
    """The label of the region of ``regions`` (``Failure.regions``' dict) holding ``point``
    (x, y, or x, y, z in the slice), or ``None``; ``ValueError`` for a point off the slice."""

def merge(parts: Sequence[dict]) -> dict:
    """The report every part of one count makes together (``Arm.report_part``'s dicts, any
    order): exactly ``Arm.report``'s result. ``ValueError`` for a missing or repeated part and
    for parts of other arms or options."""

class Arm:
    """A serial arm loaded by ``load``."""

    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def joint_names(self) -> list[Optional[str]]: ...
    @property
    def limits(self) -> list[Optional[Tuple[float, float]]]: ...
    @property
    def total_mass(self) -> float: ...
    @property
    def reach(self) -> Optional[float]: ...
    def info(self) -> dict:
        """The arm's description: ``freeswing info --json``'s keys."""
    def gravity(self, q: ArrayLike) -> npt.NDArray[np.float64]:
        """Gravity torques g(q), shape (dof,), or (N, dof) for an (N, dof) batch."""
    def gravity_gradient(self, q: ArrayLike) -> npt.NDArray[np.float64]:
        """dg_i/dq_j, shape (dof, dof), or (N, dof, dof) for a batch."""
    def torque_hessian(self, q: ArrayLike, failed_joint: int) -> npt.NDArray[np.float64]:
        """d^2 tau_K / dq_i dq_j of joint ``failed_joint`` (from 1), (dof, dof) or (N, dof, dof)."""
    def failure(
        self, joint: int, torque_bound: Optional[float] = None, ignore_limits: bool = False
    ) -> Failure:
        """The failure of joint ``joint`` (from 1); ``torque_bound``: a partial failure;
        ``ignore_limits``: the paper's model, no limits and no stops."""
    def report(
        self,
        resolution: Optional[float] = None,
        bounds: Optional[Bounds] = None,
        samples: Optional[int] = None,
        rounds: int = 12,
        seed: int = 1,
        ignore_limits: bool = False,
    ) -> dict:
        """The failure-tolerance report: ``freeswing report --json``'s keys."""
    def report_part(
        self,
        index: int,
        count: int,
        resolution: Optional[float] = None,
        bounds: Optional[Bounds] = None,
        samples: Optional[int] = None,
        rounds: int = 12,
        seed: int = 1,
        ignore_limits: bool = False,
    ) -> dict:
        """Part ``index`` of ``count`` of the report, as plain data for ``merge``."""

class Failure:
    """One joint's failure of an arm (``Arm.failure``), as the library's ``Failure``."""

    @property
    def joint(self) -> int: ...
    @property
    def torque_bound(self) -> float: ...
    @property
    def ignore_limits(self) -> bool: ...
    def with_torque_bound(self, bound: float) -> Failure:
        """The same failure as a partial one: the joint still holds ``|tau| <= bound``."""
    def solve(
        self,
        point: Sequence[float],
        numeric: bool = False,
        starts: Optional[int] = None,
        seed: Optional[int] = None,
        witnesses: int = 5,
        intervals: bool = False,
    ) -> dict:
        """Every rest reaching ``point`` (x, y or x, y, z): ``freeswing solve --json``'s keys
        (``intervals=True``: the interval search first, as ``--intervals``)."""
    def map(
        self,
        grid: int = 160,
        extent: Optional[Tuple[float, float, float, float]] = None,
        counts: Literal["stable", "all"] = "stable",
        numeric: bool = False,
        starts: Optional[int] = None,
        seed: Optional[int] = None,
    ) -> npt.NDArray[np.uint8]:
        """Solution counts per cell centre, shape (grid, grid), rows from the bottom."""
    def trace(
        self,
        plane: Union[str, Tuple[float, float, float, float], None] = None,
        starts: int = 64,
        aimed: int = 16,
        seed: int = 1,
    ) -> dict:
        """Boundary curves by continuation (in the slice ``plane`` of a spatial arm):
        ``freeswing trace --json``'s keys."""
    def regions(
        self,
        plane: Union[str, Tuple[float, float, float, float], None] = None,
        trace_starts: int = 64,
        aimed: int = 16,
        starts: int = 200,
        seed: int = 1,
        with_stability: bool = False,
        merge_equal: bool = False,
        max_regions: int = 2000,
    ) -> dict:
        """The regions between the curves with their counts: ``freeswing regions --json``'s keys."""
    def workspace(
        self,
        resolution: Optional[float] = None,
        bounds: Optional[Bounds] = None,
        samples: Optional[int] = None,
        rounds: int = 12,
        seed: int = 1,
        mode: str = "free",
        lock_values: Optional[int] = None,
    ) -> dict:
        """The post-failure voxel workspace and the healthy one: ``freeswing workspace --json``'s
        keys, each fill's ``labels`` a uint8 array (nz, ny, nx), or (ny, nx) for a planar arm.
        ``mode``: ``"free"``, ``"locked=A"`` or ``"locked"`` (``lock_values`` swept over the
        limits), as ``--failure`` (docs/failure-modes.md)."""
    def workspace_part(
        self,
        index: int,
        count: int,
        resolution: Optional[float] = None,
        bounds: Optional[Bounds] = None,
        samples: Optional[int] = None,
        rounds: int = 12,
        seed: int = 1,
    ) -> dict:
        """Part ``index`` of ``count`` of the workspace's samples, as plain data for
        ``merge_workspace``."""
    def merge_workspace(
        self,
        parts: Sequence[dict],
        resolution: Optional[float] = None,
        bounds: Optional[Bounds] = None,
        samples: Optional[int] = None,
        rounds: int = 12,
        seed: int = 1,
    ) -> dict:
        """The workspace every part of one count makes together, with the options they were
        computed with: exactly ``workspace``'s result."""
