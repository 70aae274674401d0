"""Scene loading cost, as ratios measured in one process: load_scene over every fixture vs
parsing the same files with tomllib alone, and vs rendering them with impl.render.

Run: python tests/benchmarks/bench_scene.py   (figures go to tests/benchmarks/results/scene.md)
"""
import time
import tomllib

from impl.render import render
from impl.scene import list_fixtures, load_scene


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main():
    paths = list_fixtures()
    scenes = [load_scene(p) for p in paths]          # warm numba caches and imports
    [render(s) for s in scenes]
    parse = best_of(lambda: [tomllib.loads(p.read_text()) for p in paths])
    load = best_of(lambda: [load_scene(p) for p in paths])
    draw = best_of(lambda: [render(s) for s in scenes], repeat=2)
    triangles = sum(len(o.indices) for s in scenes for o in s.objects)
    print(f"{len(paths)} fixtures, {sum(len(s.objects) for s in scenes)} objects, {triangles} triangles")
    print(f"load_scene, all fixtures: {load:.3f} s = {load / parse:.0f} x tomllib parsing alone "
          f"({parse * 1e3:.1f} ms), {load / draw:.2f} x impl.render of the same scenes ({draw:.3f} s)")


if __name__ == "__main__":
    main()
