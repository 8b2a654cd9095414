"""``python -m baretether.cli``."""

from baretether.cli import main

main()
