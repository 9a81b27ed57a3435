/* version.h - the program version. */
#ifndef NETFRAC_VERSION_H
#define NETFRAC_VERSION_H
#define NF_VERSION "0.1.0"
#endif
