"""Exceptions the command line turns into exit codes."""


class InputError(Exception):
    """Bad user input: printed as one line, exit code 2."""
