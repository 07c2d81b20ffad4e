"""``python -m nrnh_torchrl.export checkpoint=<path> ...`` (see :mod:`nrnh_torchrl.export.cli`)."""

import sys

from nrnh_torchrl.export.cli import main

sys.exit(main())
