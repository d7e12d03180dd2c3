"""``python -m mocaptk``."""

import sys

from .cli import main

sys.exit(main())
