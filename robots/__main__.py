"""``python -m robots list | info [NAME]``: the robots; a robot's mass, height, DoF, limbs and contacts."""

from __future__ import annotations

import numpy as np

from equilibrium.cli import Parser, run

PROG = "python -m robots"


def main(argv: list[str] | None = None) -> int:
    parser = Parser(prog=PROG)
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="the registered robots")
    info = sub.add_parser("info", help="describe a robot")
    info.add_argument("name", nargs="?", default=None, help="robot name (default: the HRP-2-like humanoid)")
    args = parser.parse_args(argv)
    from .registry import DEFAULT_ROBOT, describe, load_robot, robot_names

    if args.command == "list":
        for name in robot_names():
            print(f"{name:16s} {describe(name).summary}{'  (default)' if name == DEFAULT_ROBOT else ''}")
        return 0
    h = load_robot(args.name or DEFAULT_ROBOT)
    print(f"{h.name}: {h.description.summary}")
    print(
        f"mass {h.mass:.2f} kg, height {h.height:.3f} m, nq {h.model.nq}, nv {h.model.nv} (6 root + {h.model.nv - 6})"
    )
    patches = ", ".join(
        f"{d.name} ball r {d.ball_radius} m" if d.ball_radius else f"{d.name} {d.patch[0]} x {d.patch[1]} m"
        for d in h.description.limbs
    )
    print(f"contact patches: {patches}; root height {h.root_height} m")
    cm = h.collision_model
    print(f"collision geometries {len(cm.geometryObjects)}, self pairs {len(cm.collisionPairs)}")
    com = h.com(h.q_ref)
    print(f"reference posture: base z {h.q_ref[2]:.4f} m, CoM ({com[0]:.3f}, {com[1]:.3f}, {com[2]:.3f}) m")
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
