"""Matplotlib figures. Imported lazily (matplotlib is loaded inside the functions, backend Agg);
plot functions compute no physics, they draw results and specs."""


def figure_module():
    """pyplot with the non-interactive Agg backend selected."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
