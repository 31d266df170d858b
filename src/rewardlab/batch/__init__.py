"""Many runs at once, above :func:`rewardlab.train`: many seeds, sweeps, the benchmark.

- :mod:`~rewardlab.batch.parallel`: the same run for N seeds over the machine's cores.
- :mod:`~rewardlab.batch.sweep`: algorithms × hyper-parameters × seeds (processes or Ray).
- :mod:`~rewardlab.batch.bench`: side-by-side speed figures (``rewardlab bench``).
"""
