"""``python -m roadvib …``: the command line, the same as the ``roadvib`` command."""

from __future__ import annotations

import sys

from roadvib.cli import main

if __name__ == "__main__":
    sys.exit(main())
