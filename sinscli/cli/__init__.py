"""The command line: one click module per subcommand, and the options they share.

Command modules parse, read, call one library function, write.
"""
