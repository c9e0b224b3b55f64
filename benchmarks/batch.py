"""The batch layer (issue 8's figures): events per minute of a small 2+1D event (the default job's Au+Au in the
2+1D limit, 5 Monte Carlo freeze-outs) on 1 and 2 worker processes (the parallel efficiency, worker start-up
included), and the layer's overhead per event: the wall time of the serial batch against the sum of the events' own
times (recording, replay into spherio.h5, bookkeeping).

``python benchmarks/batch.py`` prints them; ``bench()`` returns the dict benchmarks/run.py merges into its table.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OVERRIDES = "\nset idimension 2 set nzico 1 set seed 7 set nfreeze 5\n"
"""The default job's Au+Au event in the 2+1D limit, 5 Monte Carlo freeze-outs: a small event (about 1 s)."""


def bench(nfull: int = 12) -> dict[str, float]:
    import spherio_cli
    from spherio_cli import pipeline
    from spherio_cli.batch import Batch
    from spherio_cli.options import loads

    out: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "b.optns"
        path.write_text((ROOT / "optns" / "auau.optns").read_text() + OVERRIDES + f"set nfull {nfull}\n")
        config = loads(path.read_text(), str(path), path.parent)
        spherio_cli.run(config, Path(tmp) / "warm", batch=Batch())  # compile / load the caches
        rates = {}
        for workers in (1, 2):
            t0 = time.perf_counter()
            result = spherio_cli.run(config, Path(tmp) / f"w{workers}", batch=Batch(workers=workers, fresh=True))
            seconds = time.perf_counter() - t0
            rates[workers] = 60.0 * result.events_done / seconds
            out[f"batch: small 2+1D events, {workers} worker(s) [events/min]"] = rates[workers]
        out["batch: parallel efficiency, 2 workers [%]"] = 100.0 * rates[2] / (2 * rates[1])
        # overhead: the serial batch's wall time against the events' own compute time
        from spherio_cli.pipeline import compute_event

        context = pipeline.RunContext(out=Path(tmp) / "o", per_event=["ic", "hydro", "freezeout", "emission"])
        (Path(tmp) / "o").mkdir()
        pipeline.load_eos(config.replace("b", seed=7), context)
        own = 0.0
        for i in range(nfull):
            own += compute_event(config.replace("b", seed=7), context, context.per_event, i).seconds
        t0 = time.perf_counter()
        spherio_cli.run(config, Path(tmp) / "serial", batch=Batch(fresh=True))
        total = time.perf_counter() - t0
        out["batch: overhead per event (serial run vs the events' own time) [%]"] = 100.0 * (total / own - 1.0)
        out["batch: small 2+1D event (Au+Au, 5 freeze-outs) [s]"] = own / nfull
    return out


if __name__ == "__main__":
    for key, value in bench().items():
        print(f"  {key:<72} {value:10.2f}")
