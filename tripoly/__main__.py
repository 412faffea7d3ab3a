"""``python -m tripoly``: the command line of :mod:`tripoly.cli`."""

import sys

from tripoly.cli import main

if __name__ == "__main__":
    sys.exit(main())
