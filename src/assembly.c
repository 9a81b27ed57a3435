/* assembly.c - placeholder, being written. */
