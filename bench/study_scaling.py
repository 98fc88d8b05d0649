"""Scaling of `tailsit study`: variants per second on 1 and 2 local cores (the CLI)
and on a Dask LocalCluster of 2 single-threaded workers (tailsit.study.run), on the
reconstruction study with N Latin-hypercube samples (four configurations, coarse grids),
each contender from an empty metamodel cache.
Usage: python bench/study_scaling.py [N]"""
import os
import re
import subprocess
import sys
import tempfile
import time

import tailsit


def main():
    N = int(sys.argv[1]) if len(sys.argv) > 1 else 24
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    text = open(os.path.join(root, "studies", "reconstruction.toml")).read()
    text = re.sub(r"^samples = \d+", f"samples = {N}", text, flags=re.M)
    exe = os.environ.get("TAILSIT_BIN", os.path.join(root, "target", "release", "tailsit"))
    with tempfile.TemporaryDirectory() as d:
        f = os.path.join(d, "s.toml")
        open(f, "w").write(text)
        walls = {}
        # every contender starts with an empty metamodel cache of its own, so each
        # trains the variants' resized propellers (about 0.4 s each) as a first run would
        def fresh_cache(name):
            os.environ["TAILSIT_CACHE_DIR"] = os.path.join(d, f"cache-{name}")

        for threads in (1, 2):
            fresh_cache(f"cli{threads}")
            out = os.path.join(d, f"r{threads}.csv")
            t0 = time.perf_counter()
            subprocess.run([exe, "study", f, "--out", out, "--threads", str(threads)], check=True, capture_output=True)
            dt = time.perf_counter() - t0
            walls[threads] = dt
            print(f"CLI, {threads} thread(s): {N} variants in {dt:.2f} s = {N / dt:.2f} variants/s")
        import distributed

        fresh_cache("dask")  # (the worker processes inherit it)

        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c:
            with distributed.Client(c) as client:
                client.run(lambda: __import__("tailsit"))
                t0 = time.perf_counter()
                df = tailsit.study.run(f, client=client)
                dt = time.perf_counter() - t0
        print(f"Dask LocalCluster, 2 workers: {N} variants in {dt:.2f} s = {N / dt:.2f} variants/s; "
              f"{len(df)} rows; against the CLI on 2 threads: {(dt / walls[2] - 1) * 100:+.1f} % (scheduling and transfer)")


if __name__ == "__main__":
    main()
