/* plot_device.c - figures rendered by PLplot 5.15 (plot_device.h): a fresh
 * stream per file, PNG (pngcairo) and SVG (svgcairo, or PLplot's own svg
 * driver when cairo's is missing), drawn into a temporary made by mkstemp and
 * renamed into place when it is non-empty. The look: white background, black
 * axes and text, a light grey grid, the Okabe-Ito palette (Okabe & Ito 2008,
 * "Color Universal Design") and its translucent copy for areas, viridis as
 * the continuous map.
 *
 * Failure. PLplot reports fatal errors through plexit(), which would end the
 * program; the exit handler installed here jumps back to the render instead,
 * which removes the temporary and returns NF_EIO. The drivers are checked
 * (plgDevs) before a stream is opened, so this is a last resort.
 * Not thread-safe: PLplot's state is global.
 */
#include "app/plot_device.h"

#include <errno.h>
#include <plplot/plplot.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "netfrac/status.h"

/* Okabe-Ito, reordered so that neighbours contrast and yellow comes last. */
static const unsigned char palette[NF_PLOT_COLORS][3] = {
    {0, 114, 178},   /* blue */
    {213, 94, 0},    /* vermillion */
    {0, 158, 115},   /* bluish green */
    {204, 121, 167}, /* reddish purple */
    {230, 159, 0},   /* orange */
    {86, 180, 233},  /* sky blue */
    {0, 0, 0},       /* black */
    {240, 228, 66},  /* yellow */
};
/* viridis at 9 points (matplotlib's _viridis_data, every 32nd entry). */
static const double viridis[9][3] = {
    {0.267004, 0.004874, 0.329415}, {0.282623, 0.140926, 0.457517},
    {0.253935, 0.265254, 0.529983}, {0.206756, 0.371758, 0.553117},
    {0.163625, 0.471133, 0.558148}, {0.127568, 0.566949, 0.550556},
    {0.134692, 0.658636, 0.517649}, {0.266941, 0.748751, 0.440573},
    {0.993248, 0.906157, 0.143936}};

/* ---- PLplot error trap --------------------------------------------------- */

static jmp_buf trap;
static int trap_armed;
static char trap_msg[256];

static int on_plexit(const char *msg) {
    snprintf(trap_msg, sizeof trap_msg, "%s", msg ? msg : "");
    if (trap_armed) {
        trap_armed = 0;
        longjmp(trap, 1);
    }
    return 1;
}

static void on_plabort(const char *msg) {
    snprintf(trap_msg, sizeof trap_msg, "%s", msg ? msg : ""); /* a warning: keep going */
}

/* Is the PLplot device `name` available? */
static int have_device(const char *name) {
    enum { MAX_DEVICES = 128 }; /* plgDevs fills caller arrays of this size */
    const char *menu[MAX_DEVICES], *devs[MAX_DEVICES];
    const char **pm = menu, **pd = devs;
    int n = MAX_DEVICES, found = 0;
    plgDevs(&pm, &pd, &n);
    for (int i = 0; i < n && i < MAX_DEVICES && !found; i++)
        if (devs[i] && !strcmp(devs[i], name)) found = 1;
    return found;
}

/* Temporary next to final: DIR/.BASE.XXXXXX (created empty). */
static int make_temp(const char *final, char *tmp, size_t size) {
    const char *slash = strrchr(final, '/');
    int dirlen = slash ? (int)(slash - final + 1) : 0;
    if (snprintf(tmp, size, "%.*s.%s.XXXXXX", dirlen, final, slash ? slash + 1 : final) >=
        (int)size)
        return nf_error(NF_EIO, "figure path '%s' too long", final);
    int fd = mkstemp(tmp);
    if (fd < 0) {
        int e = errno;
        tmp[0] = '\0';
        return nf_error(NF_EIO, "cannot create figure '%s': %s", final, strerror(e));
    }
    fchmod(fd, 0644);
    close(fd);
    return NF_OK;
}

/* Open a stream on device dev writing to file; page and colours set. */
static void stream_begin(const char *dev, const char *file) {
    PLINT strm;
    plmkstrm(&strm);
    plsdev(dev);
    plsfnam(file);
    plspage(PAGE_DPI, PAGE_DPI, PAGE_W, PAGE_H, 0, 0);
    plscmap0n(NCOL0);
    plscol0(C_BG, 255, 255, 255);
    plscol0(C_FG, 0, 0, 0);
    plscol0(C_GRID, 215, 215, 215);
    for (int i = 0; i < NF_PLOT_COLORS; i++) {
        plscol0(C_PAL + i, palette[i][0], palette[i][1], palette[i][2]);
        plscol0a(C_AREA + i, palette[i][0], palette[i][1], palette[i][2], 0.25);
    }
    PLFLT pos[9], r[9], g[9], b[9];
    for (int i = 0; i < 9; i++) {
        pos[i] = i / 8.0;
        r[i] = viridis[i][0], g[i] = viridis[i][1], b[i] = viridis[i][2];
    }
    plscmap1n(256);
    plscmap1l(1, 9, pos, r, g, b, NULL);
    plinit();
    plsfont(PL_FCI_SANS, PL_FCI_UPRIGHT, PL_FCI_MEDIUM);
    pladv(0);
    plschr(0.0, CHAR_SCALE);
    plssym(0.0, CHAR_SCALE);
}

/* Render with draw(ctx) to PATH.EXT through device dev, atomically. */
static int render(const char *path, const char *ext, const char *dev, nf__plot_draw draw,
                  const void *ctx) {
    char final[NF_PATH_MAX], tmp[NF_PATH_MAX];
    struct stat st;
    if (snprintf(final, sizeof final, "%s.%s", path, ext) >= (int)sizeof final)
        return nf_error(NF_EIO, "figure path '%s.%s' too long", path, ext);
    NF_TRY(make_temp(final, tmp, sizeof tmp));
    plsexit(on_plexit);
    plsabort(on_plabort);
    trap_msg[0] = '\0';
    if (setjmp(trap)) {
        unlink(tmp);
        return nf_error(NF_EIO, "cannot draw figure '%s': PLplot: %s", final, trap_msg);
    }
    trap_armed = 1;
    stream_begin(dev, tmp);
    draw(ctx);
    plend1();
    trap_armed = 0;
    if (stat(tmp, &st) != 0 || st.st_size == 0) {
        unlink(tmp);
        return nf_error(NF_EIO, "cannot draw figure '%s': PLplot wrote nothing (%s)",
                        final, trap_msg[0] ? trap_msg : "no message");
    }
    if (rename(tmp, final) != 0) {
        int e = errno;
        unlink(tmp);
        return nf_error(NF_EIO, "cannot rename '%s' to '%s': %s", tmp, final,
                        strerror(e));
    }
    return NF_OK;
}

/* PATH.png and PATH.svg; either both or (on failure) neither. */
int nf__plot_render(const char *path, nf__plot_draw draw, const void *ctx) {
    const char *svg = have_device("svgcairo") ? "svgcairo" : "svg";
    if (!have_device("pngcairo"))
        return nf_error(NF_EIO,
                        "cannot draw figure '%s.png': PLplot has no pngcairo driver "
                        "(install plplot-driver-cairo)",
                        path);
    if (!have_device(svg))
        return nf_error(NF_EIO, "cannot draw figure '%s.svg': PLplot has no SVG driver",
                        path);
    NF_TRY(render(path, "png", "pngcairo", draw, ctx));
    int rc = render(path, "svg", svg, draw, ctx);
    if (rc < 0) {
        char png[NF_PATH_MAX];
        snprintf(png, sizeof png, "%s.png", path);
        unlink(png);
    }
    return rc;
}
