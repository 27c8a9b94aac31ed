"""The applications wing, built on the planner's core and its review: experiments, never
stages of a plan.

- :mod:`planner.lab.stats`: the intervals and quantiles of the lab's figures;
- :mod:`planner.lab.trial`: simulated trials of a plan's states in MuJoCo under
  contact-force errors;
- :mod:`planner.lab.sweep`: grids of plans (scenarios x seeds x e_max x friction x
  method), resumable, on local processes or Dask, with their table and figures;
- :mod:`planner.lab.presets`: the paper's Test 3 (``test3``) and the survey of every
  built-in (``survey``), as presets of a sweep.

Within the wing the arrows run one way: stats < trial < sweep < presets. The core
(``planner``) and the review (``planner.view``) never import the lab
(``tests/test_layers.py``).
"""
