"""Exceptions of the planner package (bad input and bad files; a failed plan is a result)."""


class PlanFileError(ValueError):
    """A plan file that is malformed or does not match its scenario/robot; names file and field."""


class SweepError(ValueError):
    """A sweep grid or executor setting that cannot run (refused before any work)."""


class SweepFileError(ValueError):
    """A sweep result file (row) that is malformed or belongs to another cell; names the file."""


class TrialError(ValueError):
    """A simulated trial that cannot run: MuJoCo missing, a bad state index, error level or
    option, or a trial result file that is malformed (names the file and field)."""


class StartError(ValueError):
    """A start stance that cannot begin a plan: a sole not on a surface, beyond its edge or
    covered, or a colliding posture (names the limb, the surface and the distance)."""
