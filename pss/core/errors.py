"""The error classes every layer of pss raises for bad input or a refused request.

:class:`PssError` is the one base class: the command line prints its message and exits with
code 2, and anything else that escapes is an internal error (exit 1, traceback in a log file).
Each layer defines its typed errors as subclasses (airplane file, campaign, usage, ...).
"""

from __future__ import annotations


class PssError(Exception):
    """Bad input, or a request that pss refuses; the message names the file, key and value."""


class NotSupported(PssError, ValueError, NotImplementedError):
    """An optional capability (critical boundary, Phillips' rate, certificate, ...) that this
    predictor does not provide (a ValueError too: callers that caught the former
    ``LinearOnlyError`` as one keep working)."""


class ArgumentError(PssError, ValueError):
    """A bad argument to a public call (a degree that is not 5 or 9, a range with low >= high, a
    NaN angle, ...); the message names the argument and its value. A ValueError too, so callers
    that caught ValueError keep working, and a PssError, so one ``except pss.PssError`` catches
    every refusal of pss."""
