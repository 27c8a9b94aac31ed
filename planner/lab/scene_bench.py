"""``python -m planner.lab.scene_bench``: how long mesh scenes take to read, extract and plan, by size.

A seeded random scene of N blocks over a 10 x 10 m floor (each block a box of 12
triangles, tilted up to 20 degrees, some touching), written as one STL; then, per size,
the median over ``--repeats`` runs of: reading the file (trimesh, vertices merged),
extracting the surfaces, and the whole ``import_scene``. Run by hand; the numbers depend
on the machine.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np


def random_scene(blocks: int, seed: int = 0, corridor: tuple[float, float] | None = None):
    """(vertices, faces) of ``blocks`` random boxes on a 10 x 10 m floor (and the floor);
    with ``corridor`` (y_lo, y_hi), no block's centre within 0.6 m of that band."""
    import trimesh
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(seed)
    parts = [trimesh.creation.box(extents=[10.0, 10.0, 0.1], transform=_at([5.0, 5.0, -0.05]))]
    placed = 0
    while placed < blocks:
        size = rng.uniform([0.2, 0.2, 0.05], [0.6, 0.6, 0.4])
        R = Rotation.from_euler("xyz", [*rng.uniform(-20, 20, size=2), rng.uniform(-180, 180)], degrees=True)
        xy = rng.uniform(0.3, 9.7, size=2)
        if corridor is not None and corridor[0] - 0.6 < xy[1] < corridor[1] + 0.6:
            continue
        placed += 1
        T = _at([*xy, size[2] / 2])
        T[:3, :3] = R.as_matrix()
        parts.append(trimesh.creation.box(extents=size, transform=T))
    mesh = trimesh.util.concatenate(parts)
    return np.asarray(mesh.vertices), np.asarray(mesh.faces)


def _at(p) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = p
    return T


def _median_seconds(run, repeats: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = run()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


def main(argv: list[str] | None = None) -> int:
    import trimesh

    from scenarios import meshes
    from scenarios.extract import Extraction, extract
    from scenarios.importer import import_scene

    parser = argparse.ArgumentParser(prog="python -m planner.lab.scene_bench", description=__doc__.splitlines()[0])
    parser.add_argument("--blocks", default="10,100,580", help="scene sizes, blocks (12 triangles each)")
    parser.add_argument("--repeats", type=int, default=5, help="runs per size (the median is printed)")
    parser.add_argument("--seed", type=int, default=0, help="the scenes' seed")
    parser.add_argument(
        "--plan", action="store_true", help="also plan a 3 m walk down a clear corridor of each scene (planner seed 0)"
    )
    args = parser.parse_args(argv)
    print(f"{'blocks':>7s} {'triangles':>9s} {'surfaces':>8s} {'read s':>8s} {'extract s':>9s} {'import s':>9s}")
    with tempfile.TemporaryDirectory() as tmp:
        for n in (int(x) for x in args.blocks.split(",")):
            V, F = random_scene(n, args.seed)
            path = Path(tmp) / f"scene_{n}.stl"
            T = V[F]
            flat = trimesh.Trimesh(T.reshape(-1, 3), np.arange(3 * len(T)).reshape(-1, 3), process=False)
            path.write_bytes(flat.export(file_type="stl"))
            read, (Vm, Fm) = _median_seconds(lambda p=path: meshes.load(p), args.repeats)
            ext, pieces = _median_seconds(lambda V=Vm, F=Fm: extract(V[F], F, Extraction()), args.repeats)
            whole, _ = _median_seconds(lambda p=path: import_scene(p, start="5,5", goal="5,5"), args.repeats)
            print(f"{n:7d} {len(Fm):9d} {len(pieces):8d} {read:8.3f} {ext:9.3f} {whole:9.3f}")
        if args.plan:
            _plan_table(args, Path(tmp))
    return 0


def _plan_table(args, tmp: Path) -> None:
    """Plan time on the same walk with more and more surfaces beside it (none in its way)."""
    import trimesh

    from robots import load_humanoid
    from scenarios.importer import import_scene

    from .. import plan

    robot = load_humanoid()
    print(f"\n{'blocks':>7s} {'surfaces':>8s} {'status':>8s} {'plan s':>7s} {'candidates s':>12s} {'collision s':>11s}")
    for n in (int(x) for x in args.blocks.split(",")):
        V, F = random_scene(n, args.seed, corridor=(4.5, 5.5))
        path = tmp / f"corridor_{n}.stl"
        trimesh.Trimesh(V, F, process=False).export(path)
        scene = import_scene(path, start="2,5", goal="5,5", root_height=0.9265)
        t0 = time.perf_counter()
        result = plan(scene, robot, e_max=0.0, seed=0)
        seconds = time.perf_counter() - t0
        timers = result.stats["timers"]
        print(
            f"{n:7d} {len(scene.surfaces):8d} {result.status:>8s} {seconds:7.2f} "
            f"{timers.get('candidates', 0.0):12.2f} {timers.get('collision', 0.0):11.2f}"
        )


if __name__ == "__main__":
    raise SystemExit(main())
