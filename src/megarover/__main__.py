import sys

from megarover.cli import main

sys.exit(main())
