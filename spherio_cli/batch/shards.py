"""``--shard K/N``: the K-th of N shares of a run's events (job arrays), and the scheduler's array variables.

Shard K (1-based) of N computes the events k with k mod N = K - 1, into its own output folder ``OUT-shardK-of-N``;
``spherio merge OUT-shard*-of-N -o OUT`` joins them. ``--shard auto`` reads the job array's index from the scheduler:

| scheduler | index | count |
|---|---|---|
| SLURM | SLURM_ARRAY_TASK_ID (minus SLURM_ARRAY_TASK_MIN, plus 1) | SLURM_ARRAY_TASK_COUNT |
| LSF | LSB_JOBINDEX (1-based) | LSB_JOBINDEX_END |
| PBS Pro / Torque | PBS_ARRAY_INDEX / PBS_ARRAYID | (none: give ``--shard auto/N``) |
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from ..errors import Position, UserError

_WHERE = Position("<--shard>")


def _int(text: str, what: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise UserError(_WHERE, f"{what} '{text}' is not an integer", "--shard K/N with 1 <= K <= N, or --shard auto",
                        "e.g. --shard 3/10") from None


def from_environment(env: Mapping[str, str], count: int | None = None) -> tuple[int, int]:
    """(K, N) from a job array's variables (module docstring); a UserError when there are none."""
    if "SLURM_ARRAY_TASK_ID" in env:
        low = _int(env.get("SLURM_ARRAY_TASK_MIN", "0"), "SLURM_ARRAY_TASK_MIN")
        k = _int(env["SLURM_ARRAY_TASK_ID"], "SLURM_ARRAY_TASK_ID") - low + 1
        n = count if count is not None else _int(env.get("SLURM_ARRAY_TASK_COUNT", "0"), "SLURM_ARRAY_TASK_COUNT")
        return k, n
    if "LSB_JOBINDEX" in env:
        n = count if count is not None else _int(env.get("LSB_JOBINDEX_END", "0"), "LSB_JOBINDEX_END")
        return _int(env["LSB_JOBINDEX"], "LSB_JOBINDEX"), n
    for var in ("PBS_ARRAY_INDEX", "PBS_ARRAYID"):
        if var in env:
            if count is None:
                raise UserError(_WHERE, f"{var} gives the index but PBS gives no count",
                                "--shard auto/N with the number of array tasks N")
            return _int(env[var], var), count
    raise UserError(_WHERE, "--shard auto outside a job array: no SLURM_ARRAY_TASK_ID, LSB_JOBINDEX, PBS_ARRAY_INDEX "
                    "or PBS_ARRAYID", "--shard K/N, or a job array", "e.g. --shard 3/10")


def parse(text: str | None, env: Mapping[str, str] | None = None) -> tuple[int, int]:
    """(K, N) of ``--shard`` (None: (1, 1), the whole run)."""
    if text is None:
        return 1, 1
    env = os.environ if env is None else env
    head, _, tail = text.partition("/")
    if head == "auto":
        k, n = from_environment(env, _int(tail, "N") if tail else None)
    else:
        if not tail:
            raise UserError(_WHERE, f"'{text}' has no '/'", "--shard K/N with 1 <= K <= N, or --shard auto",
                            "e.g. --shard 3/10")
        k, n = _int(head, "K"), _int(tail, "N")
    if not 1 <= k <= n:
        raise UserError(_WHERE, f"shard {k} of {n}", "1 <= K <= N", "e.g. --shard 3/10")
    return k, n


def folder(out: Path, shard: tuple[int, int]) -> Path:
    """The output folder of a shard: OUT itself for (1, 1), else OUT-shardK-of-N."""
    k, n = shard
    return out if n == 1 else out.with_name(f"{out.name}-shard{k:0{len(str(n))}d}-of-{n}")
