"""`python -m skisim` runs the command line."""

from skisim.cli import main

raise SystemExit(main())
