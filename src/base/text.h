/* text.h - small text helpers shared by the readers of case and sweep files
 * (private to src/ and its tests). */
#ifndef NETFRAC_BASE_TEXT_H
#define NETFRAC_BASE_TEXT_H

/* Strip blanks (space, tab) from both ends of s and line ends (\r, \n) from
 * its end, in place. */
void nf_text_trim(char *s);

#endif
