"""ztr.data, the main surveillance file of spherio() (the manual, section I "Master routine").

It starts with a header (spherio version, date, command, option file) and the de facto value of every
parameter as modeprint() prints it; then Python logging feeds it with whatever the stages report (EOS checks,
conservation per step, warnings). The header is written atomically; the log below it is appended line by line,
so a run that is killed keeps everything logged until then.
"""

from __future__ import annotations

import datetime
import logging
import platform
import sys
from pathlib import Path
from types import TracebackType

from ..errors import Position, UserError
from ..options.config import Config
from ..version import __version__
from .atomic import write_text

RULE = "=" * 100
LOG_FORMAT = "%(asctime)s %(levelname)-7s %(name)s: %(message)s"


def header(config: Config, command: str) -> str:
    """The head of ztr.data: provenance, then modeprint()."""
    now = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    lines = [
        RULE,
        f" ztr.data -- surveillance log of spherio {__version__} (SPheRIO v4.01 entropy SPH, rebuilt)",
        f" started  {now}",
        f" command  {command}",
        f" host     {platform.node()}  python {platform.python_version()}  {sys.platform}",
        RULE,
        " modeprint(): resolved parameters (origin: default, FILE:LINE:COL, --set, or the ibugflg preset)",
        RULE,
        config.modeprint(),
        RULE,
        " log",
        RULE,
    ]
    return "\n".join(lines) + "\n"


class _LogFile(logging.FileHandler):
    """ztr.data's log handler: a line that cannot be written (a full disk) is said once on stderr, in one line,
    instead of a traceback for every line logged after it."""

    failed = False

    def handleError(self, record: logging.LogRecord) -> None:
        if not self.failed:
            self.failed = True
            exc = sys.exc_info()[1]
            reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
            sys.stderr.write(f"spherio: warning: cannot write '{self.baseFilename}' ({reason}); its log from here "
                             "on is lost\n")


class Ztr:
    """Context manager: writes the header of ``folder/ztr.data`` and routes the ``spherio`` logger into it."""

    def __init__(self, folder: Path, config: Config, command: str, level: int = logging.INFO, append: bool = False):
        self.path = folder / "ztr.data"
        self.config = config
        self.command = command
        self.level = level
        self.append = append  # a resumed run: its header below the log so far
        self.handler: logging.FileHandler | None = None

    def __enter__(self) -> Ztr:
        try:
            if self.append and self.path.is_file():
                with self.path.open("a", encoding="utf-8") as f:
                    f.write("\n" + RULE + "\n resumed\n" + header(self.config, self.command))
            else:
                write_text(self.path, header(self.config, self.command))
            handler = _LogFile(self.path, mode="a", encoding="utf-8", errors="backslashreplace")
        except OSError as exc:
            raise UserError(Position(f"<output folder {self.path.parent}>"),
                            f"cannot write '{self.path}': {exc.strerror or exc}",
                            "an output folder where ztr.data can be written", "name another one with -o OUT") from None
        handler.setFormatter(logging.Formatter(LOG_FORMAT))
        handler.setLevel(self.level)
        logger = logging.getLogger("spherio")
        logger.addHandler(handler)
        logger.setLevel(min(logger.level or logging.WARNING, self.level))
        self.handler = handler
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if self.handler is not None:
            logging.getLogger("spherio").removeHandler(self.handler)
            self.handler.close()
            self.handler = None
