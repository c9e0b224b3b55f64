"""The version of spherio, in one place (a leaf: every layer may read it)."""

__version__ = "0.1.0"
