"""``python -m walking_pattern``: see walking_pattern.cli."""
import sys

from .cli import main

sys.exit(main())
