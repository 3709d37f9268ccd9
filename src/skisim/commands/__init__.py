"""CLI subcommands. Each module exposes ``register(subparsers) -> argparse.ArgumentParser`` and
``run(args) -> int``; shared options and output helpers are in :mod:`skisim.commands._common`."""
