"""``python -m sinscli``: the command line."""

from sinscli.cli.main import main

main()
