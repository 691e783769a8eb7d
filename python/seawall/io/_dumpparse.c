/* Fast parser of LAMMPS text-dump atom lines for seawall.io.dump (loaded with ctypes by
 * seawall.io.fastparse; the numpy.loadtxt path stays the fallback and the reference).
 *
 * sw_parse_frames parses the atom lines of n frames, frame f being the bytes
 * buf[starts[f], ends[f]) holding exactly counts[f] lines, each ending in '\n' and holding
 * exactly nfields fields separated by spaces or tabs (leading and trailing ones, and a '\r'
 * before the '\n', allowed). Field k goes to column colmap[k] of the row-major table `out`
 * (ncols columns, one row per line, frames in order) or, with colmap[k] < 0, is skipped.
 * A converted field must be a decimal number, [+-]digits[.digits][(e|E)[+-]digits] (digits
 * on at least one side of the point). Its value is the correctly rounded double: with at
 * most 19 significant digits and a power of ten within 1e+-22 it is one IEEE multiplication
 * or division of two exact doubles (Clinger's fast path; LAMMPS' %.9g fields always take
 * it), otherwise glibc's strtod_l in the C locale, which rounds correctly too. numpy's
 * loadtxt (Python's correctly rounded string-to-double) therefore gives the same bits.
 *
 * Returns 0 when every line parsed, else 1 + the index of the first line (counted over all
 * frames) that did not: too few or too many lines in a frame, another field count, a field
 * that is not such a number (nan, inf, hexadecimal, ...). The caller then parses the block
 * with loadtxt, which decides what such a line means. Compile without -ffast-math and with
 * -ffp-contract=off (no fused multiply-add), on SSE2 doubles (no x87 extended precision).
 */
#define _GNU_SOURCE
#include <locale.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static const double POW10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                 1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

static locale_t c_locale(void)
{
    static locale_t loc = (locale_t)0;
    if (loc == (locale_t)0) loc = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    return loc;
}

/* the number starting at p, ended by a space, tab, '\r' or '\n': 0 with *v and *end set,
 * or -1 if it is not a decimal number */
static inline int parse_number(const char *p, const char **end, double *v)
{
    const char *s = p;
    int neg = 0;
    if (*p == '+' || *p == '-') neg = (*p++ == '-');
    uint64_t mant = 0;
    int ndig = 0;      /* significant digits in mant */
    int dropped = 0;   /* significant digits beyond 19 before the point (scale up) */
    int frac = 0;      /* digits after the point taken into mant */
    int any = 0, exact = 1;
    while (*p == '0') { p++; any = 1; }
    for (; (unsigned)(*p - '0') < 10; p++) {
        any = 1;
        if (ndig < 19) { mant = mant * 10 + (uint64_t)(*p - '0'); ndig++; }
        else { dropped++; if (*p != '0') exact = 0; }
    }
    if (*p == '.') {
        p++;
        if (mant == 0)
            while (*p == '0') { p++; frac++; any = 1; }
        for (; (unsigned)(*p - '0') < 10; p++) {
            any = 1;
            if (ndig < 19) { mant = mant * 10 + (uint64_t)(*p - '0'); ndig++; frac++; }
            else if (*p != '0') exact = 0;
        }
    }
    if (!any) return -1;
    long ex = 0;
    if (*p == 'e' || *p == 'E') {
        p++;
        int eneg = 0;
        if (*p == '+' || *p == '-') eneg = (*p++ == '-');
        if ((unsigned)(*p - '0') >= 10) return -1;
        for (; (unsigned)(*p - '0') < 10; p++)
            if (ex < 100000) ex = ex * 10 + (*p - '0');
        if (eneg) ex = -ex;
    }
    if (*p != ' ' && *p != '\t' && *p != '\n' && *p != '\r') return -1;
    *end = p;
    if (mant == 0) { *v = neg ? -0.0 : 0.0; return 0; }
    long pw = ex + dropped - frac;
    if (exact && mant <= (UINT64_C(1) << 53) && pw >= -22 && pw <= 22) {
        double d = (double)mant;  /* exact: mant <= 2^53 */
        d = pw < 0 ? d / POW10[-pw] : d * POW10[pw];
        *v = neg ? -d : d;
        return 0;
    }
    /* the rest: glibc's correctly rounded conversion of the same text */
    char tmp[128];
    size_t n = (size_t)(p - s);
    if (n >= sizeof tmp) return -1;
    memcpy(tmp, s, n);
    tmp[n] = '\0';
    char *stop = NULL;
    *v = strtod_l(tmp, &stop, c_locale());
    return stop == tmp + n ? 0 : -1;
}

/* buf must be followed by a byte that is not a digit, sign, point, letter or whitespace
 * other than '\n' (a Python bytes object's terminating NUL): scanning stops there. */
int64_t sw_parse_frames(const char *buf, const int64_t *starts, const int64_t *ends,
                        const int64_t *counts, int64_t nframes, int nfields,
                        const int *colmap, int ncols, double *out)
{
    int64_t line = 0;
    for (int64_t f = 0; f < nframes; f++) {
        const char *p = buf + starts[f], *end = buf + ends[f];
        double *row = out + line * ncols;
        for (int64_t l = 0; l < counts[f]; l++, line++, row += ncols) {
            int k = 0;
            while (1) {
                while (*p == ' ' || *p == '\t') p++;
                if (*p == '\n' || (*p == '\r' && p[1] == '\n')) break;
                if (k >= nfields) return line + 1;
                int c = colmap[k++];
                if (c >= 0) {
                    if (parse_number(p, &p, row + c) != 0) return line + 1;
                } else {
                    const char *t = p;
                    while ((unsigned char)*p > ' ') p++;
                    if (p == t || (*p != ' ' && *p != '\t' && *p != '\n' && *p != '\r'))
                        return line + 1;
                }
            }
            if (k != nfields) return line + 1;
            p += *p == '\r' ? 2 : 1;
            if (p > end) return line + 1;
        }
        if (p != end) return line + 1;  /* more lines than counts[f] */
    }
    return 0;
}
