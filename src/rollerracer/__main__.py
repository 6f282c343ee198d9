"""``python -m rollerracer``: the same as the ``rollerracer`` command."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
