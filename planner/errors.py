"""Exceptions of the planner package (bad input and bad files; a failed plan is a result)."""


class PlanFileError(ValueError):
    """A plan file that is malformed or does not match its scenario/robot; names file and field."""
