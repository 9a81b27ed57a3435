/* unitcell.c - placeholder, being written. */
