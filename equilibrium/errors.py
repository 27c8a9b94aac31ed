"""Every exception the equilibrium library raises on purpose.

Bad input is always a ``ValueError`` or ``TypeError`` (or a subclass of them, below)
whose message names the argument and what was expected. "No equilibrium" is never an
exception: it is the result ``False``.
"""


class EquilibriumError(Exception):
    """Base class of the library's own exceptions."""


class UnknownMethodError(EquilibriumError, ValueError):
    """A method name that is not registered; the message lists the available ones."""


class NotQuasiFlatError(EquilibriumError, ValueError):
    """The ``qf`` test was asked for contacts whose cones do not all contain the vertical.

    The quasi-flat condition of section IV (the gravity direction lies in every
    linearised friction cone) is what makes the 2-D hull a sufficient test; without it
    the hull would give wrong answers, so the test refuses to be built.
    """


class SolverError(EquilibriumError, RuntimeError):
    """A numerical solver returned a status the method cannot interpret."""


class UsageError(EquilibriumError, ValueError):
    """A command-line mistake found after parsing (an output path that cannot be written, ...)."""
