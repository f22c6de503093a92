"""The `sinscli` command group.

Subcommands are loaded lazily from :data:`COMMANDS` so that ``sinscli --help`` does not
import numpy, pandas or matplotlib.
"""

from __future__ import annotations

import importlib
import click

from sinscli import __version__

#: subcommand name -> (module, attribute, one-line help shown by ``sinscli --help``)
COMMANDS: dict[str, tuple[str, str, str]] = {
    "simulate": ("sinscli.cli.simulate", "simulate", "Generate IMU recordings with exact truth."),
    "import": ("sinscli.cli.import_cmd", "import_cmd", "Turn a CSV recording into an IMU Parquet."),
    "calibrate": ("sinscli.cli.calibrate", "calibrate", "Estimate calibration coefficients."),
    "integrate": ("sinscli.cli.integrate", "integrate", "Attitude from gyro data by a chosen method."),
    "sweep-coning": ("sinscli.cli.sweep", "sweep_coning", "Coning-drift sweeps with model fits."),
    "report": ("sinscli.cli.report", "report", "Figures and tables from artefacts."),
    "methods": ("sinscli.cli.methods", "methods", "List the integration methods."),
    "info": ("sinscli.cli.info", "info", "Show an artefact's schema, metadata and columns."),
    "align": ("sinscli.cli.align", "align", "Initial attitude by leveling and gyrocompassing."),
    "noise": ("sinscli.cli.noise", "noise", "Allan deviation and noise terms of a static record."),
    "advise": ("sinscli.cli.advise", "advise", "Method and gyro rate that meet a drift budget."),
    "export": ("sinscli.cli.export", "export", "A Parquet artefact as CSV or JSON lines."),
    "plot": ("sinscli.cli.plot", "plot", "The figure of an artefact (PNG, SVG, PDF)."),
}


class DomainFailure(click.ClickException):
    """A :class:`~sinscli.errors.SinsError` shown by click as one line, exit code 1."""

    exit_code = 1


class InternalFailure(click.ClickException):
    """A bug of ours (any other exception): one line asking for a report, exit code 70
    (EX_SOFTWARE), so that scripts can tell it from bad input (1)."""

    exit_code = 70


class Interrupted(click.ClickException):
    """Ctrl-C (SIGINT) or SIGTERM: one line, exit code 130 (143 for SIGTERM); the atomic
    writes have removed their temporary files, so nothing half-written is left."""

    exit_code = 130


class Terminated(BaseException):
    """Raised by the SIGTERM handler of :func:`main` (a BaseException, as Ctrl-C is, so that
    no ``except Exception`` of the library swallows it)."""


class LazyGroup(click.Group):
    """A group whose subcommands are imported only when used (``commands=`` mapping)."""

    def __init__(self, *args, lazy_commands: dict | None = None, **kwargs):
        super().__init__(*args, **kwargs)
        self.lazy_commands = COMMANDS if lazy_commands is None else lazy_commands

    def list_commands(self, ctx):
        return sorted(self.lazy_commands)

    def get_command(self, ctx, name):
        # a table entry whose module is missing fails loudly here (and in
        # tests/test_cli_contract.py), it is never hidden from the user
        spec = self.lazy_commands.get(name)
        if spec is None:
            return None
        module = importlib.import_module(spec[0])
        cmd = getattr(module, spec[1])
        # the last command resolved is the one run: flag_of spells its options
        ctx.find_root().meta["sinscli.command"] = cmd
        return cmd

    def format_commands(self, ctx, formatter):
        rows = [(name, spec[2]) for name, spec in sorted(self.lazy_commands.items())]
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)

    def invoke(self, ctx):
        # Bad input must never reach the user as a traceback: domain errors (and the
        # environment's: a file we may not read, a full disk) become one line and exit 1;
        # Ctrl-C exits 130 (SIGTERM 143); anything else is a bug, one line and exit 70
        # unless --debug.
        # the group's callback (which sets ctx.obj, --json and -v among it) runs inside
        import time

        start = time.perf_counter()
        try:
            out = self._invoke(ctx)
        except click.ClickException as exc:
            _finish(ctx, exc.exit_code, exc.format_message(), start)
            raise
        except click.exceptions.Exit as exc:
            if exc.exit_code:
                _finish(ctx, exc.exit_code, None, start)
            raise
        _finish(ctx, 0, None, start)
        return out

    def _invoke(self, ctx):
        from sinscli.errors import EXIT_INTERRUPTED, EXIT_TERMINATED, SinsError, UsageError

        def debug():
            return (ctx.obj or {}).get("debug")

        try:
            return super().invoke(ctx)
        except (click.exceptions.Exit, click.exceptions.Abort, click.ClickException):
            raise
        except (KeyboardInterrupt, Terminated) as exc:
            if debug():
                raise
            signal_name = "SIGTERM" if isinstance(exc, Terminated) else "Ctrl-C"
            failure = Interrupted(f"interrupted ({signal_name}); no output was left "
                                  "half-written")
            failure.exit_code = EXIT_TERMINATED if isinstance(exc, Terminated) \
                else EXIT_INTERRUPTED
            raise failure from None
        except BrokenPipeError:
            # the reader went away (`sinscli info … | head`): not an error of ours
            import os
            import sys

            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            ctx.exit(0)
        except UsageError as exc:
            if debug():
                raise
            raise click.UsageError(_one_line(exc.render(flag_of)), ctx=ctx) from exc
        except SinsError as exc:
            if debug():
                raise
            raise DomainFailure(_one_line(exc.render(flag_of))) from exc
        except OSError as exc:
            if debug():
                raise
            if not exc.filename:
                raise _internal(exc) from exc
            raise DomainFailure(f"{exc.filename}: {exc.strerror or exc}") from exc
        except Exception as exc:
            if debug():
                raise
            raise _internal(exc) from exc


#: library parameter names whose flag is not the name with ``_`` -> ``-``
FLAGS = {"method": "-m/--method", "coning_window_s": "--coning-window", "sections": "--section"}


def flag_of(option: str) -> str:
    """The command-line flag of a library parameter name: the running command's own
    option of that name (``calibrate --method``, ``integrate -m/--method``), else the name
    of :data:`FLAGS`, else ``--`` and the name with ``_`` -> ``-`` (click derives a
    parameter's name from its long flag, so this inverts it)."""
    ctx = click.get_current_context(silent=True)
    cmd = ctx.find_root().meta.get("sinscli.command") if ctx is not None else None
    want = FLAGS.get(option)
    for p in getattr(cmd, "params", ()):
        if isinstance(p, click.Option) and p.name == option:
            if want and all(part in p.opts for part in want.split("/")):
                return want
            longs = [o for o in p.opts if o.startswith("--")]
            return longs[0] if longs else p.opts[0]
    return want or "--" + option.replace("_", "-")


def _one_line(text: str) -> str:
    lines = [line for line in text.splitlines() if line.strip()]
    return lines[0] if lines else text


def _internal(exc: BaseException) -> InternalFailure:
    what = _one_line(str(exc))
    if isinstance(exc, MemoryError):
        what = (what + ": " if what else "") + "out of memory although the memory estimate " \
            "allowed the run"
    return InternalFailure(f"internal error: {type(exc).__name__}: {what} (a bug of sinscli: "
                           "please report it; rerun with --debug for the traceback)")


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="sinscli")
@click.option("--debug", is_flag=True, help="Show full tracebacks on errors.")
@click.option("--json", "as_json", is_flag=True,
              help="End with one JSON object on stdout (on stderr when the command's data "
                   "goes to stdout): the command, ok, exit code, the outputs it set out to "
                   "write, its summary lines (instead of on stderr) and the error; `methods` "
                   "and `info` print their data as JSON.")
@click.option("-v", "--verbose", is_flag=True,
              help="After the command, say how long it took, its peak memory and whether its "
                   "kernels ran from the ahead-of-time build or on numba's JIT (stderr).")
@click.pass_context
def cli(ctx: click.Context, debug: bool, as_json: bool, verbose: bool) -> None:
    """Strapdown inertial attitude toolchain: simulate, import, calibrate, integrate and
    study coning drift, with Parquet/YAML artefacts.

    \b
    Example:
      sinscli simulate motion --config configs/thesis/fig4.yaml -o runs/coning.parquet
      sinscli methods
    """
    ctx.ensure_object(dict)
    ctx.obj["debug"] = debug
    ctx.obj["verbose"] = verbose
    if as_json:
        ctx.obj["json"] = {"outputs": [], "summary": []}
    if ctx.invoked_subcommand is not None and not ctx.resilient_parsing:
        from sinscli.memory import memory_limit_setting

        memory_limit_setting()          # a malformed SINSCLI_MEMORY_LIMIT, named, whatever runs


def _kernels_used() -> str:
    """How the compiled kernels ran, when any did: '' if none were loaded."""
    import sys

    if "sinscli.compiled" not in sys.modules or not sys.modules["sinscli.compiled"].REGISTRY:
        return ""
    status = sys.modules["sinscli.compiled"].status()
    jit = "numba" in sys.modules
    if status["built"] and not jit:
        return ", kernels built ahead of time"
    return f", kernels on numba's JIT ({status['why'] or 'a call the build does not take'})"


def _finish(ctx: click.Context, code: int, error: str | None, start: float) -> None:
    """After a run: with ``-v`` its time and peak memory on stderr; with ``--json`` its
    object on stdout (`methods` and `info` print their own). Once: a subgroup
    (`simulate`) invokes through here too."""
    import json
    import resource
    import time

    obj = ctx.obj or {}
    if obj.get("finished"):
        return
    obj["finished"] = True
    elapsed = time.perf_counter() - start
    # the innermost group finishes first: its path names the whole command
    command = " ".join(w for w in (ctx.command_path.split(" ", 1)[1:]
                                   + [ctx.invoked_subcommand or ""]) if w)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0     # KiB on Linux
    if obj.get("verbose"):
        click.echo(f"sinscli {command}: {elapsed:.3g} s, peak memory "
                   f"{peak_mb:.0f} MB (resident), exit {code}{_kernels_used()}", err=True)
    report = obj.get("json")
    if report is None and ctx.params.get("as_json"):
        report = {"outputs": [], "summary": []}      # refused before the group's callback
    if report is None or report.get("done"):
        return
    body = {"command": command or None, "ok": code == 0, "exit_code": code,
            "outputs": report["outputs"], "summary": report["summary"], "error": error,
            "elapsed_s": elapsed, "peak_memory_mb": peak_mb}
    # a command whose data went to stdout (`export -o -`, `import --guess`) keeps it clean
    click.echo(json.dumps(body), err=bool(report.get("stdout_data")))


def data_on_stdout() -> None:
    """Say that this run writes its data to stdout: the ``--json`` object goes to stderr."""
    report = json_report()
    if report is not None:
        report["stdout_data"] = True


def json_report(ctx: click.Context | None = None) -> dict | None:
    """The ``--json`` report being collected for this run, or None without ``--json``."""
    ctx = ctx or click.get_current_context(silent=True)
    root = ctx.find_root() if ctx is not None else None
    return (root.obj or {}).get("json") if root is not None else None


def _on_sigterm(signum, frame):
    raise Terminated()


def main() -> None:
    """Console entry point. SIGTERM is turned into :class:`Terminated` so that a killed run
    removes its temporary files as Ctrl-C does (SIGKILL cannot be caught: the next run
    removes them)."""
    import signal

    try:
        signal.signal(signal.SIGTERM, _on_sigterm)
    except (ValueError, OSError):        # not the main thread
        pass
    cli(prog_name="sinscli")
