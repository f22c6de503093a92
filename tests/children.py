"""Child processes of the tests: what a child ``sinscli`` must not inherit from the run."""

from __future__ import annotations

import signal


def default_sigint() -> None:
    """``preexec_fn`` of a child that a test interrupts with SIGINT: SIGINT back to its
    default there. A suite started with SIGINT ignored (from a background shell, under
    ``nohup`` in one, by many CI runners) hands SIG_IGN on through exec, and Python then
    installs no KeyboardInterrupt handler, so the child would not see the "Ctrl-C" at all;
    in a terminal, where the tests' claims are about, the child starts with the default."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
