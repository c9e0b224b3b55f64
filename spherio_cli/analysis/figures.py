"""The matplotlib plumbing the picture commands share: pyplot without a screen, the picture format of a file
name, and saving with a user-facing error."""

from __future__ import annotations

from pathlib import Path

from ..errors import Position, UserError


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def picture_format(plt, path: str | Path) -> str:
    """The matplotlib format of ``path`` from its suffix (a UserError naming the ones spherio can write)."""
    fig = plt.figure()
    formats = fig.canvas.get_supported_filetypes()
    plt.close(fig)
    suffix = Path(path).suffix.lower().lstrip(".")
    if suffix not in formats or suffix == "pgf":
        known = ", ".join(f".{k}" for k in sorted(formats) if k != "pgf")
        raise UserError(Position(f"<-o {path}>"), f"'{path}' has no picture format spherio can write",
                        f"a file name ending in one of {known}")
    return suffix


def save(fig: object, plt: object, path: str | Path, fmt: str) -> Path:
    target = Path(path)
    try:
        fig.savefig(target, format=fmt, dpi=150)  # type: ignore[attr-defined]
    except OSError as exc:
        raise UserError(Position(f"<-o {path}>"), f"cannot write '{path}': {exc.strerror or exc}",
                        "a picture file in a folder that exists and can be written") from None
    finally:
        plt.close(fig)  # type: ignore[attr-defined]
    return target
