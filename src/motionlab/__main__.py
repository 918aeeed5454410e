"""``python -m motionlab`` runs the command line."""

import sys

from motionlab.cli import main

sys.exit(main())
