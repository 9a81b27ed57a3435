/* config_echo.c - the case written back: the INI echo (every key with its
 * value), the JSON echo of results.json, the `netfrac keys` table, and the
 * hash of what can change a result (config.h).
 */
#define _GNU_SOURCE /* open_memstream, realpath */
#include "app/config_keys.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "netfrac/status.h"
#include "netfrac/version.h"

/* ---- echo ---------------------------------------------------------------------- */

/* A path key as echoed: the canonical absolute path of the file (realpath),
 * so the echo reads back to the same file from any directory (a path given
 * by --set is relative to the working directory, one read from a file
 * relative to that file's directory); if the file cannot be resolved (gone),
 * the path made absolute against the working directory; if even that does not
 * fit the key or would not read back (a ';' or '#' in a folder's name), the
 * path as stored. */
static void echo_path(const key_def *k, const char *stored, char *buf, size_t n) {
    char real[PATH_MAX], cwd[PATH_MAX];
    int w = -1;
    if (stored[0] && realpath(stored, real))
        w = snprintf(buf, n, "%s", real);
    else if (stored[0] && stored[0] != '/' && getcwd(cwd, sizeof cwd))
        w = snprintf(buf, n, "%s/%s", cwd, stored);
    if (w < 0 || (size_t)w >= n || (size_t)w >= k->size || !nf__case_path_text_ok(buf))
        snprintf(buf, n, "%s", stored); /* stored passed nf__case_path_text_ok */
}

static int write_ini(const nf_case *c, FILE *fp, int canonical_paths) {
    char v[NF_PATH_MAX];
    const char *section = "";
    fprintf(fp, "; netfrac %s case: every key with its current value\n", NF_VERSION);
    for (int i = 0; i < nf__case_nkeys; i++) {
        const key_def *k = &nf__case_keys[i];
        if (strcmp(section, k->section)) {
            section = k->section;
            fprintf(fp, "%s[%s]\n", i ? "\n" : "", section);
        }
        nf__case_value_text(c, i, v, sizeof v);
        if (canonical_paths && (k->flags & KF_PATH))
            echo_path(k, (const char *)nf__case_cfield(c, k), v, sizeof v);
        int none =
            (k->type == KT_DOUBLE && isnan(*(const double *)nf__case_cfield(c, k))) ||
            ((k->flags & KF_PATH) && !v[0]);
        if (none && (k->flags & KF_AUTO))
            fprintf(fp, "; %s = (not given: chosen by the program)\n", k->key);
        else if (none)
            fprintf(fp, "; %s = (not given)\n", k->key);
        else if (!strcmp(k->section, "strand") && !nf__law_takes(c->strand.law, k->key))
            fprintf(fp, "; %s = %s   (not used by law = %s)\n", k->key, v,
                    nf_case_law_name(c->strand.law));
        else
            fprintf(fp, "%s = %s\n", k->key, v);
    }
    if (ferror(fp))
        return nf_error(NF_EIO, "writing the case as INI: %s", strerror(errno));
    return NF_OK;
}

int nf_case_write_ini(const nf_case *c, FILE *fp) {
    return write_ini(c, fp, 1);
}

int nf_case_write_ini_stored(const nf_case *c, FILE *fp) {
    return write_ini(c, fp, 0);
}

void nf_case_print_keys(FILE *fp) {
    char a[160], full[64];
    fprintf(fp, "%-25s %-7s %-11s %-7s %-27s %s\n", "key", "type", "default", "unit",
            "allowed", "meaning");
    for (int i = 0; i < nf__case_nkeys; i++) {
        const key_def *k = &nf__case_keys[i];
        static const char *const type_names[] = {"real",   "integer", "bool",
                                                 "choice", "text",    "indices"};
        nf__case_allowed_text(k, a, sizeof a);
        snprintf(full, sizeof full, "%s.%s", k->section, k->key);
        fprintf(fp, "%-25s %-7s %-11s %-7s %-27s %s\n", full,
                (k->flags & KF_PATH) ? "path" : type_names[k->type],
                k->def ? k->def : "-", k->unit, a, k->meaning);
    }
    fprintf(fp,
            "\nA default of '-' means not given. [strand] defaults that do not belong "
            "to the chosen\nform are dropped: K1/K2/Lx given -> no nonlinearity, "
            "Lx_over_Lf, L_f; L0 given ->\nno stretch_f; law = linear -> no "
            "nonlinearity, Lx_over_Lf; law = table -> only\ntable, the unit factors, "
            "and optionally f_f (default: last tabulated force) and\nL0 (default: "
            "first tabulated length).\n");
}

void *nf_case_to_json(const nf_case *c) {
    cJSON *root = cJSON_CreateObject();
    if (!root) return NULL;
    for (int i = 0; i < nf__case_nkeys; i++) {
        const key_def *k = &nf__case_keys[i];
        const void *v = nf__case_cfield(c, k);
        cJSON *sec = cJSON_GetObjectItemCaseSensitive(root, k->section);
        if (!sec && !(sec = cJSON_AddObjectToObject(root, k->section))) goto oom;
        cJSON *item = NULL;
        switch (k->type) {
        case KT_DOUBLE: {
            double x = *(const double *)v;
            item = isfinite(x) ? cJSON_AddNumberToObject(sec, k->key, x)
                               : cJSON_AddNullToObject(sec, k->key);
            break;
        }
        case KT_INT64:
            item = cJSON_AddNumberToObject(sec, k->key, (double)*(const int64_t *)v);
            break;
        case KT_BOOL:
            item = cJSON_AddBoolToObject(sec, k->key, *(const int64_t *)v != 0);
            break;
        case KT_ENUM: {
            char name[32];
            item = cJSON_AddStringToObject(sec, k->key,
                                           nf__case_value_text(c, i, name, sizeof name));
            break;
        }
        case KT_STRING: {
            char path[NF_PATH_MAX];
            if (k->flags & KF_PATH) echo_path(k, (const char *)v, path, sizeof path);
            item = ((k->flags & KF_PATH) && !((const char *)v)[0])
                       ? cJSON_AddNullToObject(sec, k->key)
                       : cJSON_AddStringToObject(
                             sec, k->key, (k->flags & KF_PATH) ? path : (const char *)v);
            break;
        }
        case KT_TRIPLE:
            item = cJSON_CreateIntArray((const int *)v, 3);
            if (item && !cJSON_AddItemToObject(sec, k->key, item)) {
                cJSON_Delete(item);
                item = NULL;
            }
            break;
        }
        if (!item) goto oom;
    }
    return root;
oom:
    cJSON_Delete(root);
    return NULL;
}

/* ---- the hash of what can change a result -------------------------------- */

/* Keys that cannot change a result: not part of nf_case_hash. */
static int id_excluded(const char *section, const char *key) {
    return (!strcmp(section, "case") && !strcmp(key, "name")) ||
           (!strcmp(section, "solver") &&
            (!strcmp(key, "threads") || !strcmp(key, "checkpoint_every"))) ||
           !strcmp(section, "output");
}

int nf_case_hash(const nf_case *c, uint64_t *out) {
    char *text = NULL;
    size_t size = 0;
    FILE *fp = open_memstream(&text, &size);
    if (!fp) return nf_error(NF_ENOMEM, "case hash: out of memory");
    int rc = nf_case_write_ini_stored(c, fp);
    if (fclose(fp) != 0 && rc >= 0) rc = nf_error(NF_ENOMEM, "case hash: out of memory");
    if (rc < 0) {
        free(text);
        return rc;
    }
    uint64_t h = 14695981039346656037ULL; /* FNV-1a 64 offset basis */
    char section[64] = "";
    for (char *line = text; line && *line;) {
        char *nl = strchr(line, '\n');
        if (nl) *nl = '\0';
        char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '[') {
            snprintf(section, sizeof section, "%.*s", (int)strcspn(p + 1, "]"), p + 1);
        } else if (*p && *p != ';' && *p != '#') {
            char key[64];
            snprintf(key, sizeof key, "%.*s", (int)strcspn(p, " ="), p);
            if (!id_excluded(section, key)) {
                const char *parts[3] = {section, ".", p};
                for (int j = 0; j < 3; j++)
                    for (const unsigned char *q = (const unsigned char *)parts[j]; *q;
                         q++)
                        h = (h ^ *q) * 1099511628211ULL; /* FNV prime */
                h = (h ^ '\n') * 1099511628211ULL;
            }
        }
        line = nl ? nl + 1 : NULL;
    }
    free(text);
    *out = h;
    return NF_OK;
}
