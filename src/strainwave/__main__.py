"""``python -m strainwave``: the command line."""

import sys

from strainwave.cli.main import main

sys.exit(main())
