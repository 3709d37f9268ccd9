"""skisim.statics."""
