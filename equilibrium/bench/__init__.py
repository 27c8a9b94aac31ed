"""Benchmarks reproducing the paper's Tests 1 and 2 (section VI-A, VI-B), run by hand.

``python -m equilibrium.bench test1`` (Table I, Fig. 4) and ``python -m equilibrium.bench
test2`` (Fig. 5, Fig. 6 and the speed ratio against the authors' C++ library
``hpp-centroidal-dynamics`` when it is installed: ``pip install -e '.[bench]'``).
Nothing here is imported by the library.
"""
