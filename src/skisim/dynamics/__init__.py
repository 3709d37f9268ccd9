"""skisim.dynamics."""
