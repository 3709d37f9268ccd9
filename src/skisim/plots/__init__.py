"""skisim.plots."""
