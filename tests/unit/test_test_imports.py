"""The tests are independent modules: no test module imports another test module (one whose last name starts with
``test_``) or a conftest.py, so that each can be run, moved or deleted alone; what they share is in tests/helpers/.
The check reads the imports of every .py file under tests/ (the test modules, the helpers, the conftest.py) with
``ast``, imports inside functions included, and is itself tested on made-up sources that do import a test module or
a conftest."""

from __future__ import annotations

import ast

import pytest

from ..helpers.paths import ROOT

TESTS = ROOT / "tests"


def _is_test_module(name: str) -> bool:
    return name.startswith("test_") or name == "conftest"


def forbidden_imports(source: str, filename: str = "<source>") -> list[str]:
    """The imports in source of a test module or a conftest, each as 'line: statement'."""
    found = []
    for node in ast.walk(ast.parse(source, filename)):
        if isinstance(node, ast.Import):
            bad = [a.name for a in node.names if _is_test_module(a.name.rsplit(".", 1)[-1])]
        elif isinstance(node, ast.ImportFrom):
            module = node.module or ""
            if module and _is_test_module(module.rsplit(".", 1)[-1]):
                bad = [module]
            elif node.level > 0 or module.split(".")[0] == "tests":  # from . import test_x, from tests.unit import ...
                bad = [a.name for a in node.names if _is_test_module(a.name)]
            else:
                bad = []
        else:
            continue
        if bad:
            found.append(f"{node.lineno}: {ast.unparse(node)}")
    return found


@pytest.mark.parametrize("source", [
    "from .test_cli import spherio\n",
    "from ..conftest import AUAU, ROOT\n",
    "from ...conftest import ROOT\n",
    "from . import test_eos_contract as contract\n",
    "from .. import conftest\n",
    "from tests.unit.analysis.test_flow import generate\n",
    "from tests.unit import test_plots\n",
    "import tests.integration.test_cli\n",
    "import conftest\n",
    "from conftest import ROOT\n",
    "def test_x():\n    import numpy as np\n\n    from ..unit.test_plots import write_run\n",
])
def test_the_check_flags_an_import_of_a_test_module_or_a_conftest(source):
    assert len(forbidden_imports(source)) == 1, source


@pytest.mark.parametrize("source", [
    "from ..helpers.cli import SPHERIO, spherio\n",
    "from ...helpers.points import HET, HXY\n",
    "from .. import helpers\n",
    "import pytest\nimport numpy as np\n",
    "from spherio_cli.eos import build\n",
    "x = 'from .test_cli import spherio'\n",
])
def test_the_check_passes_imports_of_helpers_and_libraries(source):
    assert forbidden_imports(source) == [], source


def test_no_test_module_imports_another_test_module_or_a_conftest():
    files = sorted(TESTS.rglob("*.py"))
    assert TESTS / "unit" / "test_test_imports.py" in files and len([f for f in files if f.name[:5] == "test_"]) > 50
    found = [f"{path.relative_to(ROOT)}:{line}" for path in files
             for line in forbidden_imports(path.read_text(encoding="utf-8"), str(path))]
    assert found == [], "import the shared code from tests/helpers/ instead:\n" + "\n".join(found)
