"""ieos 99: a user EOS (eosph_override(), phsjdg1_override(), phsjdg2_override() of SPheRIO).

``set ieos 99`` and ``set usereos module:attribute`` name a Python object; the module is read from the option
file's folder (afresh at each run; that folder is on the import path while it loads, so modules there can import
each other) or else imported from the Python path. The object (or, when it is a class or a function, what calling
it without arguments returns) must provide

* ``at_s(s, nB) -> State``: the exact entropy representation on numpy arrays (eosph with gf = 2 and phsjdg);

and may provide ``at_T(T, muB, muS) -> State`` (grand canonical, for ``spherio eos show/plot``), ``title`` (a
one-line description) and ``has_baryon`` (default False). spherio tabulates ``at_s`` on s in [1e-3, 1e3] fm^-3 (400
points in ln s, and 101 in n_B/s up to 0.25 when has_baryon) for the hydro's lookups (``table.py``), after checking
what it returns: finite real fields of the right shape, T > 0, e > 0, 0 <= c_s^2 <= 1, a phase 0, 1 or 2, T and e
not falling as s grows, and the Euler relation e + P = T s + mu_B n_B + mu_S n_S to 1e-6; the table must then
reproduce ``at_s`` to 1e-3. A user EOS that fails (import, missing method, an exception, sys.exit, a check above)
stops the run with a message naming the ``usereos`` statement (exit status 2).
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from ..errors import Position, UserError, interruption
from .base import EOS, HADRONIC, MIXED, QGP, ArrayLike, Kernel, State, register
from .table import accuracy, tabulate

S_RANGE, NX, R_MAX, NR = (1e-3, 1e3), 400, 0.25, 101


def _import(module_name: str, folder: Path | None) -> ModuleType:
    """The module next to the option file (read afresh, so an edited file is seen; the folder is on the import
    path meanwhile) or else from the path."""
    if folder is None:
        return importlib.import_module(module_name)
    sys.path.insert(0, str(folder))
    try:
        path = folder.joinpath(*module_name.split(".")).with_suffix(".py")
        if "." not in module_name and path.is_file():
            spec = importlib.util.spec_from_file_location(module_name, path)
            assert spec is not None and spec.loader is not None
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            return module
        return importlib.import_module(module_name)
    finally:
        sys.path.remove(str(folder))


def guard(where: Position, what: str, expected: str, call: Callable[[], Any]) -> Any:
    """Run user code; whatever it raises (sys.exit included) becomes a UserError at ``where``, the statement that
    named the code (usereos, usertransport)."""
    try:
        return call()
    except KeyboardInterrupt:
        raise
    except BaseException as exc:  # user code: every failure, SystemExit too, is reported to the user
        if (second := interruption(exc)) is not None:  # a second signal, inside a C extension's callback
            raise second from None
        raise UserError(where, f"{what}: {type(exc).__name__}: {exc}", expected) from None


def load_object(spec: str, where: Position, folder: Path | None = None) -> Any:
    """Import ``module:attribute``, looking in ``folder`` first (the option file's folder)."""
    module_name, _, attribute = spec.partition(":")
    module = guard(where, f"cannot import '{module_name}'", "a Python module on the path or next to the option file",
                    lambda: _import(module_name, folder))
    if not hasattr(module, attribute):
        names = [n for n in dir(module) if not n.startswith("_")]
        raise UserError(where, f"module '{module_name}' has no '{attribute}'", f"one of {', '.join(names)}")
    return getattr(module, attribute)


@register(99)
class UserEOS(EOS):
    """ieos 99: the EOS object named by ``usereos``, checked and tabulated for the hydro."""

    ieos = 99
    title = "user EOS"

    def __init__(self, usereos: str | None = None, where: Position | None = None, folder: Path | None = None,
                 **_: object):
        where = where or Position("<usereos>")
        if usereos is None:
            raise UserError(where, "ieos 99 needs the user EOS", "'set usereos module:attribute'")
        self.spec, self.where = usereos, where
        obj = load_object(usereos, where, folder)
        if isinstance(obj, type) or (callable(obj) and not hasattr(obj, "at_s")):
            obj = guard(where, f"calling '{usereos}' failed", "a class or function that takes no arguments", obj)
        if not callable(getattr(obj, "at_s", None)):
            raise UserError(where, f"'{usereos}' has no at_s(s, nB) method", "an object with at_s(s, nB) -> State")
        self.user = obj
        self.title = guard(where, f"reading the title of '{usereos}' failed", "a str title",  # type: ignore[misc]
                            lambda: str(getattr(obj, "title", f"user EOS {usereos}")))
        flag = guard(where, f"reading has_baryon of '{usereos}' failed", "True or False",
                      lambda: getattr(obj, "has_baryon", False))
        if not isinstance(flag, (bool, np.bool_)):
            raise UserError(where, f"has_baryon of '{usereos}' is {flag!r}", "True or False")
        self.has_baryon = bool(flag)  # type: ignore[misc]
        r_max, nr = (R_MAX, NR) if self.has_baryon else (0.0, 1)
        try:
            self._kernel = tabulate(self._user_state, *S_RANGE, NX, r_max, nr)
        except ValueError as exc:
            raise self._error(f"cannot be tabulated: {exc}", "T > 0 and finite e on s in [1e-3, 1e3] fm^-3") from None
        self.lookup_rtol, self.cs2_atol = accuracy(self._kernel, self._user_state)  # type: ignore[misc]
        if self.lookup_rtol > 1e-3:
            raise self._error(f"is not reproduced by its table (e, P, T differ by {self.lookup_rtol:.1e} half-way "
                              f"between grid points; {NX} points in ln s, {nr} in n_B/s)",
                              "an EOS smooth in ln s and n_B/s (a first-order transition is fine)")

    def _error(self, problem: str, expected: str) -> UserError:
        return UserError(self.where, f"the user EOS '{self.spec}' {problem}", expected)

    def _checked(self, st: Any, shape: tuple[int, ...], method: str) -> State:
        """A State from what user code returned, or a UserError saying what is wrong with it."""
        expected = f"{method} returning a State (spherio_cli.eos.State) of finite, real fields"
        fields = {}
        for name in State.__dataclass_fields__:
            def field_of(name: str = name) -> np.ndarray:
                return np.asarray(getattr(st, name))

            value = guard(self.where, f"the user EOS '{self.spec}' {method} gave no '{name}'", expected, field_of)
            if np.iscomplexobj(value) or value.dtype.kind not in "biuf":
                raise self._error(f"returned {value.dtype} values in {name}", expected)
            try:
                fields[name] = np.broadcast_to(value.astype(np.float64), shape).copy()
            except ValueError:
                raise self._error(f"returned {name} of shape {value.shape} for input of shape {shape}",
                                  expected) from None
        bad = [f for f, a in fields.items() if not np.all(np.isfinite(a))]
        if bad:
            raise self._error(f"returned NaN or inf in {', '.join(bad)}", "finite values on s in [1e-3, 1e3] fm^-3")
        phase = fields.pop("phase")
        if not np.all(np.isin(phase, (HADRONIC, MIXED, QGP))):
            odd = sorted({float(p) for p in phase.ravel()} - {0.0, 1.0, 2.0})
            raise self._error(f"returned the phase {', '.join(f'{p:g}' for p in odd[:5])}",
                              "phases 0 (hadronic), 1 (mixed) or 2 (QGP)")
        return State(**fields, phase=phase.astype(np.int8))

    def _user_state(self, s: np.ndarray, nb: np.ndarray) -> State:
        shape = np.shape(s)
        raw = guard(self.where, f"the user EOS '{self.spec}' failed in at_s", "at_s(s, nB) returning a State",
                     lambda: self.user.at_s(np.array(s, dtype=np.float64), np.array(nb, dtype=np.float64)))
        st = self._checked(raw, shape, "at_s(s, nB)")
        if not (np.all(st.T > 0) and np.all(st.e > 0)):
            raise self._error("returned T <= 0 or e <= 0", "T > 0 and e > 0 on s in [1e-3, 1e3] fm^-3")
        if not np.all((st.cs2 >= 0) & (st.cs2 <= 1)):
            raise self._error(f"returned c_s^2 in [{st.cs2.min():.3g}, {st.cs2.max():.3g}]", "0 <= c_s^2 <= 1")
        euler = np.abs(st.e + st.P - st.T * s - st.muB * nb - st.muS * st.nS) / (st.e + np.abs(st.P))
        if euler.max() > 1e-6:
            raise self._error(f"breaks e + P = T s + mu_B n_B + mu_S n_S by {euler.max():.1e} (relative)",
                              "a thermodynamically consistent EOS: P, e, T, mu at the given s and n_B")
        if s.ndim == 2 and s.shape[1] > 1 and (np.any(np.diff(st.T, axis=1) < 0) or np.any(np.diff(st.e, axis=1) <= 0)):
            raise self._error("has T or e falling as s grows", "T and e that do not decrease with s at fixed n_B/s")
        return st

    def at_T(self, T: ArrayLike, muB: ArrayLike = 0.0, muS: ArrayLike = 0.0) -> State:
        if not callable(getattr(self.user, "at_T", None)):
            raise self._error("has no at_T(T, muB, muS)", "at_T for grand-canonical states (the hydro needs at_s only)")
        t = np.asarray(T, dtype=np.float64)
        raw = guard(self.where, f"the user EOS '{self.spec}' failed in at_T", "at_T(T, muB, muS) returning a State",
                     lambda: self.user.at_T(t.copy(), muB, muS))
        st = self._checked(raw, t.shape, "at_T(T, muB, muS)")
        if not np.all(st.s > 0):
            raise self._error("returned s <= 0 from at_T", "s > 0 at T > 0")
        return st

    def kernel(self) -> Kernel:
        return self._kernel

    def checks(self) -> list[str]:
        tab = self._kernel.table
        return [f"ieos 99: {self.title} ({self.spec}), tabulated: {tab.shape[2]} x {tab.shape[1]} points, e, P, T "
                f"within {self.lookup_rtol:.1e} (relative) half-way between them"]
