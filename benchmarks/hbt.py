"""HBT (issue 9's figure): the wall time of the HBT radii (evghbt, 6 K_T bins, the defaults) for the default job's
Au+Au event, its freeze-out surface computed first (not timed).

``python benchmarks/hbt.py`` prints it; ``bench()`` returns the dict benchmarks/run.py merges into its table.
"""

from __future__ import annotations

import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def bench(repeat: int = 3) -> dict[str, float]:
    from spherio_cli import pipeline
    from spherio_cli.hbt import evghbt
    from spherio_cli.options import load

    c = load(ROOT / "optns" / "auau.optns", ["seed=11"])
    ctx = pipeline.RunContext(per_event=["ic", "hydro", "freezeout"])
    pipeline.load_eos(c, ctx)
    event = pipeline.Event(0, pipeline.event_rng(11, 0))
    pipeline.build_ic(c, ctx, event)
    pipeline.run_hydro(c, ctx, event)
    pipeline.run_freezeout(c, ctx, event)
    surface = event.products.freezeout
    evghbt(surface)  # compile / load the kernels
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        evghbt(surface)
        best = min(best, time.perf_counter() - t0)
    return {"HBT radii, Au+Au 3+1D event, 6 K_T bins (evghbt) [s]": best,
            "HBT: freeze-out elements of the event": float(len(surface))}


if __name__ == "__main__":
    for key, value in bench().items():
        print(f"  {key:<60} {value:10.3f}")
