"""The ranking stage on its own: candidate scores and limb order as pure functions (no IK)."""

import numpy as np
import pytest

import scenarios as sc
from planner.ranking import Move, RankingWeights, candidate_order, candidate_scores, move_order

W = RankingWeights()
FLAT = sc.Surface("ground", "ground", (0.0, 0.0, -0.05), (4.0, 4.0, 0.1), (0, 0, 0), 0.6, (0.5, 0.5, 0.5))
KINDS = {"left_leg": "foot", "right_leg": "foot", "left_arm": "hand", "right_arm": "hand"}
LIMBS = tuple(KINDS)


def scores(positions, *, foot=True, lateral=0.0, old=None, feet=(), yaw=0.0):
    positions = np.asarray(positions, float)
    return candidate_scores(
        positions,
        np.zeros(len(positions)),
        [FLAT] * len(positions),
        np.zeros(3),
        yaw,
        foot=foot,
        lateral=lateral,
        old_position=old,
        feet=[np.asarray(f, float) for f in feet],
        max_foot_distance=0.45,
        weights=W,
    )


def test_order_breaks_ties_by_index_and_drops_excluded():
    assert candidate_order(np.array([1.0, 2.0, 2.0, -np.inf, 1.0])) == [1, 2, 0, 4]
    assert candidate_order(np.array([-np.inf])) == []


def test_the_preferred_spot_is_ahead_at_the_nominal_lateral_offset():
    s = scores([[W.ahead, 0.1, 0.0], [0.3, 0.1, 0.0], [W.ahead, -0.2, 0.0], [-0.2, 0.1, 0.0]], lateral=0.1)
    assert candidate_order(s)[0] == 0
    assert s[0] == pytest.approx(0.0)
    assert s[1] == pytest.approx(-W.ahead_weight * (0.3 - W.ahead))


def test_ahead_follows_the_heading():
    """Turned by 90 degrees, "ahead" is +y."""
    s = scores([[0.0, W.ahead, 0.0], [W.ahead, 0.0, 0.0]], yaw=np.pi / 2)
    assert candidate_order(s)[0] == 0


def test_a_step_backwards_is_penalised_and_a_far_foot_excluded():
    s = scores([[0.1, 0.0, 0.0], [0.2, 0.0, 0.0]], old=np.array([0.1, 0.0, 0.0]))
    assert s[0] == pytest.approx(-W.backward_penalty)  # no step forward: penalised
    assert s[1] == pytest.approx(-W.ahead_weight * 0.1)  # 10 cm forward: not
    s = scores([[0.2, 0.0, 0.0], [1.0, 0.0, 0.0]], feet=[[0.0, 0.0, 0.0]])
    assert np.isfinite(s[0]) and s[1] == -np.inf


def test_narrow_treads_prefer_their_middle():
    tread = sc.Surface("step", "step", (0.15, 0.0, 0.05), (0.30, 1.0, 0.1), (0, 0, 0), 0.5, (0.5, 0.5, 0.5))
    pos = np.array([[0.15, 0.0, 0.1], [0.07, 0.0, 0.1]])
    s = candidate_scores(
        pos, np.zeros(2), [tread, tread], np.zeros(3), 0.0,
        foot=True, lateral=0.0, old_position=None, feet=[], max_foot_distance=0.45, weights=W,
    )  # fmt: skip
    # without the tread term the second (3 cm from the preferred 0.10 ahead, 8 cm from
    # the tread's middle) would win against the first (5 cm from it, on the middle)
    assert -W.ahead_weight * 0.03 > -W.ahead_weight * 0.05
    assert s[0] > s[1]


def held(**positions):
    return {k: np.asarray(v, float) for k, v in positions.items()}


def test_feet_behind_move_first_most_behind_first():
    h = held(left_leg=[-0.3, 0.1, 0], right_leg=[-0.1, -0.1, 0])
    order = move_order(LIMBS, KINDS, h, np.zeros(3), 0.0, last=None, hand_policy="never", weights=W)
    assert order == [Move("right_leg", "step"), Move("left_leg", "step")][::-1]


def test_the_limb_that_moved_last_goes_after_the_other_held_ones():
    h = held(left_leg=[-0.3, 0.1, 0], right_leg=[-0.1, -0.1, 0])
    order = move_order(LIMBS, KINDS, h, np.zeros(3), 0.0, last="left_leg", hand_policy="never", weights=W)
    assert [m.limb for m in order] == ["right_leg", "left_leg"]


@pytest.mark.parametrize(
    "policy, expected",
    [
        ("never", ["step left_leg", "step right_leg"]),
        ("needed", ["step left_leg", "step right_leg", "grasp left_arm", "grasp right_arm"]),
        ("reachable", ["grasp left_arm", "grasp right_arm", "step left_leg", "step right_leg"]),
    ],
)
def test_hand_policies(policy, expected):
    h = held(left_leg=[-0.3, 0.1, 0], right_leg=[-0.1, -0.1, 0])
    order = move_order(LIMBS, KINDS, h, np.zeros(3), 0.0, last=None, hand_policy=policy, weights=W)
    assert [f"{m.kind} {m.limb}" for m in order] == expected


def test_a_hand_left_behind_is_regrasped_else_released_first():
    h = held(left_leg=[-0.3, 0.1, 0], right_leg=[0.1, -0.1, 0], right_arm=[-0.2, -0.3, 0.8])
    order = move_order(LIMBS, KINDS, h, np.zeros(3), 0.0, last=None, hand_policy="needed", weights=W)
    names = [f"{m.kind} {m.limb}" for m in order]
    assert names[:3] == ["step right_arm", "release right_arm", "step left_leg"]
    assert "grasp left_arm" in names and "grasp right_arm" not in names


ROOT = np.array([0.0, 0.0, 0.9])  # a key pose: the root 0.9 m above the floor


def test_a_hand_ahead_is_kept_and_released_only_as_the_last_resort():
    h = held(left_leg=[-0.3, 0.1, 0], right_leg=[0.1, -0.1, 0], right_arm=[0.3, -0.3, 0.8])
    order = move_order(LIMBS, KINDS, h, ROOT, 0.0, last=None, hand_policy="needed", weights=W)
    names = [f"{m.kind} {m.limb}" for m in order]
    assert names[0] == "step left_leg" and names[-1] == "release right_arm"
    never = move_order(LIMBS, KINDS, h, ROOT, 0.0, last=None, hand_policy="never", weights=W)
    assert [f"{m.kind} {m.limb}" for m in never] == ["step left_leg", "step right_leg", "release right_arm"]
    # the same hand beyond the arm's reach of the key pose is moved first
    far = move_order(LIMBS, KINDS, h, ROOT + [0.0, 0.6, 0.0], 0.0, last=None, hand_policy="needed", weights=W)
    assert [f"{m.kind} {m.limb}" for m in far][:2] == ["step right_arm", "release right_arm"]


def test_in_a_turn_the_foot_on_its_side_moves_first():
    h = held(left_leg=[0.0, 0.085, 0], right_leg=[0.0, -0.085, 0])
    for turn, first in ((0.3, "left_leg"), (-0.3, "right_leg")):
        order = move_order(LIMBS, KINDS, h, np.zeros(3), 0.0, last=None, hand_policy="never", weights=W, feet_yaw=turn)
        assert order[0].limb == first


def test_a_foot_never_lands_on_another():
    s = scores([[0.05, 0.0, 0.0], [0.1, 0.2, 0.0]], feet=[[0.0, 0.05, 0.0]])
    assert s[0] == -np.inf and np.isfinite(s[1])


def test_an_unknown_policy_is_refused():
    with pytest.raises(ValueError, match="hand_policy"):
        move_order(LIMBS, KINDS, {}, np.zeros(3), 0.0, last=None, hand_policy="sometimes", weights=W)
