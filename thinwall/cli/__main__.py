import sys

from thinwall.cli import main

sys.exit(main())
