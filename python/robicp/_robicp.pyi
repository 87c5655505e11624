"""Type stubs of robicp's C++ extension (robicp._robicp), for editors and type checkers."""
import os
from typing import Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

PathLike = Union[str, os.PathLike]
ArrayLike = npt.ArrayLike


class Error(RuntimeError):
    """Base of every error robicp raises."""


class FileError(Error, OSError):
    """A malformed, truncated or unreadable file."""
    file: str
    where: str  # "line 12", "byte 4096" or ""


class ConfigError(Error, ValueError):
    """An unknown module or parameter, or a value out of range, in a configuration."""


class Cloud:
    """A point cloud: float32 points, optional normals, named descriptors."""
    def __init__(self, points: ArrayLike, normals: Optional[ArrayLike] = None,
                 descriptors: Optional[Dict[str, ArrayLike]] = None) -> None: ...
    @property
    def points(self) -> npt.NDArray[np.float32]: ...  # (N, 3) view, no copy
    @property
    def normals(self) -> Optional[npt.NDArray[np.float32]]: ...  # (N, 3) view or None
    @property
    def descriptors(self) -> Dict[str, npt.NDArray[np.float32]]: ...  # (N,) or (N, d) views
    def __len__(self) -> int: ...
    def copy(self) -> "Cloud": ...
    def transformed(self, T: ArrayLike) -> "Cloud": ...


def read_cloud(path: PathLike) -> Cloud: ...
def write_cloud(path: PathLike, cloud: Cloud) -> None: ...


class Reference:
    """A filtered reference with its kd-tree (Pipeline.prepare_reference)."""
    @property
    def cloud(self) -> Cloud: ...
    @property
    def filter_seconds(self) -> float: ...
    @property
    def kdtree_seconds(self) -> float: ...
    def __len__(self) -> int: ...


class Result:
    """One registration's outcome (reading -> reference)."""
    @property
    def transform(self) -> npt.NDArray[np.float64]: ...  # (4, 4)
    @property
    def scale(self) -> float: ...
    @property
    def status(self) -> str: ...  # "converged", "max-iterations", "failed"
    @property
    def ok(self) -> bool: ...
    @property
    def message(self) -> str: ...
    @property
    def iterations(self) -> int: ...
    @property
    def degenerate(self) -> bool: ...
    @property
    def inlier_ratio(self) -> float: ...
    @property
    def reading_points(self) -> int: ...
    @property
    def reference_points(self) -> int: ...
    @property
    def covariance(self) -> Optional[npt.NDArray[np.float64]]: ...  # (6, 6)
    @property
    def times(self) -> Dict[str, float]: ...  # seconds per stage and "total"
    @property
    def weights(self) -> Optional[npt.NDArray[np.float32]]: ...  # (M,) with register(weights=True)
    @property
    def pairs(self) -> Optional[npt.NDArray[np.int32]]: ...  # (M, 2): reading index, reference index
    @property
    def reading(self) -> Optional[Cloud]: ...  # the filtered reading
    @property
    def iterations_trace(self) -> Optional[List[Tuple[npt.NDArray[np.float64], npt.NDArray[np.float32],
                                                      npt.NDArray[np.int32]]]]: ...  # register(iterations=True)


class Pipeline:
    """An ICP pipeline configured by libpointmatcher's YAML names."""
    @staticmethod
    def from_yaml(source: PathLike) -> "Pipeline": ...
    @staticmethod
    def default() -> "Pipeline": ...
    @staticmethod
    def paper(filter: str, parameter: Optional[float] = None, base: Optional["Pipeline"] = None) -> "Pipeline": ...
    threads: int
    @property
    def modules(self) -> Dict[str, Union[str, List[str]]]: ...
    def prepare_reference(self, reference: Cloud, seed: int = 1) -> Reference: ...
    def filter_reading(self, reading: Cloud, seed: int = 1) -> Cloud: ...
    def align(self, filtered_reading: Cloud, reference: Reference, initial: Optional[ArrayLike] = None, *,
              weights: bool = False, iterations: bool = False) -> Result: ...
    def register(self, reference: Union[Cloud, Reference], reading: Cloud, initial: Optional[ArrayLike] = None, *,
                 seed: int = 1, weights: bool = False, iterations: bool = False) -> Result: ...


__version__: str


def default_config() -> str: ...
def random_perturbation(seed: int, max_translation: float = 1.0,
                        max_angle_deg: float = 25.0) -> npt.NDArray[np.float64]: ...
def transform_errors(a: ArrayLike, b: ArrayLike) -> Tuple[float, float]: ...
def paper_filters() -> List[str]: ...
def paper_parameter(filter: str) -> Optional[float]: ...
