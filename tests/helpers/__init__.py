"""Helpers shared by the test modules: paths, the spherio command, synthetic inputs and checks. Nothing here is a
test module (no name starts with ``test_``), so pytest collects nothing from it; test modules import from here,
never from one another or from a conftest.py."""
