"""The batch layer (spherio_cli.batch): the same events, byte for byte in every dataset, whether computed in one
process, in worker processes, on a Dask LocalCluster, as shards merged afterwards, or resumed after a kill; signals,
the failure share and the exit statuses."""

from __future__ import annotations

import os
import signal
import subprocess
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

import spherio_cli
from spherio_cli.batch import Batch, RunResult
from spherio_cli.batch.merge import merge
from spherio_cli.errors import UserError
from spherio_cli.options import loads

from ..helpers.cli import SPHERIO

pytestmark = pytest.mark.slow  # 91 s on the 2-core CI machine: outside make test-fast

JOB = ("set ieos 04 set icomode 03 set idimension 2 set nzico 1 set nxico 15 set nyico 15 set seed 7\n"
       "set tempfzout 0.14 set tempfinal 0.09 set dtau 0.3 set hxy 0.8 switch quimfz off set nfreeze 2\n"
       "switch xell on set ifzlistfmt 01\n")


def job(tmp_path: Path, nfull: int = 4, extra: str = "") -> Path:
    path = tmp_path / "b.optns"
    path.write_text(JOB + f"set nfull {nfull}\n" + extra)
    return path


def datasets(folder: Path) -> dict[str, bytes]:
    """Every dataset under /events as bytes, and every event's attributes but the wall times."""
    out: dict[str, bytes] = {}
    with h5py.File(folder / "spherio.h5", "r") as h5:
        def visit(name: str, obj: object) -> None:
            if isinstance(obj, h5py.Dataset):
                out[name] = obj[()].tobytes()
        h5["events"].visititems(visit)
        for name in h5["events"]:
            attrs = {k: v for k, v in h5["events"][name].attrs.items() if "seconds" not in k}
            out[f"{name}@attrs"] = repr(sorted(attrs.items())).encode()
    return out


def run(path: Path, out: Path, batch: Batch | None = None) -> RunResult:
    return spherio_cli.run(loads(path.read_text(), str(path), path.parent), out, batch=batch)


@pytest.fixture(scope="module")
def serial(tmp_path_factory) -> tuple[Path, Path, dict[str, bytes]]:
    tmp = tmp_path_factory.mktemp("serial")
    path = job(tmp)
    result = run(path, tmp / "ser")
    assert result.events_done == 4 and result.complete
    return path, tmp / "ser", datasets(tmp / "ser")


def test_workers_give_the_same_events_byte_for_byte(serial, tmp_path):
    path, ser, want = serial
    result = run(path, tmp_path / "par", Batch(workers=2))
    assert result.events_done == 4
    assert datasets(tmp_path / "par") == want
    assert (tmp_path / "par" / "hadrons.list").read_text() == (ser / "hadrons.list").read_text()
    ztr = (tmp_path / "par" / "ztr.data").read_text()
    assert "batch: 2 worker processes" in ztr and "event 3: evgen:" in ztr  # the workers' logs came back


def test_shards_merged_equal_the_whole_run(serial, tmp_path):
    path, ser, want = serial
    for k in (1, 2, 3):
        result = run(path, tmp_path / f"s{k}", Batch(shard=(k, 3)))
        assert result.events_done == len(range(k - 1, 4, 3))
    out, events = merge([str(tmp_path / f"s{k}") for k in (1, 2, 3)], str(tmp_path / "all"))
    assert events == [0, 1, 2, 3]
    assert datasets(out) == want
    assert (out / "hadrons.list").read_text() == (ser / "hadrons.list").read_text()
    with pytest.raises(UserError, match="event 0 is in both"):
        merge([str(tmp_path / "s1"), str(tmp_path / "s1")], str(tmp_path / "twice"))


def test_merge_refuses_another_seed_or_option_file(serial, tmp_path):
    _, ser, _ = serial
    other = job(tmp_path, extra="set seed 8\n")
    run(other, tmp_path / "seed8", Batch(shard=(1, 4)))
    with pytest.raises(UserError, match=r"another option file|seed"):
        merge([str(ser), str(tmp_path / "seed8")], str(tmp_path / "bad"))


def test_dask_local_cluster_gives_the_same_events(serial, tmp_path):
    distributed = pytest.importorskip("distributed")
    path, _, want = serial
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        result = run(path, tmp_path / "dask", Batch(scheduler=c.scheduler_address))
    assert result.events_done == 4
    assert datasets(tmp_path / "dask") == want


def test_a_rerun_resumes_and_a_fresh_or_foreign_folder_is_handled(serial, tmp_path):
    path, _, want = serial
    first = run(path, tmp_path / "out", Batch(shard=(1, 1)))
    assert first.events_done == 4
    again = run(path, tmp_path / "out")  # nothing left to do
    assert again.events_done == 4 and "resuming: 4 of the 4 events" in (tmp_path / "out" / "ztr.data").read_text()
    assert datasets(tmp_path / "out") == want
    other = job(tmp_path, extra="set dtau 0.2\n")
    with pytest.raises(UserError, match="holds another run"):
        run(other, tmp_path / "out")
    assert run(other, tmp_path / "out", Batch(fresh=True)).events_done == 4


def _wait_for(path: Path, text: str, proc: subprocess.Popen, timeout: float = 120.0) -> None:
    end = time.time() + timeout
    while time.time() < end:
        if path.is_file() and text in path.read_text(errors="replace"):
            return
        if proc.poll() is not None:
            raise AssertionError(f"the run ended early: {proc.returncode}")
        time.sleep(0.05)
    raise AssertionError(f"'{text}' did not appear in {path}")


def test_kill_9_loses_at_most_the_event_in_flight_and_a_rerun_completes_it(serial, tmp_path):
    path, _, want = serial
    out = tmp_path / "k"
    proc = subprocess.Popen([str(SPHERIO), "run", str(path), "-o", str(out), "-q"], cwd=tmp_path)
    _wait_for(out / "ztr.data", "event 1: evgen:", proc)
    time.sleep(0.3)
    proc.kill()
    proc.wait()
    with h5py.File(out / "spherio.h5", "r") as h5:  # what the killed run left: readable, events 0.. finished
        done = [k for k in h5["events"] if "status" in h5["events"][k].attrs]
    assert "000000" in done
    rerun = subprocess.run([str(SPHERIO), "run", str(path), "-o", str(out), "-q"], cwd=tmp_path, capture_output=True,
                           text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    assert datasets(out) == want


def test_sigterm_stops_after_the_event_in_flight(serial, tmp_path):
    path = job(tmp_path, nfull=12)
    out = tmp_path / "t"
    proc = subprocess.Popen([str(SPHERIO), "run", str(path), "-o", str(out), "-q"], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _wait_for(out / "ztr.data", "event 0: evgen:", proc)
    proc.send_signal(signal.SIGTERM)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 128 + signal.SIGTERM, stderr
    assert "Traceback" not in stderr
    with h5py.File(out / "spherio.h5", "r") as h5:
        status = [h5["events"][k].attrs.get("status") for k in h5["events"]]
    assert 1 <= len(status) < 12 and all(s == "ok" for s in status)  # finished ones only, nothing half-written
    assert "stopped by signal 15" in (out / "ztr.data").read_text()


BAD_IC = '''
import numpy as np
from spherio_cli.state import SPHState


def hot(config, eos, rng):
    """SPH particles far above the EOS table: every event fails in the hydro."""
    n = 50
    pos = np.zeros((n, 3))
    pos[:, 0] = np.linspace(-2, 2, n)
    z = np.zeros(n)
    return SPHState(1.0, pos, np.zeros((n, 3)), np.full(n, 1e7), z, z, z, 2, 1.0, 1.0)
'''


def test_failed_events_are_recorded_and_too_many_stop_the_batch(tmp_path):
    (tmp_path / "badic.py").write_text(BAD_IC)
    path = tmp_path / "f.optns"
    path.write_text("set ieos 02 set icomode 02 set userico badic:hot set idimension 2 set nfull 10 set seed 3\n")
    proc = subprocess.run([str(SPHERIO), "run", str(path), "-o", str(tmp_path / "f"), "-q"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    # every event fails; after MIN_EVENTS_FOR_SHARE = 4 the share is over MAX_FAILED_SHARE and the batch stops
    assert proc.returncode == 64 + 4, proc.stderr
    with h5py.File(tmp_path / "f" / "spherio.h5", "r") as h5:
        events = h5["events"]
        assert len(events) == 4
        for k in events:
            assert events[k].attrs["status"] == "failed"
            assert "non-physical" in events[k].attrs["diagnostic"] and "hydro" not in events[k]
    assert "stopped: 4 of 4 events failed" in (tmp_path / "f" / "ztr.data").read_text()


def test_centrality_and_events_options(tmp_path):
    path = job(tmp_path, nfull=1)
    proc = subprocess.run([str(SPHERIO), "run", str(path), "-o", str(tmp_path / "c"), "--events", "2", "--centrality",
                           "20-30", "-q"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    with h5py.File(tmp_path / "c" / "spherio.h5", "r") as h5:
        assert sorted(h5["events"]) == ["000000", "000001"]
        b = [h5["events"][k].attrs["b"] for k in h5["events"]]
    assert all(6.68 <= x <= 8.17 for x in b)  # the manual's bim20 and bim30
    assert np.all(np.isfinite(b))
    bad = subprocess.run([str(SPHERIO), "run", str(path), "--centrality", "30-20"], cwd=tmp_path, capture_output=True,
                         text=True)
    assert bad.returncode == 2 and "<--centrality>" in bad.stderr


def test_shard_arguments_and_job_array_variables():
    from spherio_cli.batch.shards import folder, parse

    assert parse(None) == (1, 1) and parse("3/10") == (3, 10)
    assert parse("auto", {"SLURM_ARRAY_TASK_ID": "4", "SLURM_ARRAY_TASK_MIN": "0", "SLURM_ARRAY_TASK_COUNT": "8"}) \
        == (5, 8)
    assert parse("auto", {"LSB_JOBINDEX": "2", "LSB_JOBINDEX_END": "6"}) == (2, 6)
    assert parse("auto/5", {"PBS_ARRAY_INDEX": "5"}) == (5, 5)
    for bad, env in (("0/3", {}), ("4/3", {}), ("x/3", {}), ("3", {}), ("auto", {}), ("auto", {"PBS_ARRAYID": "1"})):
        with pytest.raises(UserError):
            parse(bad, env)
    assert folder(Path("auau"), (3, 10)) == Path("auau-shard03-of-10") and folder(Path("a"), (1, 1)) == Path("a")
    assert Batch(shard=(2, 3)).indices(8) == [1, 4, 7]


def test_the_environment_of_workers_is_not_oversubscribed():
    from spherio_cli.batch import threads_per_worker

    cores = os.cpu_count() or 1
    assert threads_per_worker(1) == cores and threads_per_worker(cores * 4) == 1
