"""``python -m cdpr_fast`` runs the ``cdpr-fast`` command line."""

import sys

from .cli import main

sys.exit(main())
