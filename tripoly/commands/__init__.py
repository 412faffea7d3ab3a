"""The subcommands of the ``tripoly`` command line, one module per command group.

This package is the only place where the command line meets the exact layers: each module
imports ``geometry``, ``polytopes``, ``formulations``, ``proofs`` or ``tripoly.search`` and
exposes ``register(subparsers)`` (see :mod:`tripoly.cli`).  Nothing below ``tripoly``
imports from here.
"""
