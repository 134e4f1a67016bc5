import sys

from sdx.cli import main

# The guard keeps spawned worker processes (which import __main__) from re-running the CLI.
if __name__ == "__main__":
    sys.exit(main())
