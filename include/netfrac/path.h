/* path.h - the longest file path netfrac builds or accepts. */
#ifndef NETFRAC_PATH_H
#define NETFRAC_PATH_H

#define NF_PATH_MAX 4096

#endif
