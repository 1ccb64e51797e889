"""Run the so3-interp command line: ``python -m so3_interp``."""

import sys

from .cli.main import main

if __name__ == '__main__':
    sys.exit(main())
