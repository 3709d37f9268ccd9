"""skisim.snow."""
