"""Exceptions of the robots package."""


class RobotError(ValueError):
    """A robot description that does not match its model (a joint or frame missing, a bad
    size), or a bad argument to a robot query; the message names the field."""


class UnknownRobotError(RobotError):
    """A robot name that is not registered; the message lists the registered names."""
