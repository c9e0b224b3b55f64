"""make calibrate: the default jobs' multiplicities against the data they are calibrated to (docs/calibration.md).

    python calibration/calibrate.py [--events 10] [--workers 2] [--out build/calibration] [--set KEY=VALUE ...]

Prints one line per job (model, data, ratio, the glbnorm that would put it on the data), writes
OUT/calibration.json, and exits 1 when a job is more than 5% off: after a physics change, a failing `make
calibrate` says that the default job needs its glbnorm again (docs/calibration.md says how).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from spherio_cli.analysis.calibration import OPTNS, TARGETS, Measurement, measurement

ROOT = Path(__file__).resolve().parents[1]


def measure(name: str, out: Path, events: int, workers: int, seed: int, overrides: tuple[str, ...]) -> Measurement:
    """Run ``events`` events of the job ``name`` (optns/, the keyword ``overrides`` after it) into ``out`` and
    measure its multiplicity against the target."""
    import spherio_cli
    from spherio_cli.batch import Batch

    config = spherio_cli.load_config(OPTNS / TARGETS[name].job,
                                     overrides=[f"seed={seed}", f"nfull={events}", *overrides])
    spherio_cli.run(config, out, batch=Batch(workers=workers, fresh=True))
    return measurement(name, float(config.ic.glbnorm), out / "spherio.h5")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--events", type=int, default=10)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--out", default=str(ROOT / "build" / "calibration"))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a keyword for every job")
    ap.add_argument("jobs", nargs="*", default=list(TARGETS), help="which jobs (default: all)")
    args = ap.parse_args(argv)
    results = []
    for name in args.jobs:
        m = measure(name, Path(args.out) / name, args.events, args.workers, args.seed, tuple(args.set))
        print(m.row(), flush=True)
        results.append(m)
    Path(args.out).mkdir(parents=True, exist_ok=True)
    (Path(args.out) / "calibration.json").write_text(json.dumps([m.as_dict() for m in results], indent=2) + "\n")
    return 0 if all(m.calibrated for m in results) else 1


if __name__ == "__main__":
    sys.exit(main())
