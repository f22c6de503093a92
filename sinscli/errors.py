"""Domain errors: bad input a user can fix. The CLI turns them into one line and exit 1.

A :class:`SinsError` carries *what* is at fault as fields — the parameter (``option``, the
library's own name for it, e.g. ``bias_window``), the config or artefact ``key``, the
``file``, the ``column`` and the offending ``value`` — beside a message that says *why*
in the library's words. A caller maps the fields to its own words: the command line maps
``option`` to its flag (:func:`SinsError.render`), a notebook user reads the fields.
A message may name other parameters too, as ``<<name>>`` (``"give <<section>> or
<<window>>, not both"``): :meth:`SinsError.render` spells them as the caller does.
A function that does not know the file it works on raises without one; the caller that
does adds it on the way out (:meth:`SinsError.located`), so no ``where`` string is
threaded through the library.

Anything else that escapes a command is a bug of ours: the CLI shows it as one line asking
for a report and exits with :data:`EXIT_INTERNAL`.
"""

from __future__ import annotations

import re
from typing import Callable

#: exit code of a domain error (bad input, an output that may not be written, too little memory)
EXIT_DOMAIN = 1
#: exit code of a usage error (click's)
EXIT_USAGE = 2
#: exit code of an internal error (a bug): EX_SOFTWARE of sysexits.h
EXIT_INTERNAL = 70
#: exit code after Ctrl-C (SIGINT): 128 + 2, as a shell reports it
EXIT_INTERRUPTED = 130
#: exit code after SIGTERM: 128 + 15
EXIT_TERMINATED = 143


class SinsError(Exception):
    """A domain failure: a message and the fields that say what is at fault.

    Parameters
    ----------
    message : str, why (without the file or the option: :meth:`render` puts them first).
    option : str, the library's name of the parameter at fault (``"bias_window"``).
    key : str, a config or artefact key (dotted path).
    file : str or path-like, the file at fault.
    column : str, a column of a table.
    value : the offending value, as the user gave it (rendered with ``str``).
    """

    def __init__(self, message: str = "", *, option: str | None = None,
                 key: str | None = None, file=None, column: str | None = None,
                 value=None):
        super().__init__(message)
        self.message = message
        self.option = option
        self.key = key
        self.file = None if file is None else str(file)
        self.column = column
        self.value = value

    def located(self, file) -> "SinsError":
        """This error with ``file`` set, unless it names one already (returns itself)."""
        if self.file is None and file is not None:
            self.file = str(file)
        return self

    def render(self, flag: Callable[[str], str] | None = None) -> str:
        """The one-line text: ``file: option value: message``, each part only when known.
        ``flag`` maps an option name to the caller's word for it (the CLI's ``--flag``);
        without it the option is shown by its library name."""
        head = []
        if self.file is not None and not self.message.startswith(self.file):
            head.append(f"{self.file}:")
        if self.option is not None:
            name = flag(self.option) if flag is not None else self.option
            head.append(name if self.value is None else f"{name} {_show(self.value)}")
            head[-1] += ":"
        text = _NAMED.sub(lambda m: flag(m.group(1)) if flag is not None else m.group(1),
                          self.message)
        return " ".join(head + [text]) if head else text

    def __str__(self) -> str:
        return self.render()


#: a parameter named inside a message, ``<<name>>``
_NAMED = re.compile(r"<<(\w+)>>")


def _show(value) -> str:
    if isinstance(value, (tuple, list)) and len(value) == 2 and all(
            isinstance(v, (int, float)) for v in value):
        return f"{value[0]:g}:{value[1]:g} s"          # a time span, as the CLI takes it
    if isinstance(value, (tuple, list)):
        return " ".join(f"{v:g}" if isinstance(v, float) else str(v) for v in value)
    return str(value)


class ArtefactError(SinsError):
    """An artefact (Parquet or YAML) is missing, unreadable or of the wrong schema."""


class ConfigError(SinsError):
    """A config file or option value is invalid."""


class UsageError(ConfigError):
    """Options that do not go together, one that needs another, or a value outside its
    domain, found before any input is read: the CLI reports it as a usage error (exit 2)."""


class OutputError(ArtefactError):
    """An output cannot be written (folder missing or not writable, disk full, ...)."""


class ResourceError(SinsError):
    """A run would need more memory than the machine has available."""
