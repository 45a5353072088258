"""rollaxis from Python: powertrain mounting systems designed by torque roll axis decoupling.

The functions return what the command of the same name prints with ``--json`` (the same report,
so the same numbers), with arrays as numpy arrays:

- ``Design.default()``, ``Design.load(path)``, ``Design.from_toml(text)``, ``design.to_toml()``
- ``modes(design)``: natural modes and kinetic energy distribution (coupled and sub-systems)
- ``frf(design, f_min_hz, f_max_hz, points, torque_n_m)``: powertrain spectra, complex, SI
- ``solve(design, preset=..., condition=..., solved=..., fix=...)``: decoupled mount locations
- ``sweep(vary, preset=..., kernel=..., condition=..., solved=..., lhs=..., random=...)``: a
  ``pyarrow.Table`` of every root
- ``kernels()`` and ``kernel(name)``: the generated closed-form kernels on numpy columns

A refused design raises ``DesignError`` (a ``ValueError``) naming the field; any other refused
input raises ``ValueError`` naming the argument.
"""

from ._rollaxis import (
    Design,
    DesignError,
    Kernel,
    __version__,
    frf,
    kernel,
    kernels,
    modes,
    solve,
    sweep,
)

__all__ = [
    "Design",
    "DesignError",
    "Kernel",
    "__version__",
    "frf",
    "kernel",
    "kernels",
    "modes",
    "solve",
    "sweep",
]
