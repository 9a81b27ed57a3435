/* newton.c - placeholder, being written. */
