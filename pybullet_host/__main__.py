"""python -m pybullet_host: see pybullet_host/cli.py."""
import sys

from .cli import main

sys.exit(main())
