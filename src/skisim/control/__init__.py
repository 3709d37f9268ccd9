"""skisim.control."""
