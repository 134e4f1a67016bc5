import sys

from sdx.cli import main

sys.exit(main())
