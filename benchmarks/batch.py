"""The batch layer (issue 8's figures): events per minute of a small 2+1D event (the default job's Au+Au in the
2+1D limit, 5 Monte Carlo freeze-outs) on 1 and 2 worker processes (the parallel efficiency, worker start-up
included), and the layer's overhead per event: the wall time of the serial batch against the sum of the events' own
times (recording, replay into spherio.h5, bookkeeping).

``python benchmarks/batch.py`` prints them; ``bench()`` returns the dict benchmarks/run.py merges into its table.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OVERRIDES = "\nset idimension 2 set nzico 1 set seed 7 set nfreeze 5\n"
"""The default job's Au+Au event in the 2+1D limit, 5 Monte Carlo freeze-outs: a small event (about 1 s)."""


def bench(nfull: int = 8, rounds: int = 2) -> dict[str, object]:
    """Events per minute on 1 and 2 workers and the parallel efficiency, from rounds of (1 worker, 2 workers)
    in turn; the batch layer's overhead from rounds of (the events computed one by one, the serial batch). An
    efficiency above 100% or an overhead below 0 is not printed: the machine was too noisy to tell."""
    from timing import figure, paired, ratios

    import spherio_cli
    from spherio_cli import pipeline
    from spherio_cli.batch import Batch
    from spherio_cli.options import loads
    from spherio_cli.pipeline import compute_event

    out: dict[str, object] = {}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "b.optns"
        path.write_text((ROOT / "optns" / "auau.optns").read_text() + OVERRIDES + f"set nfull {nfull}\n")
        config = loads(path.read_text(), str(path), path.parent)
        spherio_cli.run(config, Path(tmp) / "warm", batch=Batch())  # compile / load the caches

        def batch(workers: int) -> None:
            spherio_cli.run(config, Path(tmp) / f"w{workers}", batch=Batch(workers=workers, fresh=True))

        times = paired({"1 worker": lambda: batch(1), "2 workers": lambda: batch(2)}, rounds)
        for name, key in (("1 worker", 1), ("2 workers", 2)):
            out[f"batch: small 2+1D events, {key} worker(s) [events/min]"] = \
                figure([60.0 * nfull / t for t in times[name]])
        out["batch: parallel efficiency, 2 workers [%] (paired)"] = \
            figure([100.0 * r / 2.0 for r in ratios(times["1 worker"], times["2 workers"])], 0.0, 100.0)
        context = pipeline.RunContext(out=Path(tmp) / "o", per_event=["ic", "hydro", "freezeout", "emission"])
        (Path(tmp) / "o").mkdir()
        seeded = config.replace("b", seed=7)
        pipeline.load_eos(seeded, context)

        def own() -> None:
            for i in range(nfull):
                compute_event(seeded, context, context.per_event, i)

        def serial() -> None:
            spherio_cli.run(config, Path(tmp) / "serial", batch=Batch(fresh=True))

        times = paired({"events": own, "batch": serial}, rounds)
        out["batch: overhead per event (serial run vs the events' own time) [%] (paired)"] = \
            figure([100.0 * (r - 1.0) for r in ratios(times["batch"], times["events"])], 0.0, 1000.0)
        out["batch: small 2+1D event (Au+Au, 5 freeze-outs) [s]"] = figure([t / nfull for t in times["events"]])
    return out


if __name__ == "__main__":
    for key, value in bench().items():
        print(f"  {key:<72} {value if isinstance(value, float) else value.text()}")
