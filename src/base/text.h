/* text.h - small text helpers shared by the readers of case and sweep files
 * and of the files a study reads back (private to src/ and its tests). */
#ifndef NETFRAC_BASE_TEXT_H
#define NETFRAC_BASE_TEXT_H

#include <stddef.h>

/* Strip blanks (space, tab) from both ends of s and line ends (\r, \n) from
 * its end, in place. */
void nf_text_trim(char *s);

/* The whole file at path, NUL-terminated (its size in *size, if size is not
 * NULL; free it), or NULL with errno set. A symbolic link is not followed
 * (ELOOP). */
char *nf_text_read_file(const char *path, size_t *size);

#endif
