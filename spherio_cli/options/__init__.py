"""The option-file interface (the manual, section II; aread() in SPheRIO).

``grammar`` reads the statements with their positions, ``keywords`` is the table of every keyword, ``presets``
holds the ibugflg modes as data, and ``config`` turns it all into a frozen, validated :class:`Config`.
"""

from .config import Config, defaults, load, loads

__all__ = ["Config", "defaults", "load", "loads"]
