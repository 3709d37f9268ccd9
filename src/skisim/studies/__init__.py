"""skisim.studies."""
