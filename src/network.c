/* network.c - placeholder, being written. */
