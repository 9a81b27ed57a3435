/* puretest.c - placeholder, being written. */
