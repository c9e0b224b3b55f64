"""A second signal that lands inside a call of a compiled kernel: numba's dispatcher runs Python callbacks
(``_numba_unpickle``, boxing the arrays a kernel returns), the batch's handler raises :class:`Interrupted` there,
and the dispatcher reports ``SystemError: CPUDispatcher(...) returned a result with an exception set``, caused by
the Interrupted. The run must still stop with exit 128 + signal and its one line, not a traceback (CI saw exit 1)."""

from __future__ import annotations

import signal

import numpy as np
import pytest

from spherio_cli.cli import _errors_to_exit
from spherio_cli.eos.user import guard
from spherio_cli.errors import Interrupted, Position, UserError, interruption
from spherio_cli.numerics.linklist import mklt

POS = np.random.default_rng(0).uniform(-5.0, 5.0, (2000, 3))


def _wrapped_interruption() -> BaseException:
    """A real exception that a C extension made of an Interrupted: mklt called again and again while a timer raises
    Interrupted(SIGTERM) every millisecond, as the batch's handler does on a second signal. A signal that lands in
    the interpreter's own loop raises the bare Interrupted (skipped); the first other exception is returned."""
    mklt(POS, 0.5, 0.5, 2, 2, False)  # compiled or loaded before the timer starts

    def handler(signum: int, frame: object) -> None:
        raise Interrupted(signal.SIGTERM)

    previous = signal.signal(signal.SIGALRM, handler)
    try:
        for _ in range(2000):
            try:
                signal.setitimer(signal.ITIMER_REAL, 0.001, 0.001)
                while True:
                    mklt(POS, 0.5, 0.5, 2, 2, False)
            except BaseException as exc:  # what the signal became is the subject
                signal.setitimer(signal.ITIMER_REAL, 0.0)
                if type(exc) is not Interrupted:
                    return exc
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)
    pytest.fail("2000 signals, none inside numba's dispatcher")


@pytest.fixture(scope="module")
def wrapped() -> BaseException:
    return _wrapped_interruption()


def test_the_dispatcher_wraps_the_interruption_and_interruption_finds_it(wrapped):
    assert isinstance(wrapped, SystemError), repr(wrapped)  # what CI saw; another type would need the same care
    second = interruption(wrapped)
    assert isinstance(second, Interrupted) and second.signum == signal.SIGTERM
    assert interruption(SystemError("no cause")) is None
    assert interruption(ValueError("a bug")) is None


def test_the_command_line_stops_with_exit_143_and_one_line(wrapped, capsys):
    @_errors_to_exit
    def command() -> None:
        raise wrapped

    with pytest.raises(SystemExit) as stopped:
        command()
    assert stopped.value.code == 128 + signal.SIGTERM
    err = capsys.readouterr().err
    assert "stopped at once by signal 15" in err and "Traceback" not in err


def test_user_code_interrupted_inside_a_kernel_is_an_interruption_not_a_user_error(wrapped):
    def user_code() -> None:
        raise wrapped

    with pytest.raises(Interrupted) as stopped:
        guard(Position("job.optns", 3, 5), "usereos 'mine:eos' failed", "an EOS", user_code)
    assert not isinstance(stopped.value, UserError) and stopped.value.signum == signal.SIGTERM
