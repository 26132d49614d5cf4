"""``python -m thinwall``: the ``thinwall`` command."""

import sys

from thinwall.cli import main

sys.exit(main())
