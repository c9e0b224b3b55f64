"""The progress bars of a terminal run (tqdm on stderr): the batch's events and the hydro steps of one long event.

Shown when stderr is a terminal and the run is not ``--quiet`` (the callers decide). tqdm sizes a bar to the
terminal's width; a terminal that reports no width (0 columns: a pseudo-terminal opened without a size, as
script(1), some remote shells and editors' terminals give) gets :data:`FALLBACK_COLUMNS` x :data:`FALLBACK_ROWS`:
tqdm takes the reported 0 x 0 and draws nothing at all.
"""

from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from tqdm import tqdm

FALLBACK_COLUMNS, FALLBACK_ROWS = 100, 24


def bar(**options: Any) -> tqdm:
    """A tqdm bar on stderr (``options`` as tqdm takes them: total, unit, desc, leave, ...)."""
    from tqdm import tqdm

    try:
        columns = os.get_terminal_size(sys.stderr.fileno()).columns
    except (OSError, ValueError):
        columns = 0
    if columns > 0:
        return tqdm(file=sys.stderr, dynamic_ncols=True, **options)
    return tqdm(file=sys.stderr, ncols=FALLBACK_COLUMNS, nrows=FALLBACK_ROWS, **options)
