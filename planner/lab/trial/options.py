"""Settings of a simulated trial (frozen; units in the field docs)."""

from __future__ import annotations

from dataclasses import dataclass

from scenarios.rules import Number, check_fields

from ...errors import TrialError

ERROR_DRAWS = ("vertex", "uniform")
#: Default error levels of a plan's trials, as multiples of its scenario's own e_max.
LEVEL_FACTORS = (0.0, 0.5, 1.0, 1.5)


@dataclass(frozen=True)
class TrialOptions:
    """How a state is simulated and judged.

    Attributes:
        seconds: simulated time of one trial, s (default 2).
        timestep: MuJoCo time step, s (default 0.002: survival within one trial in ten of a
            1 ms step on rubble states, at half the time; measured).
        kp: joint stiffness of the posture PD, N m/rad (default 3000; 300 lets the scaled
            Talos sag out of its posture in 2 s, measured).
        kd: joint damping, N m s/rad (default 60).
        force_gain: integral gain of the wrench loop that drives each limb's contact wrench
            to the planned one, 1/s (default 20; 0: feed-forward and PD only, the robot
            settles into its own force distribution).
        armature: joint armature, kg m^2 (default 0.05, keeps the light wrists stable).
        impratio: MuJoCo's ratio of frictional to normal constraint impedance (default 10:
            stiff friction, as Coulomb's law assumes).
        noslip_iterations: MuJoCo's no-slip post-solver iterations (default 10; 0 lets
            static friction creep under load).
        error_draw: how a trial's error at a contact point is drawn, per component of the
            contact frame: "vertex" (default: +-level, a corner of the paper's error box,
            the worst case of each point) or "uniform" (in [-level, level]).
        error_period: the errors are redrawn every this many seconds (default 0.25;
            piecewise constant, so a trial meets several corners of the box).
        slip: a contact point that moves more than this along its surface has slipped, m
            (default 0.005).
        lift: a contact point that moves more than this away from its surface has lifted, m
            (default 0.005).
        fall: the CoM dropping more than this below its start has fallen, m (default 0.05).
        follow: after the first event a trial goes on for this many seconds to see whether
            it ends in a fall, then stops (default 0.5).
        settle: seconds at the start of a trial without errors, while the robot settles
            into MuJoCo's soft contacts (default 0.2; counted in ``seconds``).
        load_ramp: seconds over which a ball foot's planned force enters the feed-forward
            torque (from 0 to all of it) while the contacts load (default 0.05). A trial
            starts with its contacts touching and unloaded: HyQ's planned tangential forces
            applied at once slid its balls 6-7 mm in 40 ms at zero error, on 40 % of its
            rubble states (measured). Soles keep their whole feed-forward from the start
            (a ramp made the Talos' own force error 3 times as large); 0: no ramp.
        torque_limits: clamp every actuated joint's torque (feed-forward, PD and wrench
            loop together) to the URDF's effort limit (default False: unlimited motors).
            The PD then runs in MuJoCo actuators (``kp``, ``kd``, force range the limit)
            instead of joint springs, and the planned forces are a distribution within the
            limits where one exists (:func:`planner.torque_limits.stance_torques`).
    """

    seconds: float = 2.0
    timestep: float = 0.002
    kp: float = 3000.0
    kd: float = 60.0
    force_gain: float = 20.0
    armature: float = 0.05
    impratio: float = 10.0
    noslip_iterations: int = 10
    error_draw: str = "vertex"
    error_period: float = 0.25
    slip: float = 0.005
    lift: float = 0.005
    fall: float = 0.05
    follow: float = 0.5
    settle: float = 0.2
    load_ramp: float = 0.05
    torque_limits: bool = False

    def __post_init__(self) -> None:
        positive, non_negative = Number(lo=0, lo_open=True), Number(lo=0.0)
        rules = dict.fromkeys(("seconds", "timestep", "kp", "kd", "impratio", "error_period", "slip", "lift"), positive)
        rules |= dict.fromkeys(("fall",), positive)
        rules |= dict.fromkeys(("armature", "settle", "follow", "load_ramp"), non_negative)
        rules |= {"force_gain": non_negative, "noslip_iterations": Number(lo=0, integer=True)}
        check_fields(self, rules, TrialError, "TrialOptions")
        if self.error_draw not in ERROR_DRAWS:
            raise TrialError(f"TrialOptions.error_draw must be one of {ERROR_DRAWS}, got {self.error_draw!r}")
        if self.timestep > 0.01 or self.seconds < 10 * self.timestep:
            raise TrialError(
                f"TrialOptions: timestep {self.timestep} s must be <= 0.01 s and seconds {self.seconds} >= 10 steps"
            )
        if self.settle >= self.seconds:
            raise TrialError(f"TrialOptions.settle ({self.settle} s) must be shorter than seconds ({self.seconds} s)")

    @property
    def steps(self) -> int:
        return int(round(self.seconds / self.timestep))
