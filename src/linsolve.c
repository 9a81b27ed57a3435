/* linsolve.c - placeholder, being written. */
