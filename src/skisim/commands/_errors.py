"""Operating-system errors at the command line: one line and an exit status, never a traceback.

:func:`skisim.cli.main` hands every exception that is neither a
:class:`~skisim.specs.SpecError` nor a solver failure to :func:`exit_status_for`:

- ``BrokenPipeError`` (``skisim study ... | head`` closed our stdout): exit quietly with
  :data:`EXIT_BROKEN_PIPE` (141 = 128 + SIGPIPE, what a shell reports for a command killed by a
  closed pipe); everything written to files is complete, nothing more is printed;
- any other ``OSError`` (a file that cannot be read or written, a full disk, a path through a
  regular file): ``error: <path>: <reason>`` on stderr, exit 2 like other bad input;
- ``UnicodeDecodeError`` (a binary file where text was expected): one line, exit 2.

Anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import os
import sys

#: Exit status when stdout was closed by the reader (128 + SIGPIPE).
EXIT_BROKEN_PIPE = 141
#: Exit status of bad input (SpecError, an OS error on a file the user named).
EXIT_BAD_INPUT = 2


def one_line(text) -> str:
    """``text`` with line breaks and other control characters escaped (``\\n``, ``\\x1e``),
    so that an error message quoting user input stays one line on the terminal."""
    text = str(text)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in text)


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush raises nothing more."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass


def os_error_line(exc: OSError) -> str:
    """``error: <path>: <reason>`` for an OSError (without the errno noise)."""
    reason = exc.strerror or str(exc) or type(exc).__name__
    names = [str(name) for name in (exc.filename, exc.filename2) if name is not None]
    where = " -> ".join(names)
    return f"error: {where}: {reason}" if where else f"error: {type(exc).__name__}: {reason}"


def exit_status_for(exc: BaseException) -> int | None:
    """The exit status for ``exc`` after printing its one line, or None if it is not an OS error
    (the caller re-raises it)."""
    if isinstance(exc, BrokenPipeError):
        _silence_stdout()
        return EXIT_BROKEN_PIPE
    if isinstance(exc, OSError):
        print(one_line(os_error_line(exc)), file=sys.stderr)
        return EXIT_BAD_INPUT
    if isinstance(exc, UnicodeDecodeError):
        print(f"error: input is not UTF-8 text ({exc.reason} at byte {exc.start})",
              file=sys.stderr)
        return EXIT_BAD_INPUT
    return None
