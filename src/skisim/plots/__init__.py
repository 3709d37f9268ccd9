"""Matplotlib figures. Imported lazily (matplotlib is loaded inside the functions, backend Agg);
plot functions compute no physics, they draw results and specs."""


def figure_module():
    """pyplot with the non-interactive Agg backend selected."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def finish(fig, path, dpi: int = 150):
    """Return ``fig`` when ``path`` is None; otherwise save it to ``path``, close it and
    return the path."""
    if path is None:
        return fig
    from pathlib import Path

    from skisim.io.atomic import atomic_path

    path = Path(path)
    with atomic_path(path) as tmp:  # unique temporary name (same suffix: same format), replace
        fig.savefig(tmp, dpi=dpi)
    figure_module().close(fig)
    return path
