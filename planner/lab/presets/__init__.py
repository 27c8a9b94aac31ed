"""Presets of a sweep: the paper's Test 3 (:mod:`.test3`) and the survey of every
built-in (:mod:`.survey`), each a fixed grid run by :func:`planner.lab.sweep.run_sweep`
with its own table."""
