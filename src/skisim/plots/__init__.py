"""Matplotlib figures. Imported lazily (matplotlib is loaded inside the functions, backend Agg);
plot functions compute no physics, they draw results and specs."""


def figure_module():
    """pyplot with the non-interactive Agg backend selected."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def empty_panel(ax, text: str, *, shared_x: bool = False) -> None:
    """Say on a panel that has nothing to draw why (``text``), without a scale that would
    measure nothing (the x scale kept where ``shared_x``: it is the other panels' too)."""
    ax.text(0.5, 0.5, text, ha="center", va="center", color="0.4", transform=ax.transAxes)
    ax.set_yticks([])
    if not shared_x:
        ax.set_xticks([])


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


def case_title(attrs, fields, extra=()) -> str:
    """One line naming a case for a figure title: the ski's name, then each present field.

    Parameters
    ----------
    attrs : mapping
        A result Dataset's attrs (``ski_name`` and the fields' keys).
    fields : iterable of (str, str, float)
        (attrs key, format template with one ``{}`` for the number, factor applied first);
        absent keys are skipped.
    extra : iterable of str
        Further parts appended as they are.
    """
    parts = [str(attrs.get("ski_name", "ski"))]
    for key, template, factor in fields:
        if attrs.get(key) is not None:
            parts.append(template.format(float(attrs[key]) * factor))
    parts.extend(extra)
    return ", ".join(parts)
