"""rewardlab inside Jupyter: live widgets (the ``notebook`` extra)."""
