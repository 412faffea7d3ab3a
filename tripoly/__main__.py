"""``python -m tripoly``: the command line of :mod:`tripoly.cli`.

As the entry point of the process it lets :func:`tripoly.cli.main` end the process
without the interpreter's shutdown after the commands that allow it (``exit_fast``).
"""

import sys

from tripoly.cli import main

if __name__ == "__main__":
    sys.exit(main(exit_fast=True))
