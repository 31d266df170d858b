"""Every speed figure of the README in one run: ``python benchmarks/bench_all.py [tiny]``.

The same measurement as ``rewardlab bench``: both sides run in this one process.
"""

import sys

from rewardlab.batch.bench import run_bench
from rewardlab.cli.bench import markdown_tables

if __name__ == "__main__":
    print(markdown_tables(run_bench(sys.argv[1] if len(sys.argv) > 1 else "full")))
