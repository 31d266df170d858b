"""``python -m rewardlab.cli``: the ``rewardlab`` command."""

from rewardlab.cli import main

if __name__ == "__main__":
    main()
