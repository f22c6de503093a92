"""Domain errors: bad input a user can fix. The CLI turns them into one line and exit 1.

Anything else that escapes a command is a bug of ours: the CLI shows it as one line asking
for a report and exits with :data:`EXIT_INTERNAL`.
"""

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
    """A domain failure with a message that names the file, column, key or option at fault."""


class ArtefactError(SinsError):
    """An artefact (Parquet or YAML) is missing, unreadable or of the wrong schema."""


class ConfigError(SinsError):
    """A config file or option value is invalid."""


class OutputError(ArtefactError):
    """An output cannot be written (folder missing or not writable, disk full, ...)."""


class ResourceError(SinsError):
    """A run would need more memory than the machine has available."""
