/* text.c - small text helpers (text.h). */
#include "base/text.h"

#include <string.h>

void nf_text_trim(char *s) {
    size_t n = strlen(s), a = 0;
    while (n > 0 &&
           (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\n' || s[n - 1] == '\r'))
        s[--n] = '\0';
    while (s[a] == ' ' || s[a] == '\t')
        a++;
    memmove(s, s + a, n - a + 1);
}
