"""`python -m loomgraph` is the `loomgraph` command."""

import sys

from .cli import main

sys.exit(main())
