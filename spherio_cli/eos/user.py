"""ieos 99: a user EOS (eosph_override(), phsjdg1_override(), phsjdg2_override() of SPheRIO).

``set ieos 99`` and ``set usereos module:attribute`` name a Python object; the module is imported from the Python
path or from the option file's folder. The object (or, when it is a class or a function, what calling it without
arguments returns) must provide

* ``at_s(s, nB) -> State``: the exact entropy representation on numpy arrays (eosph with gf = 2 and phsjdg);

and may provide ``at_T(T, muB, muS) -> State`` (grand canonical), ``title`` (a one-line description),
``has_baryon`` (default False) and ``kernel() -> Kernel`` (its own @njit lookup data). Without ``kernel``, spherio
tabulates ``at_s`` on s in [1e-3, 1e3] fm^-3 (400 points in ln s, and 41 in n_B/s up to 0.5 when has_baryon)
for the hydro's lookups (``table.py``). A user EOS that fails (import, missing method, an exception, a NaN) stops
the run with a message naming the ``usereos`` statement (exit status 2).
"""

from __future__ import annotations

import importlib
import importlib.util
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from ..errors import Position, UserError
from .base import EOS, ArrayLike, Kernel, State, register
from .table import accuracy, tabulate

S_RANGE, NX, R_MAX, NR = (1e-3, 1e3), 400, 0.5, 41


def _import(module_name: str, folder: Path | None) -> ModuleType:
    """The module next to the option file (read afresh, so an edited file is seen) or else from the path."""
    if folder is not None:
        path = folder.joinpath(*module_name.split(".")).with_suffix(".py")
        if path.is_file():
            spec = importlib.util.spec_from_file_location(module_name, path)
            assert spec is not None and spec.loader is not None
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            return module
    return importlib.import_module(module_name)


def load_object(spec: str, where: Position, folder: Path | None = None) -> Any:
    """Import ``module:attribute``, looking in ``folder`` first (the option file's folder)."""
    module_name, _, attribute = spec.partition(":")
    try:
        module = _import(module_name, folder)
    except Exception as exc:  # user code: whatever it raises is reported to the user
        raise UserError(where, f"cannot import '{module_name}': {type(exc).__name__}: {exc}",
                        "a Python module on the path or next to the option file") from None
    try:
        return getattr(module, attribute)
    except AttributeError:
        names = [n for n in dir(module) if not n.startswith("_")]
        raise UserError(where, f"module '{module_name}' has no '{attribute}'", f"one of {', '.join(names)}") from None


@register(99)
class UserEOS(EOS):
    """ieos 99: the EOS object named by ``usereos``, tabulated for the hydro unless it brings its own kernel."""

    ieos = 99
    title = "user EOS"

    def __init__(self, usereos: str | None = None, where: Position | None = None, folder: Path | None = None,
                 **_: object):
        where = where or Position("<usereos>")
        if usereos is None:
            raise UserError(where, "ieos 99 needs the user EOS", "'set usereos module:attribute'")
        obj = load_object(usereos, where, folder)
        if callable(obj) and not hasattr(obj, "at_s"):
            obj = self._call(obj, where, usereos)
        elif isinstance(obj, type):
            obj = self._call(obj, where, usereos)
        if not callable(getattr(obj, "at_s", None)):
            raise UserError(where, f"'{usereos}' has no at_s(s, nB) method", "an object with at_s(s, nB) -> State")
        self.user = obj
        self.spec = usereos
        self.where = where
        self.title = str(getattr(obj, "title", f"user EOS {usereos}"))  # type: ignore[misc]
        self.has_baryon = bool(getattr(obj, "has_baryon", False))  # type: ignore[misc]
        self._kernel = self._make_kernel()
        if not callable(getattr(obj, "kernel", None)):
            self.lookup_rtol, self.cs2_atol = accuracy(self._kernel, self._user_state)  # type: ignore[misc]

    @staticmethod
    def _call(factory: Any, where: Position, spec: str) -> Any:
        try:
            return factory()
        except Exception as exc:  # user code
            raise UserError(where, f"calling '{spec}' failed: {type(exc).__name__}: {exc}",
                            "a class or function that takes no arguments") from None

    def _user_state(self, s: np.ndarray, nb: np.ndarray) -> State:
        try:
            st = self.user.at_s(s, nb)
            fields = {f: np.broadcast_to(np.asarray(getattr(st, f), dtype=np.float64), s.shape)
                      for f in State.__dataclass_fields__ if f != "phase"}
            phase = np.broadcast_to(np.asarray(st.phase, dtype=np.int8), s.shape)
        except Exception as exc:  # user code
            raise UserError(self.where, f"the user EOS '{self.spec}' failed in at_s: {type(exc).__name__}: {exc}",
                            "at_s(s, nB) returning a State (spherio_cli.eos.State)") from None
        bad = [f for f, a in fields.items() if not np.all(np.isfinite(a))]
        if bad:
            raise UserError(self.where, f"the user EOS '{self.spec}' returned NaN or inf in {', '.join(bad)}",
                            "finite values on s in [1e-3, 1e3] fm^-3")
        return State(**fields, phase=phase)

    def _make_kernel(self) -> Kernel:
        own = getattr(self.user, "kernel", None)
        if callable(own):
            return own()
        r_max, nr = (R_MAX, NR) if self.has_baryon else (0.0, 1)
        try:
            return tabulate(self._user_state, *S_RANGE, NX, r_max, nr)
        except ValueError as exc:
            raise UserError(self.where, f"the user EOS '{self.spec}' cannot be tabulated: {exc}",
                            "T > 0 and finite e on s in [1e-3, 1e3] fm^-3") from None

    def at_T(self, T: ArrayLike, muB: ArrayLike = 0.0, muS: ArrayLike = 0.0) -> State:
        if not callable(getattr(self.user, "at_T", None)):
            raise UserError(self.where, f"the user EOS '{self.spec}' has no at_T(T, muB, muS)",
                            "at_T for grand-canonical states (only at_s is needed by the hydro)")
        return self.user.at_T(T, muB, muS)

    def kernel(self) -> Kernel:
        return self._kernel

    def checks(self) -> list[str]:
        how = "its own kernel" if callable(getattr(self.user, "kernel", None)) else (
            f"tabulated: {self._kernel.table.shape[2]} x {self._kernel.table.shape[1]} points, e, P, T within "
            f"{self.lookup_rtol:.1e} (relative) half-way between them")
        return [f"ieos 99: {self.title} ({self.spec}), {how}"]
