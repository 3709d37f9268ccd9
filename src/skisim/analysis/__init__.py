"""skisim.analysis."""
