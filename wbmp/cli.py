"""The ``wbmp`` command.

Each sub-command lives in its own module under :mod:`wbmp.commands`; a module
there exposes ``NAME`` (str), ``HELP`` (str), ``add_arguments(parser)`` and
``run(args) -> int``. This file only discovers them, parses, and maps errors to
exit codes: 0 success, 1 no solution found / check failed, 2 bad input.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import pkgutil
import sys

from wbmp import __version__
from wbmp.errors import InputError

log = logging.getLogger("wbmp")


def _command_names() -> list[str]:
    """Names of the command modules (each module's ``NAME`` is its file name), no imports."""
    # lazy: the CLI imports every command at start; this loads on use
    import wbmp.commands as pkg

    names = sorted(info.name for info in pkgutil.iter_modules(pkg.__path__))
    return [n for n in names if not n.startswith("_")]


def _command_modules(only: str | None = None):
    """The command modules; only the one named ``only`` when given (a command module may
    import heavy libraries, and a command needs only its own)."""
    mods = []
    for name in [only] if only is not None else _command_names():
        mod = importlib.import_module(f"wbmp.commands.{name}")
        if hasattr(mod, "NAME") and hasattr(mod, "run"):
            mods.append(mod)
    return mods


def _requested(argv) -> str | None:
    """The sub-command named by ``argv`` (its first word that is not an option), if any."""
    words = [a for a in (sys.argv[1:] if argv is None else argv) if not a.startswith("-")]
    return words[0] if words and words[0] in _command_names() else None


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """Return the top-level argument parser with every sub-command (``only``: just that
    one, so that ``wbmp solve`` imports the modules of ``solve`` alone)."""
    parser = argparse.ArgumentParser(
        prog="wbmp", description="Whole-body motion planner for the RobuTER/ULM."
    )
    parser.add_argument("--version", action="version", version=f"wbmp {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks and debug logs")
    parser.add_argument("--quiet", "-q", action="store_true", help="print only errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for mod in _command_modules(only):
        p = sub.add_parser(mod.NAME, help=getattr(mod, "HELP", ""))
        p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS)
        p.add_argument("--quiet", "-q", action="store_true", default=argparse.SUPPRESS)
        if hasattr(mod, "add_arguments"):
            mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``wbmp`` console script; returns the exit code."""
    parser = build_parser(_requested(argv))
    args = parser.parse_args(argv)
    debug = getattr(args, "debug", False)
    quiet = getattr(args, "quiet", False)
    level = logging.DEBUG if debug else (logging.ERROR if quiet else logging.WARNING)
    logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")
    if not hasattr(args, "_run"):
        parser.print_help()
        return 2
    try:
        return int(args._run(args) or 0)
    except InputError as exc:
        if debug:
            raise
        print(f"wbmp: error: {exc}", file=sys.stderr)
        return 2
    except (FileNotFoundError, IsADirectoryError, PermissionError) as exc:
        if debug:
            raise
        print(f"wbmp: error: {exc.filename}: {exc.strerror}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
