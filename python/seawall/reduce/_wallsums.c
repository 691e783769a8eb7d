/* Kernel sums at the wall probes for seawall.reduce.wall_pressure.WallPressure (loaded with
 * ctypes by seawall.reduce.fastsums; WallPressure's numpy code stays the fallback and the
 * reference): the same pairs, the same operations in the same order as that code, so the
 * same doubles.
 *
 * For each particle i in order (frame slot[i], position (x[i], y[i]), volume vol[i] = m/rho,
 * pv[i] = p V): ddx = x_wall - x, chord = sqrt(max(R^2 - ddx^2, 0)), the probes j with
 * probe_y[j] in (y - chord, y + chord) (numpy's searchsorted: side "right" at y - chord, "left"
 * at y + chord), in increasing j: ddy = probe_y[j] - y, r = sqrt(ddx^2 + ddy^2), w = W(r) the
 * Lucy kernel as seawall.model.kernels.lucy evaluates it (s = r / support,
 * t = max(1 - s, 0), w = t t t (3 s + 1) norm), and with row = slot nz + j
 *     ks[row] += vol w,   nn[row] += (r < R) (unless nn is NULL),   pvw[row] += pv w
 * (np.bincount adds its weights in this order). Compile with -ffp-contract=off, without
 * -ffast-math, on SSE2 doubles.
 *
 * sw_wall_select is the selection before it, in one pass over a batch of frames (the rows of
 * a row-major table, `sizes[f]` atoms of frame f after those of frame f - 1): the first atom
 * of any type whose density is not > 0 (NaN included); the fluid (type column == fluid_type;
 * itype < 0: every atom), counted per frame; the fluid atoms and the wall particles (type ==
 * wall_type, unless has_wall is 0) with |x - x_wall| < R, each kind copied in order with its
 * frame slot.
 */
#include <math.h>
#include <stdint.h>

/* numpy's float order: NaN after everything */
static inline int lt(double a, double b) { return a < b || (b != b && a == a); }

/* np.maximum(a, b) */
static inline double np_max(double a, double b) { return (a >= b || a != a) ? a : b; }

static int64_t search_left(const double *a, int64_t n, double v)
{   /* first i with !(a[i] < v) */
    int64_t lo = 0, hi = n;
    while (lo < hi) {
        int64_t mid = lo + (hi - lo) / 2;
        if (lt(a[mid], v)) lo = mid + 1; else hi = mid;
    }
    return lo;
}

static int64_t search_right(const double *a, int64_t n, double v)
{   /* first i with v < a[i] */
    int64_t lo = 0, hi = n;
    while (lo < hi) {
        int64_t mid = lo + (hi - lo) / 2;
        if (lt(v, a[mid])) hi = mid; else lo = mid + 1;
    }
    return lo;
}

void sw_wall_sums_lucy(int64_t n, const int64_t *slot, const double *x, const double *y,
                       const double *vol, const double *pv, int64_t nz, const double *probe_y,
                       double x_wall, double R, double support, double norm, double *ks,
                       int64_t *nn, double *pvw)
{
    const double RR = R * R;
    for (int64_t i = 0; i < n; i++) {
        const double ddx = x_wall - x[i];
        const double chord = sqrt(np_max(RR - ddx * ddx, 0.0));
        const int64_t lo = search_right(probe_y, nz, y[i] - chord);
        const int64_t hi = search_left(probe_y, nz, y[i] + chord);
        const int64_t base = slot[i] * nz;
        for (int64_t j = lo; j < hi; j++) {
            const double ddy = probe_y[j] - y[i];
            const double r = sqrt(ddx * ddx + ddy * ddy);
            double s = fabs(r) / support;
            const double t = np_max(1.0 - s, 0.0);
            double w = t * t;
            w *= t;
            s *= 3.0;
            s += 1.0;
            w *= s;
            w *= norm;
            ks[base + j] += vol[i] * w;
            if (nn) nn[base + j] += r < R;
            pvw[base + j] += pv[i] * w;
        }
    }
}

/* an atom near the wall, appended to a selection */
typedef struct { int64_t m, *slot; double *x, *y, *rho; } selection;

static inline void take(selection *s, int64_t f, const double *t, int64_t ix, int64_t iy,
                        int64_t irho, double x_wall, double R)
{
    if (!(fabs(t[ix] - x_wall) < R)) return;
    s->slot[s->m] = f;
    s->x[s->m] = t[ix];
    s->y[s->m] = t[iy];
    s->rho[s->m] = t[irho];
    s->m++;
}

/* Returns 0 with the selections' sizes in *m_fluid and *m_wall, or -(1 + i) for the first atom
 * i (a row of the table) whose density is not > 0, found before anything is selected (numpy
 * checks every atom first). */
int64_t sw_wall_select(int64_t nframes, const int64_t *sizes, const double *table,
                       int64_t ncols, int64_t itype, int64_t ix, int64_t iy, int64_t irho,
                       double fluid_type, int has_wall, double wall_type, double x_wall,
                       double R, int64_t *n_particles, int64_t *fslot, double *fx, double *fy,
                       double *frho, int64_t *m_fluid, int64_t *wslot, double *wx, double *wy,
                       double *wrho, int64_t *m_wall)
{
    int64_t total = 0;
    for (int64_t f = 0; f < nframes; f++) total += sizes[f];
    for (int64_t a = 0; a < total; a++)
        if (!(table[a * ncols + irho] > 0)) return -(1 + a);
    selection fluid = {0, fslot, fx, fy, frho}, wall = {0, wslot, wx, wy, wrho};
    int64_t row = 0;
    for (int64_t f = 0; f < nframes; f++) {
        int64_t count = 0;
        for (int64_t a = 0; a < sizes[f]; a++, row++) {
            const double *t = table + row * ncols;
            if (itype < 0 || t[itype] == fluid_type) {
                count++;
                take(&fluid, f, t, ix, iy, irho, x_wall, R);
            } else if (has_wall && t[itype] == wall_type) {  /* (has_wall needs itype) */
                take(&wall, f, t, ix, iy, irho, x_wall, R);
            }
        }
        n_particles[f] = count;
    }
    *m_fluid = fluid.m;
    *m_wall = wall.m;
    return 0;
}
