"""ieos 99: a user EOS named as module:attribute, found next to the option file, tabulated for the hydro."""

from __future__ import annotations

import numpy as np
import pytest

import spherio_cli
from spherio_cli.eos import build
from spherio_cli.errors import OptionsError, UserError
from spherio_cli.options import load, loads

from ..helpers.eos import hermite_T_bound
from ..helpers.paths import ROOT

GOOD = '''
import numpy as np
from spherio_cli.eos import State

class Gas:
    title = "test gas"
    def at_s(self, s, nB=0.0):
        t = np.cbrt(np.asarray(s) / 40.0)
        z = np.zeros_like(t)
        return State(T=t, muB=z, muS=z, e=30 * t**4, P=10 * t**4, s=40 * t**3, nB=z, nS=z,
                     cs2=z + 1 / 3, phase=np.zeros(t.shape, dtype=np.int8))
'''


def write(tmp_path, module: str, body: str, usereos: str):
    (tmp_path / f"{module}.py").write_text(body)
    path = tmp_path / "u.optns"
    path.write_text(f"set ieos 99\nset usereos {usereos}\n")
    return path


def test_a_user_eos_next_to_the_option_file_is_imported_and_tabulated(tmp_path):
    eos = build(load(write(tmp_path, "mygas", GOOD, "mygas:Gas")))
    s = np.geomspace(0.01, 100.0, 101)
    st = eos.at_s(s)
    np.testing.assert_allclose(st.T, np.cbrt(s / 40.0), rtol=hermite_T_bound(eos.kernel().par[1]))
    np.testing.assert_allclose(st.e, 30 * st.T**4, rtol=eos.lookup_rtol)
    assert "test gas" in eos.checks()[0] and eos.lookup_rtol < 1e-6


def test_the_example_conformal_eos_gives_1_GeV_per_fm3_at_153_MeV():
    # PHYSICS.md 3.5: c = 4.63323, T = 153.334 MeV -> e = 1.000 GeV/fm^3 (quoted to 4 digits)
    eos = build(loads("set ieos 99 set usereos conformal_eos:ConformalEOS", str(ROOT / "optns" / "c.optns")))
    st = eos.at_e(np.array([1.0]))
    assert st.T[0] == pytest.approx(0.153334, abs=0.5e-6 + 1e-6)


@pytest.mark.parametrize(("body", "usereos", "needle"), [
    (GOOD, "nosuchmodule_xyz:Gas", "cannot import 'nosuchmodule_xyz'"),
    (GOOD, "mygas:Gaz", "module 'mygas' has no 'Gaz'"),
    ("raise RuntimeError('broken on import')\n", "mygas:Gas", "RuntimeError: broken on import"),
    ("class Gas:\n    pass\n", "mygas:Gas", "has no at_s(s, nB) method"),
    ("class Gas:\n    def at_s(self, s, nB=0.0):\n        raise ValueError('nope')\n", "mygas:Gas",
     "failed in at_s: ValueError: nope"),
    (GOOD.replace("e=30 * t**4", "e=np.nan * t"), "mygas:Gas", "returned NaN or inf in e"),
    ("def Gas(x):\n    return x\n", "mygas:Gas", "calling 'mygas:Gas' failed"),
    ("import sys\nsys.exit(0)\n", "mygas:Gas", "SystemExit"),
    (GOOD.replace("cs2=z + 1 / 3", "cs2=z + 5"), "mygas:Gas", "returned c_s^2 in [5, 5]"),
    (GOOD.replace("phase=np.zeros(t.shape, dtype=np.int8)", "phase=np.full(t.shape, 7)"), "mygas:Gas",
     "returned the phase 7;"),
    (GOOD.replace("e=30 * t**4", "e=300 * t**4"), "mygas:Gas", "breaks e + P = T s"),
    (GOOD.replace("e=30 * t**4", "e=30 * t**4 + 0j"), "mygas:Gas", "complex128 values in e"),
    (GOOD.replace("e=30 * t**4", "e=np.ones(3)"), "mygas:Gas", "returned e of shape (3,)"),
    (GOOD.replace('    title = "test gas"', '    @property\n    def title(self):\n        raise ValueError("t")'),
     "mygas:Gas", "reading the title of 'mygas:Gas' failed"),
    (GOOD.replace('    title = "test gas"', "    has_baryon = [1, 2]"), "mygas:Gas", "has_baryon of 'mygas:Gas' is"),
])
def test_user_eos_mistakes_name_the_usereos_statement(tmp_path, body, usereos, needle):
    path = write(tmp_path, "mygas", body, usereos)
    with pytest.raises(UserError) as info:
        build(load(path))
    message = str(info.value)
    assert message.startswith(f"{path}:2:13: ") and needle in message, message


def test_option_rules_of_usereos(optns):
    with pytest.raises(OptionsError, match="ieos 99 needs the user EOS"):
        load(optns("set ieos 99\n"))
    with pytest.raises(OptionsError, match="is not module:attribute"):
        load(optns("set usereos not-a-module\n"))
    c = load(optns("set usereos m:Gas\n"))
    assert any("'usereos' is given but ieos is not 99" in w for w in c.warnings)


def test_a_run_with_a_user_eos_logs_it(tmp_path):
    path = write(tmp_path, "mygas", GOOD, "mygas:Gas")
    overrides = ["seed=1", "icomode=06", "idimension=2", "nzico=1", "taumax=1.5", "freezeout=off"]
    result = spherio_cli.run(load(path, overrides), tmp_path / "out")
    assert result.complete and result.events_done == 1  # a Bjorken slab through the EOS (hydro only)
    assert "loadeos: ieos 99: test gas (mygas:Gas), tabulated" in (tmp_path / "out" / "ztr.data").read_text()


def test_usereos_from_the_command_line_is_found_next_to_the_option_file_and_may_import_siblings(tmp_path):
    (tmp_path / "helper_consts.py").write_text("K = 40.0\n")
    body = GOOD.replace("import numpy as np", "import numpy as np\nfrom helper_consts import K")
    (tmp_path / "sibling.py").write_text(body.replace("/ 40.0", "/ K"))
    path = tmp_path / "u.optns"
    path.write_text("set ieos 99\n")
    eos = build(load(path, ["usereos=sibling:Gas"]))
    bound = hermite_T_bound(eos.kernel().par[1])
    np.testing.assert_allclose(eos.at_s(np.array([1.0])).T, np.cbrt(1 / 40.0), rtol=bound)
