"""The ``skisim`` command line: thin subcommands, one module each in :mod:`skisim.commands`.

Each ``skisim.commands.<name>`` module exposes ``register(subparsers)`` (returning its parser) and
``run(args) -> int``. Exit status: 0 success; 2 bad input (``SpecError``/``ConfigError``, one line
``error: ...`` on stderr, no traceback unless ``--debug``) or bad usage; 1 a solver failure
(``skisim.statics.SolverError``, ``DivergenceError``: any RuntimeError subclass defined in skisim,
one line ``error: SolverError: ...``); 130 interrupted. Other exceptions are bugs and show their
traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys

#: The subcommand modules, in the order of ``skisim --help``.
COMMAND_MODULES = ("demo", "ski", "pressure", "model", "turn", "study", "plot", "report")


def _load_commands() -> list:
    return [importlib.import_module(f"skisim.commands.{name}") for name in COMMAND_MODULES]


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every available subcommand."""
    from skisim import __version__

    parser = argparse.ArgumentParser(
        prog="skisim",
        description="Mechanics of alpine skis on snow: ski construction, the static pressure "
                    "under an edged ski, carved and skidded turns, parameter studies.")
    parser.add_argument("--version", action="version", version=f"skisim {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks on errors")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    for module in _load_commands():
        sub = module.register(subparsers)
        sub.set_defaults(_run=module.run)
    return parser


def _is_solver_error(exc: BaseException) -> bool:
    """A numerical failure of a skisim solver (SolverError, DivergenceError, ...): any
    RuntimeError subclass defined inside skisim. Exit status 1 with a message."""
    return isinstance(exc, RuntimeError) and any(
        cls.__module__.startswith("skisim.") and issubclass(cls, RuntimeError)
        for cls in type(exc).__mro__)


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; returns the exit status (the console script exits with it)."""
    from skisim.specs import SpecError

    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        debug = debug or bool(getattr(args, "debug", False))
        return int(args._run(args) or 0)
    except SystemExit as exc:  # argparse: --help, --version, usage errors
        code = exc.code
        return code if isinstance(code, int) else (0 if code is None else 2)
    except SpecError as exc:
        if debug:
            raise
        from skisim.commands._errors import one_line

        print(f"error: {one_line(exc)}", file=sys.stderr)  # user text with a newline: escaped
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        if _is_solver_error(exc) and not debug:
            from skisim.commands._errors import one_line

            print(f"error: {type(exc).__name__}: {one_line(exc)}", file=sys.stderr)
            return 1
        from skisim.commands._errors import exit_status_for  # OS errors: one line, exit 2

        status = None if debug else exit_status_for(exc)
        if status is None:
            raise
        return status


if __name__ == "__main__":
    sys.exit(main())
