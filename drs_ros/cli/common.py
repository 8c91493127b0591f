"""Shared behaviour of the commands: one clear error line and a non-zero exit, never a traceback."""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from drs_ros.batch import KEPT_ATTRIBUTE
from drs_ros.errors import DrsRosError
from drs_ros.heap import keep_heap

EXIT_INPUT_ERROR = 1
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143       # 128 + SIGTERM, as a shell reports it


class Terminated(KeyboardInterrupt):
    """SIGTERM, unwound as Ctrl-C is, so that partial outputs are removed on the way out."""


def _raise_terminated(signum: int, frame: Any) -> None:
    raise Terminated()


def run(prog: str, main: Callable[[Sequence[str] | None], int], argv: Sequence[str] | None = None) -> int:
    """Run ``main``, turning expected failures into ``prog: error: ...`` on stderr (with the heap settings of
    :mod:`drs_ros.heap`).

    Returns:
        The exit status: ``main``'s, 1 for an input error, 130 on Ctrl-C, 143 on SIGTERM.
    """
    keep_heap()
    in_main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _raise_terminated) if in_main_thread else None
    try:
        return main(argv)
    except (DrsRosError, FileExistsError) as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    except OSError as exc:
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"{prog}: error: {where}{exc.strerror or exc}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    except KeyboardInterrupt as exc:
        # A batch notes what it kept (drs_ros.batch); anything else removes its partial output on the way out.
        kept = getattr(exc, KEPT_ATTRIBUTE, "no partial output was kept")
        print(f"{prog}: {'terminated' if isinstance(exc, Terminated) else 'interrupted'}; {kept}", file=sys.stderr)
        return EXIT_TERMINATED if isinstance(exc, Terminated) else EXIT_INTERRUPTED
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


FORCE_HELP = "replace --out if it exists (default: refuse; the old one goes once the new one is complete)"


def add_force(ap: argparse.ArgumentParser, note: str = "") -> None:
    """``--force``: one flag and one wording for every command that writes an output (``note``: what else it
    means for this command)."""
    ap.add_argument("--force", action="store_true", help=FORCE_HELP + (f"; {note}" if note else ""))


def refuse_existing(path: Path | None, force: bool) -> None:
    """Raises: FileExistsError for an existing output without ``--force``, before any work is done."""
    if path is not None and path.exists() and not force:
        raise FileExistsError(f"{path} exists; refusing to overwrite (use --force)")


def parser(prog: str, description: str, epilog: str | None = None) -> argparse.ArgumentParser:
    """An argument parser whose help keeps the description's line breaks."""
    return argparse.ArgumentParser(prog=prog, description=description, epilog=epilog,
                                   formatter_class=argparse.RawDescriptionHelpFormatter)


Builder = Callable[[Any, argparse.ArgumentParser], None]


def dispatch(prog: str, description: str, builders: Sequence[Builder], argv: Sequence[str] | None) -> int:
    """A command of subcommands: each builder adds one (``builder(subparsers, parser)``; it sets ``func``), and the
    one the arguments name runs. Returns its exit status."""
    ap = parser(prog, description)
    sub = ap.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for build in builders:
        build(sub, ap)
    args = ap.parse_args(argv)
    return int(args.func(args))


def progress(iterable: Iterable[Any], total: int | None = None, desc: str = "", unit: str = "it") -> Any:
    """A tqdm progress bar on stderr, shown only on a terminal."""
    from tqdm import tqdm

    return tqdm(iterable, total=total, desc=desc, unit=unit, disable=None, leave=False, file=sys.stderr)
