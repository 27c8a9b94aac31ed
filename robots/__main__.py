"""``python -m robots info``: the humanoid's mass, height, DoF, limbs and contact sizes."""

from __future__ import annotations

import numpy as np

from equilibrium.cli import Parser, run

PROG = "python -m robots"


def main(argv: list[str] | None = None) -> int:
    parser = Parser(prog=PROG)
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("info", help="describe the HRP-2-like humanoid")
    parser.parse_args(argv)
    from .humanoid import HAND_PATCH, LENGTH_SCALE, MASS_SCALE, SOLE_SIZE, load_humanoid

    h = load_humanoid()
    print(f"HRP-2-like humanoid: Talos (example-robot-data) scaled x{LENGTH_SCALE} in length, x{MASS_SCALE} in mass")
    print(
        f"mass {h.mass:.2f} kg, height {h.height:.3f} m, nq {h.model.nq}, nv {h.model.nv} (6 root + {h.model.nv - 6})"
    )
    print(f"sole contact rectangle {SOLE_SIZE[0]} x {SOLE_SIZE[1]} m, hand patch {HAND_PATCH} x {HAND_PATCH} m")
    cm = h.collision_model
    print(f"collision geometries {len(cm.geometryObjects)}, self pairs {len(cm.collisionPairs)}")
    com = h.com(h.q_ref)
    print(
        f"reference posture: half-sitting, base z {h.q_ref[2]:.4f} m, CoM ({com[0]:.3f}, {com[1]:.3f}, {com[2]:.3f}) m"
    )
    for limb in h.limbs.values():
        z = h.contact_points_world(limb.name, h.q_ref)[:, 2]
        lim = ", ".join(f"[{lo:.2f}, {hi:.2f}]" for lo, hi in zip(limb.lower, limb.upper, strict=True))
        print(
            f"  {limb.name:9s} {limb.kind:4s} frame {limb.frame:18s} {len(limb.joints)} joints, "
            f"contact z at ref {np.min(z):+.4f}..{np.max(z):+.4f} m"
        )
        print(f"            limits (rad): {lim}")
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main, None, PROG))
