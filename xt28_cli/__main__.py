import sys

from xt28_cli.main import main

sys.exit(main())
