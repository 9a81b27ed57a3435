/* lattice.c - placeholder, being written. */
