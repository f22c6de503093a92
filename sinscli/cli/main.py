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
}


class DomainFailure(click.ClickException):
    """A :class:`~sinscli.errors.SinsError` shown by click as one line, exit code 1."""

    exit_code = 1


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
        return getattr(module, spec[1])

    def format_commands(self, ctx, formatter):
        rows = [(name, spec[2]) for name, spec in sorted(self.lazy_commands.items())]
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)

    def invoke(self, ctx):
        # Bad input must never reach the user as a traceback: domain errors become one
        # line and exit 1; anything else is a bug, still one line unless --debug.
        from sinscli.errors import SinsError

        try:
            return super().invoke(ctx)
        except (click.exceptions.Exit, click.exceptions.Abort, click.ClickException):
            raise
        except BrokenPipeError:
            # the reader went away (`sinscli info … | head`): not an error of ours
            import os
            import sys

            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
            ctx.exit(0)
        except SinsError as exc:
            if (ctx.obj or {}).get("debug"):
                raise
            raise DomainFailure(str(exc)) from exc
        except Exception as exc:
            if (ctx.obj or {}).get("debug"):
                raise
            raise DomainFailure(f"internal error: {type(exc).__name__}: {exc} "
                                "(rerun with --debug for the traceback)") from exc


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, "--version", prog_name="sinscli")
@click.option("--debug", is_flag=True, help="Show full tracebacks on errors.")
@click.pass_context
def cli(ctx: click.Context, debug: bool) -> None:
    """Strapdown inertial attitude toolchain: simulate, import, calibrate, integrate and
    study coning drift, with Parquet/YAML artefacts.

    \b
    Example:
      sinscli simulate motion --config configs/thesis/fig4.yaml -o runs/coning.parquet
      sinscli methods
    """
    ctx.ensure_object(dict)
    ctx.obj["debug"] = debug


def main() -> None:
    """Console entry point."""
    cli(prog_name="sinscli")
