"""`python -m xt28_cli`: the same as the `xt28` command."""

import sys

from xt28_cli.main import main

sys.exit(main())
