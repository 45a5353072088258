from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt
import pyarrow

__version__: str

Range = Union[str, Tuple[float, float]]
# "lo:hi" / (lo, hi) for every solved γ; "name=lo:hi" / {name: range} for one solved value.
Bounds = Union[Range, Mapping[str, Range]]

class DesignError(ValueError):
    """A design file or text was refused; the message names the field and the reason."""

class Design:
    """A validated design (the TOML design file of every command), SI units."""

    @staticmethod
    def default() -> "Design":
        """The embedded default: the paper's Table 1 with the Example I layout."""
    @staticmethod
    def load(path: Union[str, PathLike]) -> "Design":
        """Reads and validates a design file; raises DesignError naming the field."""
    @staticmethod
    def from_toml(text: str, origin: str = "<text>") -> "Design":
        """Parses and validates design TOML text; raises DesignError naming the field."""
    def to_toml(self) -> str:
        """The design as design-file TOML, which from_toml and every command read back."""
    def save(self, path: Union[str, PathLike]) -> None:
        """Writes to_toml() to path."""
    @property
    def name(self) -> str: ...
    def __eq__(self, other: object) -> bool: ...

class Kernel:
    """A generated closed-form kernel, called on one float64 column per input name."""

    @property
    def name(self) -> str: ...
    @property
    def inputs(self) -> List[str]: ...
    @property
    def outputs(self) -> List[str]: ...
    def inputs_for(self, design: Optional[Design] = None) -> List[Tuple[str, float]]:
        """The kernel's inputs for one design, by name (what `solve --kernel` hands it)."""
    def __call__(
        self,
        columns: Optional[Mapping[str, npt.NDArray[np.float64]]] = None,
        *,
        out: Optional[Dict[str, np.ndarray]] = None,
        **kwargs: npt.NDArray[np.float64],
    ) -> Dict[str, np.ndarray]:
        """lambda_rad2_per_s2 (2, n), positions_m (2, len(outputs), n), n_roots (n,),
        complex_roots, singular, non_finite_input (n,); on every core, GIL released.
        out: the dict of an earlier call for n designs, overwritten in place and returned."""

def modes(design: Optional[Design] = None) -> Dict[str, Any]:
    """frequencies_hz (12,), energy_distribution_percent (12, 12) in %, shapes (12, 12), dof,
    dominant_dof, tra_roll_mode and subsystems (the same keys, 6 modes each)."""

def frf(
    design: Optional[Design] = None,
    f_min_hz: float = 0.0,
    f_max_hz: float = 70.0,
    points: int = 701,
    torque_n_m: float = 1.0,
) -> Dict[str, Any]:
    """frequency_hz (points,), response (points, 6) complex in m and rad, magnitude_db, dof."""

def solve(
    design: Optional[Design] = None,
    preset: Optional[int] = None,
    condition: Optional[str] = None,
    solved: Optional[Sequence[str]] = None,
    fix: Optional[Mapping[str, float]] = None,
    kernel: Optional[str] = None,
    bounds: Optional[Tuple[float, float]] = None,
    family: Optional[Sequence[float]] = None,
    numeric: bool = False,
) -> Dict[str, Any]:
    """The report of `rollaxis solve --json`; each solution also has `design`: a Design."""

def sweep(
    vary: Mapping[str, Union[str, Tuple[float, float], Tuple[float, float, int]]],
    design: Optional[Design] = None,
    preset: Optional[int] = None,
    kernel: Optional[str] = None,
    condition: Optional[str] = None,
    solved: Optional[Sequence[str]] = None,
    fix: Optional[Mapping[str, float]] = None,
    lhs: Optional[int] = None,
    random: Optional[int] = None,
    seed: int = 0,
    score: bool = False,
    bounds: Optional[Union[Bounds, Sequence[Bounds]]] = None,
    top: Optional[int] = None,
    by: Optional[str] = None,
    numeric: bool = False,
    shard: Optional[Tuple[int, int]] = None,
) -> pyarrow.Table:
    """The rows of the Parquet file of the same `rollaxis sweep`, as a pyarrow.Table."""

def kernels() -> List[Dict[str, Any]]:
    """Every generated kernel, as `rollaxis solve --list-kernels --json`, plus inputs/outputs."""

def kernel(name: str) -> Kernel:
    """The kernel called name."""
