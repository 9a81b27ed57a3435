/* strand.c - placeholder, being written. */
