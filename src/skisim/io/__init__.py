"""skisim.io."""
