"""Exceptions of the scenarios package."""


class ScenarioError(ValueError):
    """A scenario file or value that does not follow the format.

    The message names the file (when there is one), the field (a JSON path such as
    ``surfaces[3].size``) and what was expected.
    """


class UnknownScenarioError(ScenarioError):
    """A scenario name that is neither built in nor an existing file; lists the built-ins."""
