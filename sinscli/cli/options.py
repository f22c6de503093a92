"""Shared click options, in one place, so every command spells them the same way and
gives them one meaning:

- ``-o/--output FILE`` (:class:`OutputFile`): a file name; a folder (existing, or ending
  with ``/``) is refused;
- ``-c/--config FILE.yaml``, ``--set KEY=VALUE`` (errors a ``--set`` causes name it:
  :func:`load_with_set`), ``--seed``, ``--force``;
- ``-q/--quiet``: no progress bar and no summary lines; progress bars go to stderr and
  only when it is a terminal (:func:`progress`, :func:`steps`).
"""

from __future__ import annotations

import contextlib
import math
import os
import re
import sys
from pathlib import Path

import click


class OutputFile(click.Path):
    """A file to write: refused (usage error naming the option) when it is an existing
    folder or ends with a path separator (``-o runs/`` would otherwise write ``runs``),
    when it is ``-`` (standard output: only `export` streams, and it says so with ``-``
    in ``suffixes``), or when its extension is not one of ``suffixes`` (lower case, with
    the dot; empty: any) — the extension says what is written, ``what``."""

    def __init__(self, suffixes: tuple[str, ...] = (), what: str | None = None):
        super().__init__(dir_okay=False, path_type=Path, allow_dash="-" in suffixes)
        self.suffixes = suffixes
        self.what = what

    def convert(self, value, param, ctx):
        text = os.fspath(value) if not isinstance(value, str) else value
        files = tuple(s for s in self.suffixes if s != "-")
        if not text.strip():
            self.fail(f"{text!r} is an empty file name; give a file name, e.g. "
                      f"out{files[0] if files else _suffix_hint(param)}", param, ctx)
        if text.endswith(("/", os.sep)):
            self.fail(f"{text!r} names a folder (it ends with '/'); give a file name, e.g. "
                      f"{text}out{files[0] if files else _suffix_hint(param)}",
                      param, ctx)
        if text == "-" and "-" not in self.suffixes:
            self.fail(f"'-' (standard output): this writes {self.what or 'a file'}, which "
                      "cannot go to a stream; give a file name (`sinscli export FILE -o -` "
                      "streams a table as CSV)", param, ctx)
        out = super().convert(value, param, ctx)
        if files and text != "-" and Path(text).suffix.lower() not in files:
            # raised by prepare_outputs after its checks against the inputs: `-o input.csv`
            # is refused as naming an input first, which is what matters most
            pending = ctx.meta.setdefault(WRONG_SUFFIX, []) if ctx is not None else None
            if pending is None:
                self.fail(wrong_suffix(text, files, self.what), param, ctx)
            pending.append((param.get_error_hint(ctx) if param is not None else "output",
                            wrong_suffix(text, files, self.what)))
        return out


#: ``click.Context.meta`` key of the outputs named with the wrong extension, refused by
#: :func:`sinscli.cli.outputs.prepare_outputs` once the outputs are checked against inputs
WRONG_SUFFIX = "sinscli.wrong_suffix"


def wrong_suffix(text: str, suffixes: tuple[str, ...], what: str | None) -> str:
    """The message for an output named with another extension than it is written in."""
    given = Path(text).suffix.lower()
    msg = (f"{text!r}: the extension says what is written, and this writes "
           f"{what or 'a ' + suffixes[0][1:] + ' file'}: give a name ending in "
           f"{', '.join(suffixes)} ({f'not {given}' if given else 'it has none'})")
    if suffixes[0] == ".parquet" and given in (".csv", ".tsv", ".txt", ".json", ".jsonl"):
        msg += (f"; for {given[1:].upper()}, write the Parquet and convert it: sinscli "
                f"export {Path(text).with_suffix('.parquet')} -o {text}")
    return msg


def _suffix_hint(param) -> str:
    return ".yaml" if param is not None and param.name in ("fits_path", "summary") else ".parquet"


#: the extensions of each kind of output file
PARQUET, YAML = (".parquet",), (".yaml", ".yml")


def output_option(required: bool = True, help: str = "Artefact to write.",
                  suffixes: tuple[str, ...] = (), what: str | None = None):
    """``-o/--output``: a file whose extension is one of ``suffixes`` (``what`` says what
    it holds, for the message)."""
    return click.option("-o", "--output", "output", type=OutputFile(suffixes, what),
                        required=required, help=help)


class OutputFolder(click.Path):
    """A folder to write: ``-`` (standard output) and an empty name are refused (click's
    Path would take ``-`` as a folder named '-')."""

    def __init__(self):
        super().__init__(file_okay=False, path_type=Path)

    def convert(self, value, param, ctx):
        text = os.fspath(value) if not isinstance(value, str) else value
        if text == "-":
            self.fail("'-' (standard output): this writes a folder of files, which cannot go "
                      "to a stream; give a folder name", param, ctx)
        if not text.strip():
            self.fail(f"{text!r} is an empty folder name; give a folder name", param, ctx)
        return super().convert(value, param, ctx)


def output_dir_option(required: bool = True, help: str = "Folder to write."):
    return click.option("-o", "--output", "output", type=OutputFolder(), required=required,
                        help=help)


force_option = click.option("--force", is_flag=True, help="Overwrite an existing output.")
config_option = click.option("-c", "--config", "config", type=click.Path(dir_okay=False, path_type=Path),
                             help="YAML config; command-line options override its keys.")
seed_option = click.option("--seed", type=click.IntRange(0), default=None,
                           help="Seed of the random generator (numpy PCG64).")
quiet_option = click.option("-q", "--quiet", is_flag=True,
                            help="No progress bar and no summary lines.")


def input_argument(name: str = "input"):
    # existence is checked by the artefact readers so the message names the file the same
    # way for every command; click's own check would say it differently
    return click.argument(name, type=click.Path(dir_okay=False, path_type=Path))


def show_progress(quiet: bool) -> bool:
    """Progress bars go to stderr and only to a terminal."""
    return not quiet and sys.stderr.isatty()


def progress(iterable, quiet: bool, label: str, length: int | None = None):
    """A click progress bar on stderr, or the bare iterable when not wanted."""
    if not show_progress(quiet):
        return _NullBar(iterable)
    return click.progressbar(iterable, length=length, label=label, file=sys.stderr)


class _NullBar:
    def __init__(self, iterable):
        self._it = iterable

    def __enter__(self):
        return self._it

    def __exit__(self, *exc):
        return False


@contextlib.contextmanager
def steps(quiet: bool, label: str, count: int):
    """A progress bar over ``count`` steps of a command whose library call gives no finer
    progress; yields ``advance(name)``, called as each step finishes (a no-op without a
    terminal or with ``-q``)."""
    if not show_progress(quiet):
        yield lambda name=None: None
        return
    with click.progressbar(length=count, label=label, file=sys.stderr,
                           item_show_func=lambda name: name) as bar:
        yield lambda name=None: bar.update(1, name)


def summary(quiet: bool, text: str, err: bool = True) -> None:
    """A summary line (what was written) on stderr, unless ``-q``: standard output is for
    data (``export -o -``, ``import --guess``, ``methods``, ``info``)."""
    if quiet:
        return
    from sinscli.cli.main import json_report

    report = json_report()
    if report is not None:
        report["summary"].append(text)
    else:
        click.echo(text, err=err)


def say(text: str) -> None:
    """A summary line of a command that has checked ``-q`` itself: on stderr, or into the
    ``--json`` report."""
    summary(False, text)


def parse_set(values: tuple[str, ...]) -> dict:
    """``--set key.sub=value`` pairs into a nested dict; values parsed as YAML scalars."""
    import yaml

    out: dict = {}
    for item in values:
        if "=" not in item:
            raise click.BadParameter(f"{item!r} is not KEY=VALUE", param_hint="'--set'")
        key, raw = item.split("=", 1)
        try:
            value = yaml.safe_load(raw)
        except yaml.YAMLError:
            raise click.BadParameter(f"value of {key!r} does not parse: {raw!r}",
                                     param_hint="'--set'") from None
        node = out
        parts = key.strip().split(".")
        if not all(parts):
            raise click.BadParameter(f"{item!r}: empty key", param_hint="'--set'")
        for i, part in enumerate(parts[:-1]):
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise click.BadParameter(f"{key}: {'.'.join(parts[:i + 1])!r} was set to a "
                                         "value, not a mapping", param_hint="'--set'")
        node[parts[-1]] = value
    return out


def _names_key(set_key: str, key: str) -> bool:
    """Whether a message's key ``key`` is the ``--set`` key (or a part, or a unit spelling)."""
    key = re.sub(r"\[\d+\]", "", key)
    return (set_key == key or set_key.startswith(key + ".") or set_key.startswith(key + "_")
            or key.startswith(set_key + ".") or key.startswith(set_key + "_"))


def _culprit(items: tuple[str, ...], load, message: str) -> str | None:
    """The ``--set`` item(s) an error of ``load`` comes from, or None if the file's."""
    from sinscli.errors import ConfigError

    try:
        load({})
    except ConfigError as exc:
        if str(exc) == message:
            return None                              # the config file alone says so
    named = re.findall(r"'([A-Za-z0-9_.\[\]]+)'", message)
    # the last --set of a key is the one in force (parse_set keeps it): look from the end
    for item in reversed(items):
        set_key = item.split("=", 1)[0].strip()
        if any(_names_key(set_key, k) for k in named):
            return item
    for item in reversed(items):
        try:
            load(parse_set((item,)))
        except ConfigError:
            return item
    return " --set ".join(items)


def load_with_set(items: tuple[str, ...], load, where: Path | str | None):
    """``load(overrides)`` with the ``--set`` items; an error they cause names them.

    Parameters
    ----------
    items : the ``--set`` values as given.
    load : callable(dict) -> config, e.g. ``lambda ov: load_config(path, Cls, ov)``.
    where : the config file (None without one), whose name the loader's messages start with.

    Raises
    ------
    ConfigError
        ``--set motion.omega_hz=20: unknown key 'motion'`` when the ``--set`` is at fault;
        the loader's own message (naming the file) when the file is.
    """
    from sinscli.errors import ConfigError

    overrides = parse_set(items)
    try:
        return load(overrides)
    except ConfigError as exc:
        message = str(exc)
        if where is None and message.startswith("options: "):
            # no config file: the keys come from the defaults, --set and the command's options
            exc.message = message = "no --config given: " + message[len("options: "):]
            exc.args = (message,)
        if not items:
            raise
        culprit = _culprit(items, load, message)
        if culprit is None:
            raise
        for prefix in (f"{where}: " if where is not None else None, "options: ",
                       "no --config given: "):
            if prefix and message.startswith(prefix):
                message = message[len(prefix):]
                break
        raise ConfigError(f"--set {culprit}: {message}") from None


def complete_method(ctx, param, incomplete: str):
    """Shell completion of ``-m/--method``: the registered names and aliases starting with
    what was typed (aliases case-insensitively), each with its one-line description."""
    from click.shell_completion import CompletionItem

    from sinscli.integrators.registry import load_methods

    out = []
    for name, m in load_methods().items():
        for word in (name, *m.aliases):
            if word.lower().startswith(incomplete.lower()):
                out.append(CompletionItem(word, help=m.description.split(". ")[0][:70]))
    return out


def set_option(example: str):
    """``--set KEY=VALUE`` (repeatable); ``example`` is a valid override of the command
    (its help shows it, and tests/test_help_examples.py runs it)."""
    return click.option("--set", "overrides", multiple=True, metavar="KEY=VALUE",
                        help=f"Override a config key (dotted path), e.g. --set {example}.")


def time_span(ctx, param, value):
    """click callback for a ``T0:T1`` option (seconds): ``[t0, t1]`` with t1 > t0, or None.
    (``T0:`` is for :func:`open_time_span`.)"""
    if value is not None and value.split(":")[-1].strip() == "" and ":" in value:
        raise click.BadParameter(f"{value!r}: give the end too, T0:T1 (seconds, e.g. 0:60)")
    return open_time_span(ctx, param, value)


def open_time_span(ctx, param, value):
    """click callback for a ``T0:T1`` option (seconds) that may leave its end open: ``T0:``
    runs to the end of the record (t1 = inf)."""
    if value is None:
        return None
    try:
        t0, t1 = (float(v) if v.strip() or k == 0 else math.inf
                  for k, v in enumerate(value.split(":")))
    except ValueError:
        raise click.BadParameter(f"{value!r} is not T0:T1 or T0: (seconds, e.g. 0:60 or "
                                 "30:)") from None
    # T1 = inf only from an empty end (T0:): "0:inf" or "0:nan" typed out are refused
    open_end = value.split(":")[-1].strip() == ""
    bad = [n for n, v in (("T0", t0), ("T1", t1))
           if not (math.isfinite(v) or (n == "T1" and open_end))]
    if bad:
        raise click.BadParameter(f"{value!r}: {' and '.join(bad)} is not a finite time in "
                                 "seconds (e.g. 0:60, or 30: to the end)")
    if not t1 > t0:
        raise click.BadParameter(f"{value!r}: T1 must be after T0")
    return [t0, t1]
