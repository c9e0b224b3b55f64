"""Events per hour at scale (issue 21, figure 5): ``spherio run JOB --events N --workers W`` as a user runs it, timed
whole (start-up, each worker's EOS load and the last event's replay included), with the peak resident memory of
each process of the run (its VmHWM, read from /proc while it runs: the workers are the main process's children).

    python benchmarks/scale.py [--job optns/auau.optns] [--events 100] [--workers 2] [--deadline S] [--json FILE]

prints the wall time, events per hour, events per core-hour (per worker: one numba thread each when workers =
cores), the seconds per event per worker and the peak memory of the workers and of the main process, and the
machine's load average at the start and the end. ``--deadline S`` stops the run after S seconds with SIGTERM
(spherio finishes the events it is computing and keeps them) and gives the figures of the events finished. It is not
part of ``make bench``: 100 default events take more than an hour on 2 cores (``make scale`` runs it).
docs/cluster.md quotes its figures.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SPHERIO = str(Path(sys.executable).with_name("spherio"))


def _children(pid: int) -> list[int]:
    """The processes below ``pid`` (its children, theirs, ...), from /proc."""
    parents: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        ppid = int(stat.rsplit(")", 1)[1].split()[1])
        parents.setdefault(ppid, []).append(int(entry.name))
    out, todo = [], [pid]
    while todo:
        for child in parents.get(todo.pop(), []):
            out.append(child)
            todo.append(child)
    return out


def _peak_kb(pid: int) -> int | None:
    """VmHWM of ``pid`` [kB] (its peak resident memory so far), or None once it has exited."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1])
    except OSError:
        return None
    return None


def run(job: Path, events: int, workers: int, seed: int = 3, deadline: float = float("inf")) -> dict[str, float]:
    """The figures of one run; past ``deadline`` seconds the run is stopped with SIGTERM (spherio keeps the events
    it finished) and the figures are those of the events finished by then."""
    from spherio_cli.output.hdf5 import event_groups

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        t0 = time.perf_counter()
        proc = subprocess.Popen([SPHERIO, "run", str(job), "-o", str(out), "-q", "--events", str(events),
                                 "--workers", str(workers), "--set", f"seed={seed}"])
        peaks: dict[int, int] = {}
        stopped = False
        while proc.poll() is None:
            for pid in [proc.pid, *_children(proc.pid)]:
                kb = _peak_kb(pid)
                if kb is not None:
                    peaks[pid] = max(peaks.get(pid, 0), kb)
            if not stopped and time.perf_counter() - t0 > deadline:
                proc.send_signal(signal.SIGTERM)
                stopped = True
            time.sleep(1.0)
        wall = time.perf_counter() - t0
        if proc.returncode != (143 if stopped else 0):
            raise SystemExit(f"scale: spherio run exited {proc.returncode}")
        done = sum(status == "ok" for status in event_groups(out / "spherio.h5").values())
    main = peaks.pop(proc.pid, 0)
    worker = sorted(peaks.values(), reverse=True)[:workers]  # the workers (helper processes are smaller)
    return {"events": float(done), "stopped at the deadline": float(stopped), "workers": float(workers),
            "wall [s]": wall,
            "events per hour": 3600.0 * done / wall, "events per core-hour": 3600.0 * done / wall / workers,
            "seconds per event per worker": wall * workers / done,
            "peak memory per worker, largest [GB]": max(worker, default=0) / 1e6,
            "peak memory per worker, smallest [GB]": min(worker, default=0) / 1e6,
            "peak memory, main process [GB]": main / 1e6}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--job", type=Path, default=ROOT / "optns" / "auau.optns")
    parser.add_argument("--events", type=int, default=100)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", type=Path, default=None)
    parser.add_argument("--deadline", type=float, default=float("inf"),
                        help="stop the run after this many seconds and report the events finished by then")
    args = parser.parse_args()
    load_start = os.getloadavg()[0]
    result = run(args.job, args.events, args.workers, deadline=args.deadline)
    result["load average at the start"] = load_start
    result["load average at the end"] = os.getloadavg()[0]
    print(f"scale: {args.job.name}, {args.events} events asked for on {args.workers} workers ({os.cpu_count()} cpus)")
    for key, value in result.items():
        print(f"  {key:<40} {value:10.3f}")
    if args.json is not None:
        args.json.write_text(json.dumps({"job": str(args.job), **result}, indent=1) + "\n")


if __name__ == "__main__":
    main()
