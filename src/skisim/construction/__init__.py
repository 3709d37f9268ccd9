"""skisim.construction."""
