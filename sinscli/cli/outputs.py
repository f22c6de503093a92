"""The output and seed contract of every command, in one place.

Each command that writes files calls :func:`prepare_outputs` before any work: an output
must differ from every input and from the other outputs (:func:`refuse_shared`, also for
a folder), and an existing output is refused unless ``--force``. Files written next to a main output (the sweep's fits, the
study's summary, a session's stand states) are named by :func:`sibling`. A command that
draws random numbers turns ``--seed`` into its generator with :func:`seeded`, which also
gives the metadata entry that lets the run be repeated.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable

from sinscli.errors import ArtefactError

#: the extension of the main outputs that :func:`sibling` replaces
MAIN_SUFFIX = ".parquet"


def sibling(output: Path | str, suffix: str) -> Path:
    """The file beside ``output`` that carries ``suffix`` instead of ``.parquet``.

    Parameters
    ----------
    output : path of the command's main output, e.g. ``runs/fig5.parquet``.
    suffix : what replaces the ``.parquet`` extension, e.g. ``".fits.yaml"``.

    Returns
    -------
    Path
        ``runs/fig5.fits.yaml`` for the example. An output without the ``.parquet``
        extension keeps its whole name (``runs/fig5.v2`` -> ``runs/fig5.v2.fits.yaml``),
        so two outputs that differ only after their last dot never share a sibling.
    """
    output = Path(output)
    return output.with_name(output.name.removesuffix(MAIN_SUFFIX) + suffix)


def _same_file(a: Path, b: Path) -> bool:
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        return os.path.samefile(a, b)          # hard links: two names, one file
    except OSError:                            # either does not exist yet
        return False


def refuse_shared(outputs: Iterable[Path | str | None],
                  inputs: Iterable[Path | str | None] = ()) -> list[Path]:
    """Refuse an output that is also an input or another output.

    Parameters
    ----------
    outputs : the files (or folder) the command will write; None entries are ignored.
    inputs : the files (or folders) it reads; None entries are ignored.

    Returns
    -------
    list of Path
        The outputs, in order.

    Raises
    ------
    ArtefactError
        One line naming both when two of them are one file or folder (same path, symbolic
        or hard link) — whatever ``--force`` says, since writing would destroy what the
        command reads or writes elsewhere.
    """
    outs = [Path(p) for p in outputs if p is not None]
    ins = [Path(p) for p in inputs if p is not None]
    for i, out in enumerate(outs):
        for role, others in (("input", ins), ("output", outs[:i])):
            for other in others:
                if _same_file(out, other):
                    raise ArtefactError(f"{out}: the same file as the {role} {other} (an output "
                                        "must differ from every input and every other output)")
    return outs


def prepare_outputs(outputs: Iterable[Path | str | None], inputs: Iterable[Path | str | None] = (),
                    force: bool = False) -> list[Path]:
    """Refuse a command's output files before it reads or computes anything.

    Parameters
    ----------
    outputs : the files the command will write (None entries are ignored).
    inputs : the files it reads (None entries are ignored).
    force : overwrite outputs that exist (``--force``).

    Returns
    -------
    list of Path
        The outputs, in order.

    Raises
    ------
    ArtefactError
        As :func:`refuse_shared`; or one line naming the output when it exists without
        ``force``, is a folder, or its folder does not exist.
    """
    import click

    from sinscli.cli.options import WRONG_SUFFIX
    from sinscli.io import check_output

    outs = refuse_shared(outputs, inputs)
    ctx = click.get_current_context(silent=True)
    wrong = ctx.meta.get(WRONG_SUFFIX) if ctx is not None else None
    if wrong:
        hint, message = wrong[0]
        raise click.BadParameter(message, param_hint=hint)
    for out in outs:
        check_output(out, force)
    from sinscli.cli.main import json_report

    report = json_report(ctx)
    if report is not None:
        report["outputs"].extend(str(o) for o in outs if str(o) not in report["outputs"])
    return outs


def seeded(seed: int | None):
    """The random generator of a run and the metadata that repeats it.

    Parameters
    ----------
    seed : ``--seed`` (a non-negative integer) or None for fresh entropy.

    Returns
    -------
    rng : numpy.random.Generator
        PCG64 seeded with ``seed`` (``numpy.random.default_rng(seed)``).
    meta : dict
        ``{"seed": n}`` with the seed used — the drawn one when ``seed`` is None — to be
        merged into the artefacts' metadata.
    """
    import numpy as np

    if seed is None:
        # 32 bits: short enough to read off an artefact and type back as --seed
        seed = int(np.random.SeedSequence().entropy % 2**32)
    return np.random.default_rng(seed), {"seed": int(seed)}
