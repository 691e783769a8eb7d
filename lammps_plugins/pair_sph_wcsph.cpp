/* ----------------------------------------------------------------------
   pair sph/wcsph

   Weakly compressible SPH with the physics of LAMMPS' pair sph/taitwater
   (continuity, momentum with Monaghan's artificial viscosity, Tait EOS
   with gamma = 7 and B = c0^2 rho0 / 7, velocities read from vest), with
   a choice of kernel

     lucy      W = 5/(pi H^2) (1 + 3q)(1 - q)^3, q = r/H (2D; H = support),
               exactly sph/taitwater's
     cubic     the cubic spline of Monaghan & Lattanzio (1985), q = r/h,
               h = H/2, as pair sph/taitwater/cubic
     wendland  Wendland C2: W = a_d (1 - q/2)^4 (2q + 1), q = r/h, a_2 =
               7/(4 pi h^2), a_3 = 21/(16 pi h^3) (DualSPHysics' default)

   and an optional density diffusion term in the continuity equation,

     drho_i/dt += 2 delta h cbar sum_j V_j [(rho_i - rho_j) - rho^H_ij]
                  (r_ij . grad_i W_ij) / (r_ij^2 + eta^2),   eta = 0.1 h,

   with rho^H_ij = 0 (Molteni & Colagrossi 2009) or the hydrostatic density
   difference of Fourtakas et al. (2019), taken as the part odd in r_ij of
   rho0 [(1 + s)^(1/7) - 1], s = rho0 g . r_ij / B, so that the pair term
   is exactly antisymmetric: sum_i V_i drho_i^diff = 0 to round-off, and
   the result does not depend on which atom of a pair a list names first.

   One fused pass over the half list does force, drho, desph and the
   diffusion term. p/rho^2 (and 1/rho) are computed once per step for owned
   and ghost atoms (ghost rho is forward-communicated by atom_style sph),
   kernel and gradient are polynomials in r, the per type-pair constants
   sit in one contiguous struct per type pair (set in init_one), the
   viscosity takes one division. A blocked variant whose pair arithmetic
   the compiler vectorised (compacted neighbours, then a branch-free loop,
   then the scatter) executed more instructions (228 M against 186 M here,
   stock sph/taitwater 235 M, 47 steps of 3575 atoms) and ran 1.2-1.45x
   slower than this loop on the 2-core test machine (this one: 1.5x less
   CPU than stock): with SSE2 the gathers
   of x, vest, rho and p/rho^2 cost more than the arithmetic they save.
------------------------------------------------------------------------- */

#include "pair_sph_wcsph.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

static constexpr double PI = 3.14159265358979323846;

// odd Taylor coefficients of (1 + s)^(1/7): binom(1/7, k) for k = 1, 3, 5, 7
static constexpr double A7 = 1.0 / 7.0;
static constexpr double H1 = A7;
static constexpr double H3 = A7 * (A7 - 1.0) * (A7 - 2.0) / 6.0;
static constexpr double H5 = H3 * (A7 - 3.0) * (A7 - 4.0) / 20.0;
static constexpr double H7 = H5 * (A7 - 5.0) * (A7 - 6.0) / 42.0;
// the series is used for |s| <= SMAX (truncation below 1e-9 of the term)
static constexpr double SMAX = 0.1;

static constexpr int NBLOCK = 128;    // neighbours per block of eval_block()


/* ---------------------------------------------------------------------- */

PairSPHWCSPH::PairSPHWCSPH(LAMMPS *lmp, const char *name) :
    Pair(lmp), stylename(name), rho0(nullptr), soundspeed(nullptr), B(nullptr), cut(nullptr), viscosity(nullptr),
    ddt(nullptr), wcoef(nullptr), hdiff(nullptr), eta2(nullptr), csum(nullptr), rhoH0(nullptr),
    sH(nullptr), tpair(nullptr), prho(nullptr), nmax_prho(0), pack(nullptr), nmax_pack(0),
    typemix(GENERAL), typemix_known(0), tpfirst(-1), want_viscmax(0), viscmax(0.0)
{
  if ((atom->esph_flag != 1) || (atom->rho_flag != 1) || (atom->vest_flag != 1))
    error->all(FLERR,
               "Pair sph/wcsph needs the atom attributes rho, esph and vest (atom_style sph)");
  restartinfo = 0;
  single_enable = 0;
  kernel_kind = LUCY;
  diffusion = DIFF_NONE;
  delta = 0.1;
  gvec[0] = gvec[1] = gvec[2] = 0.0;
  gravity_set = 0;
}

PairSPHWCSPH::~PairSPHWCSPH()
{
  memory->destroy(prho);
  memory->sfree(pack);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(cut);
    memory->destroy(viscosity);
    memory->destroy(ddt);
    memory->destroy(wcoef);
    memory->destroy(hdiff);
    memory->destroy(eta2);
    memory->destroy(csum);
    memory->destroy(rhoH0);
    memory->destroy(sH);
    memory->destroy(rho0);
    memory->destroy(soundspeed);
    memory->destroy(B);
    memory->sfree(tpair);
  }
}

/* ----------------------------------------------------------------------
   kernel and dW/dr / r, support H = 2h (for tests and documentation; the
   pair loop has the same polynomials inlined)
------------------------------------------------------------------------- */

double PairSPHWCSPH::kernel(int kind, double r, double support, int dim)
{
  if (r >= support) return 0.0;
  if (kind == LUCY) {
    const double q = r / support;
    const double s = (dim == 3) ? 105.0 / (16.0 * PI * support * support * support)
                                : 5.0 / (PI * support * support);
    return s * (1.0 + 3.0 * q) * (1.0 - q) * (1.0 - q) * (1.0 - q);
  }
  const double h = 0.5 * support;
  const double q = r / h;
  if (kind == CUBIC) {
    const double s = (dim == 3) ? 1.0 / (PI * h * h * h) : 10.0 / (7.0 * PI * h * h);
    if (q < 1.0) return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    return s * 0.25 * (2.0 - q) * (2.0 - q) * (2.0 - q);
  }
  const double a = (dim == 3) ? 21.0 / (16.0 * PI * h * h * h) : 7.0 / (4.0 * PI * h * h);
  const double w = 1.0 - 0.5 * q;
  return a * w * w * w * w * (2.0 * q + 1.0);
}

double PairSPHWCSPH::kernel_gradient_over_r(int kind, double r, double support, int dim)
{
  if (r >= support) return 0.0;
  if (kind == LUCY) {
    const double d = support - r;
    const double s2 = support * support;
    if (dim == 3) return -25.066903536973515383 * d * d / (s2 * s2 * s2 * support);
    return -19.098593171027440292 * d * d / (s2 * s2 * s2);
  }
  const double h = 0.5 * support;
  const double q = r / h;
  if (kind == CUBIC) {
    const double s = (dim == 3) ? 1.0 / (PI * h * h * h) : 10.0 / (7.0 * PI * h * h);
    if (q < 1.0) return s * (-3.0 + 2.25 * q) / (h * h);
    return s * (-0.75 * (2.0 - q) * (2.0 - q) / q) / (h * h);
  }
  const double a = (dim == 3) ? 21.0 / (16.0 * PI * h * h * h) : 7.0 / (4.0 * PI * h * h);
  const double w = 1.0 - 0.5 * q;
  return -5.0 * a * w * w * w / (h * h);
}

/* ---------------------------------------------------------------------- */

void PairSPHWCSPH::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (!typemix_known) classify_type_pairs();

  viscmax = 0.0;
  const int nall = atom->nlocal + atom->nghost;
  const double *rho = atom->rho;
  const int *type = atom->type;

  if (!evflag && typemix != GENERAL) {
    // the blocked loop: one record per owned and ghost atom (ghost rho and vest are current:
    // atom_style sph forward-communicates them, and fix sph/wall/pressure re-sends what it
    // sets), then force, drho, desph and the diffusion term in one pass over the half list
    const int dim = domain->dimension;
    const int rec = 2 * dim + 4;
    if (atom->nmax > nmax_pack) {
      nmax_pack = atom->nmax;
      memory->sfree(pack);
      pack = static_cast<double *>(
          memory->smalloc(sizeof(double) * rec * (bigint) nmax_pack, "pair:pack"));
    }
    const double *const xx = atom->x[0];
    const double *const vv = atom->vest[0];
    const double *const mass = atom->mass;
    for (int i = 0; i < nall; i++) {
      const int t = type[i];
      const double tmp = rho[i] / rho0[t];
      const double fi = tmp * tmp * tmp;
      double *const p = pack + (bigint) rec * i;
      for (int d = 0; d < dim; d++) {
        p[d] = xx[3 * i + d];
        p[dim + d] = vv[3 * i + d];
      }
      p[2 * dim] = rho[i];
      p[2 * dim + 1] = B[t] * (fi * fi * tmp - 1.0) / (rho[i] * rho[i]);
      p[2 * dim + 2] = 1.0 / rho[i];
      p[2 * dim + 3] = mass[t];
    }

#define SEAWALL_BLOCK(DIM, K)                                                   \
  do {                                                                          \
    if (typemix == UNIFORM) {                                                   \
      if (diffusion == DIFF_NONE)                                               \
        eval_block<DIM, K, DIFF_NONE, UNIFORM>();                               \
      else if (diffusion == DIFF_MOLTENI)                                       \
        eval_block<DIM, K, DIFF_MOLTENI, UNIFORM>();                            \
      else                                                                      \
        eval_block<DIM, K, DIFF_FOURTAKAS, UNIFORM>();                          \
    } else {                                                                    \
      if (diffusion == DIFF_NONE)                                               \
        eval_block<DIM, K, DIFF_NONE, MIXED>();                                 \
      else if (diffusion == DIFF_MOLTENI)                                       \
        eval_block<DIM, K, DIFF_MOLTENI, MIXED>();                              \
      else                                                                      \
        eval_block<DIM, K, DIFF_FOURTAKAS, MIXED>();                            \
    }                                                                           \
  } while (0)
#define SEAWALL_BLOCK_K(DIM)             \
  do {                                   \
    if (kernel_kind == LUCY)             \
      SEAWALL_BLOCK(DIM, LUCY);          \
    else if (kernel_kind == CUBIC)       \
      SEAWALL_BLOCK(DIM, CUBIC);         \
    else                                 \
      SEAWALL_BLOCK(DIM, WENDLAND);      \
  } while (0)
    if (dim == 2)
      SEAWALL_BLOCK_K(2);
    else
      SEAWALL_BLOCK_K(3);
#undef SEAWALL_BLOCK_K
#undef SEAWALL_BLOCK
  } else {
    // the per-pair loop: energy/virial tallies, or type pairs that differ in support or in
    // rho0/c0. p / rho^2 of every owned and ghost atom, once
    if (atom->nmax > nmax_prho) {
      nmax_prho = atom->nmax;
      memory->destroy(prho);
      memory->create(prho, 2 * nmax_prho, "pair:prho");    // p/rho^2, then 1/rho
    }
    for (int i = 0; i < nall; i++) {
      const int t = type[i];
      const double tmp = rho[i] / rho0[t];
      double fi = tmp * tmp * tmp;
      prho[i] = B[t] * (fi * fi * tmp - 1.0) / (rho[i] * rho[i]);
    }
    if (diffusion != DIFF_NONE)
      for (int i = 0; i < nall; i++) prho[nmax_prho + i] = 1.0 / rho[i];

    const int newton = force->newton_pair;
#define SEAWALL_EVAL(K, D)     \
  do {                         \
    if (evflag) {              \
      if (newton)              \
        eval<K, D, 1, 1, 0>(); \
      else                     \
        eval<K, D, 0, 1, 0>(); \
    } else if (want_viscmax) { \
      if (newton)              \
        eval<K, D, 1, 0, 1>(); \
      else                     \
        eval<K, D, 0, 0, 1>(); \
    } else {                   \
      if (newton)              \
        eval<K, D, 1, 0, 0>(); \
      else                     \
        eval<K, D, 0, 0, 0>(); \
    }                          \
  } while (0)
#define SEAWALL_EVAL_K(K)               \
  do {                                  \
    if (diffusion == DIFF_NONE)         \
      SEAWALL_EVAL(K, DIFF_NONE);       \
    else if (diffusion == DIFF_MOLTENI) \
      SEAWALL_EVAL(K, DIFF_MOLTENI);    \
    else                                \
      SEAWALL_EVAL(K, DIFF_FOURTAKAS);  \
  } while (0)

    if (kernel_kind == LUCY)
      SEAWALL_EVAL_K(LUCY);
    else if (kernel_kind == CUBIC)
      SEAWALL_EVAL_K(CUBIC);
    else
      SEAWALL_EVAL_K(WENDLAND);
#undef SEAWALL_EVAL_K
#undef SEAWALL_EVAL
  }

  // with evflag set the viscous maximum is computed too (the ev loop is not the hot path)
  if (want_viscmax) {
    double all = 0.0;
    MPI_Allreduce(&viscmax, &all, 1, MPI_DOUBLE, MPI_MAX, world);
    viscmax = all;
  }

  if (vflag_fdotr) virial_fdotr_compute();
}

/* ----------------------------------------------------------------------
   which loop the type pairs allow (after every init: coefficients and masses may change)
------------------------------------------------------------------------- */

void PairSPHWCSPH::classify_type_pairs()
{
  const int n = atom->ntypes;
  const int nt1 = n + 1;
  typemix = UNIFORM;
  tpfirst = -1;
  for (int i = 1; i <= n; i++)
    for (int j = 1; j <= n; j++) {
      if (!setflag[MIN(i, j)][MAX(i, j)]) continue;
      const TypePair &c = tpair[i * nt1 + j];
      if (tpfirst < 0) {
        tpfirst = i * nt1 + j;
        continue;
      }
      const TypePair &a = tpair[tpfirst];
      if (c.cutsq != a.cutsq || c.H != a.H || c.wc != a.wc || c.eta2 != a.eta2 ||
          c.rhoH != a.rhoH || c.sH != a.sH)
        typemix = GENERAL;
      else if (typemix == UNIFORM && (c.avisc != a.avisc || c.hd != a.hd || c.mj != a.mj))
        typemix = MIXED;
    }
  if (tpfirst < 0) typemix = GENERAL;    // nothing set (cannot run: init_one stops first)
  typemix_known = 1;
}

/* ----------------------------------------------------------------------
   the blocked pair loop. For each atom i its half list is taken in blocks of up to NBLOCK
   neighbours: (1) gather: the neighbours' records into small contiguous arrays (structure
   of arrays), i's values subtracted; (2) arithmetic: every pair of the block without a
   branch (the cutoff, the approaching-pair test of the viscosity and the kernel's pieces are
   selects), written so the compiler vectorises it; pairs beyond the cutoff give exact zeros;
   (3) scatter: i's sums and the j updates in list order. The expressions are those of eval()
   to round-off (the 2D loop leaves out the z terms, which are exact zeros there).
------------------------------------------------------------------------- */

template <int DIM, int KERNEL, int DIFF, int MIX> SEAWALL_TARGET_CLONES void PairSPHWCSPH::eval_block()
{
  constexpr int REC = 2 * DIM + 4;
  constexpr int NB = NBLOCK;
  const double *const pk = pack;
  double *const ff = atom->f[0];
  double *const drho = atom->drho;
  double *const desph = atom->desph;
  const int *const type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton = force->newton_pair;
  const int nt1 = atom->ntypes + 1;
  const int vmax_on = want_viscmax;
  const double gx = gvec[0], gy = gvec[1], gz = gvec[2];

  // what all type pairs share (classify_type_pairs)
  const TypePair &c0 = tpair[tpfirst];
  const double cutsq0 = c0.cutsq, H = c0.H, wc = c0.wc, eta2c = c0.eta2, rhoH = c0.rhoH;
  const double sHc = c0.sH;
  const double hv = 0.01 * H * H;
  const double twoinvH = 2.0 / H, invH = 1.0 / H;
  // UNIFORM: alpha, ddt and the mass too
  const double mavH0 = -c0.avisc * H, hd0 = c0.hd, m0 = c0.mj;

  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **const firstneigh = list->firstneigh;
  double vm = 0.0;

  alignas(64) double bdx[NB], bdy[NB], bdz[NB], bvx[NB], bvy[NB], bvz[NB];
  alignas(64) double brho[NB], bpr[NB], birho[NB], bm[NB], bav[NB], bhd[NB];
  alignas(64) double bfx[NB], bfy[NB], bfz[NB], bdi[NB], bdj[NB], bde[NB], bvm[NB], bre[NB];
  alignas(64) int bj[NB];

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double *const pi = pk + (bigint) REC * i;
    const double xi = pi[0], yi = pi[1], zi = (DIM == 3) ? pi[2] : 0.0;
    const double vxi = pi[DIM], vyi = pi[DIM + 1], vzi = (DIM == 3) ? pi[DIM + 2] : 0.0;
    const double rhoi = pi[2 * DIM], pri = pi[2 * DIM + 1], irhoi = pi[2 * DIM + 2];
    const double mi = pi[2 * DIM + 3];
    const double nmi = -mi;
    const double nmimj0 = nmi * m0;
    const TypePair *const tpi = tpair + type[i] * nt1;
    const int *const jlist = firstneigh[i];
    const int jnum = numneigh[i];

    double fxi = 0.0, fyi = 0.0, fzi = 0.0, drhoi = 0.0, desphi = 0.0;

    for (int k0 = 0; k0 < jnum; k0 += NB) {
      const int n = MIN(NB, jnum - k0);

      // (1) gather
      for (int k = 0; k < n; k++) {
        const int j = jlist[k0 + k] & NEIGHMASK;
        bj[k] = j;
        const double *const pj = pk + (bigint) REC * j;
        bdx[k] = xi - pj[0];
        bdy[k] = yi - pj[1];
        if (DIM == 3) bdz[k] = zi - pj[2];
        bvx[k] = vxi - pj[DIM];
        bvy[k] = vyi - pj[DIM + 1];
        if (DIM == 3) bvz[k] = vzi - pj[DIM + 2];
        brho[k] = pj[2 * DIM];
        bpr[k] = pj[2 * DIM + 1];
        if (DIFF != DIFF_NONE) birho[k] = pj[2 * DIM + 2];
        if (MIX == MIXED) {
          const TypePair &c = tpi[type[j]];
          bm[k] = pj[2 * DIM + 3];
          bav[k] = -c.avisc * H;
          bhd[k] = c.hd;
        }
      }

      // (2) arithmetic, branch-free
      for (int k = 0; k < n; k++) {
        const double delx = bdx[k], dely = bdy[k];
        const double delz = (DIM == 3) ? bdz[k] : 0.0;
        double rsq = delx * delx + dely * dely;
        if (DIM == 3) rsq += delz * delz;
        // the cutoff test of eval() negated (a NaN distance counts as inside, as there)
        const bool inside = !(rsq >= cutsq0);
        const double r = std::sqrt(rsq);
        double wfd;
        if (KERNEL == LUCY) {
          const double d = H - r;
          wfd = wc * d * d;
        } else if (KERNEL == CUBIC) {
          const double q = r * twoinvH;
          const double t = 2.0 - q;
          // q < 1: -3 + 9/4 q;  1 <= q < 2: -3/4 (2 - q)^2 / q
          const double w1 = -3.0 + 2.25 * q;
          const double w2 = -0.75 * t * t / q;
          wfd = wc * ((q < 1.0) ? w1 : w2);
        } else {
          const double w = 1.0 - r * invH;    // 1 - q/2
          wfd = wc * w * w * w;
        }
        const double rhoj = brho[k];
        double dvdr = delx * bvx[k] + dely * bvy[k];
        if (DIM == 3) dvdr += delz * bvz[k];
        // Monaghan (1992) viscosity on approaching pairs (see eval())
        // (the select on dvdr: min(dvdr, 0) gives a zero term for receding pairs, and the
        // gathered coefficient is loaded for every pair, which the vectoriser needs)
        const double av = (MIX == MIXED) ? bav[k] : mavH0;
        const double dvn = (dvdr < 0.0) ? dvdr : 0.0;
        const double fvisc = av * dvn / ((rsq + hv) * (rhoi + rhoj));
        const double mj = (MIX == MIXED) ? bm[k] : m0;
        const double nmimj = (MIX == MIXED) ? nmi * mj : nmimj0;
        const double fpair = nmimj * (pri + bpr[k] + fvisc) * wfd;
        double di = mj * dvdr * wfd;
        double dj = mi * dvdr * wfd;
        if (DIFF != DIFF_NONE) {
          double drh = rhoi - rhoj;
          if (DIFF == DIFF_FOURTAKAS) {
            double gr = gx * delx + gy * dely;
            if (DIM == 3) gr += gz * delz;
            const double s = sHc * gr;
            const double s2 = s * s;
            drh -= rhoH * s * (H1 + s2 * (H3 + s2 * (H5 + s2 * H7)));
          }
          const double hd = (MIX == MIXED) ? bhd[k] : hd0;
          const double psi = hd * drh * rsq * wfd / (rsq + eta2c);
          di += psi * mj * birho[k];
          dj -= psi * mi * irhoi;
        }
        // for the viscous CFL term (its division in the loop below, only when asked for)
        bvm[k] = inside ? std::fabs(dvdr) : 0.0;
        bre[k] = rsq + eta2c;
        // beyond the cutoff: exact zeros (each output selected, not multiplied by a mask, so
        // that a NaN there does not leak in; eval() skips those pairs)
        bfx[k] = inside ? delx * fpair : 0.0;
        bfy[k] = inside ? dely * fpair : 0.0;
        if (DIM == 3) bfz[k] = inside ? delz * fpair : 0.0;
        bdi[k] = inside ? di : 0.0;
        bdj[k] = inside ? dj : 0.0;
        bde[k] = inside ? -0.5 * fpair * dvdr : 0.0;
      }

      // (3) scatter, in list order
      for (int k = 0; k < n; k++) {
        const int j = bj[k];
        fxi += bfx[k];
        fyi += bfy[k];
        if (DIM == 3) fzi += bfz[k];
        drhoi += bdi[k];
        desphi += bde[k];
        if (newton || j < nlocal) {
          ff[3 * j] -= bfx[k];
          ff[3 * j + 1] -= bfy[k];
          if (DIM == 3) ff[3 * j + 2] -= bfz[k];
          drho[j] += bdj[k];
          desph[j] += bde[k];
        }
      }
      if (vmax_on)
        for (int k = 0; k < n; k++) {
          const double a = bvm[k] / bre[k];
          vm = (a > vm) ? a : vm;
        }
    }

    ff[3 * i] += fxi;
    ff[3 * i + 1] += fyi;
    if (DIM == 3) ff[3 * i + 2] += fzi;
    drho[i] += drhoi;
    desph[i] += desphi;
  }
  viscmax = vm;
}

/* ---------------------------------------------------------------------- */

template <int KERNEL, int DIFF, int NEWTON, int EVFLAG, int VISCMAX> void PairSPHWCSPH::eval()
{
  // flat views of the per-atom arrays (LAMMPS allocates x, v, f contiguously)
  const double *const xx = atom->x[0];
  double *const ff = atom->f[0];
  const double *const vv = atom->vest[0];
  const double *const rho = atom->rho;
  double *const drho = atom->drho;
  double *const desph = atom->desph;
  const double *const mass = atom->mass;
  const int *const type = atom->type;
  const int nlocal = atom->nlocal;
  const double *const pr = prho;
  const double *const irho = prho + nmax_prho;    // 1/rho, second half of the buffer
  const double gx = gvec[0], gy = gvec[1], gz = gvec[2];
  const int nt1 = atom->ntypes + 1;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  double vm = 0.0;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double xi = xx[3 * i], yi = xx[3 * i + 1], zi = xx[3 * i + 2];
    const double vxi = vv[3 * i], vyi = vv[3 * i + 1], vzi = vv[3 * i + 2];
    const double rhoi = rho[i];
    const double pri = pr[i];
    const double irhoi = (DIFF != DIFF_NONE) ? irho[i] : 0.0;
    const double mi = mass[itype];
    const TypePair *const tpi = tpair + itype * nt1;
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];

    double fxi = 0.0, fyi = 0.0, fzi = 0.0, drhoi = 0.0, desphi = 0.0;

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double delx = xi - xx[3 * j];
      const double dely = yi - xx[3 * j + 1];
      const double delz = zi - xx[3 * j + 2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const TypePair &c = tpi[type[j]];
      if (rsq >= c.cutsq) continue;

      const double H = c.H;
      const double r = std::sqrt(rsq);
      double wfd;
      if (KERNEL == LUCY) {
        const double d = H - r;
        wfd = c.wc * d * d;
      } else if (KERNEL == CUBIC) {
        const double q = 2.0 * r / H;
        const double t = 2.0 - q;
        // q < 1: -3 + 9/4 q;  1 <= q < 2: -3/4 (2 - q)^2 / q
        wfd = c.wc * ((q < 1.0) ? (-3.0 + 2.25 * q) : (-0.75 * t * t / q));
      } else {
        const double w = 1.0 - r / H;    // 1 - q/2
        wfd = c.wc * w * w * w;
      }
      const double rhoj = rho[j];
      const double mj = c.mj;
      const double dvdr =
          delx * (vxi - vv[3 * j]) + dely * (vyi - vv[3 * j + 1]) + delz * (vzi - vv[3 * j + 2]);
      // Monaghan (1992) viscosity on approaching pairs, length = support (sph/taitwater's h):
      // -alpha (c_i + c_j) [H dvdr / (r^2 + 0.01 H^2)] / (rho_i + rho_j), one division
      double fvisc = 0.0;
      if (dvdr < 0.0) fvisc = -c.avisc * H * dvdr / ((rsq + 0.01 * H * H) * (rhoi + rhoj));
      const double fpair = -mi * mj * (pri + pr[j] + fvisc) * wfd;
      const double de = -0.5 * fpair * dvdr;
      double dj = mi * dvdr * wfd;
      fxi += delx * fpair;
      fyi += dely * fpair;
      fzi += delz * fpair;
      drhoi += mj * dvdr * wfd;
      desphi += de;
      if (DIFF != DIFF_NONE) {
        double drh = rhoi - rhoj;
        if (DIFF == DIFF_FOURTAKAS) {
          const double s = c.sH * (gx * delx + gy * dely + gz * delz);
          const double s2 = s * s;
          drh -= c.rhoH * s * (H1 + s2 * (H3 + s2 * (H5 + s2 * H7)));
        }
        const double psi = c.hd * drh * rsq * wfd / (rsq + c.eta2);
        drhoi += psi * mj * irho[j];
        dj -= psi * mi * irhoi;
      }
      if (VISCMAX || (EVFLAG && want_viscmax)) {
        const double a = std::fabs(dvdr) / (rsq + c.eta2);
        vm = (a > vm) ? a : vm;
      }
      if (NEWTON || j < nlocal) {
        ff[3 * j] -= delx * fpair;
        ff[3 * j + 1] -= dely * fpair;
        ff[3 * j + 2] -= delz * fpair;
        drho[j] += dj;
        desph[j] += de;
      }
      if (EVFLAG) ev_tally(i, j, nlocal, NEWTON, 0.0, 0.0, fpair, delx, dely, delz);
    }

    ff[3 * i] += fxi;
    ff[3 * i + 1] += fyi;
    ff[3 * i + 2] += fzi;
    drho[i] += drhoi;
    desph[i] += desphi;
  }
  if (VISCMAX || EVFLAG) viscmax = vm;
}

/* ---------------------------------------------------------------------- */

void PairSPHWCSPH::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(cut, n + 1, n + 1, "pair:cut");
  memory->create(viscosity, n + 1, n + 1, "pair:viscosity");
  memory->create(ddt, n + 1, n + 1, "pair:ddt");
  memory->create(wcoef, n + 1, n + 1, "pair:wcoef");
  memory->create(hdiff, n + 1, n + 1, "pair:hdiff");
  memory->create(eta2, n + 1, n + 1, "pair:eta2");
  memory->create(csum, n + 1, n + 1, "pair:csum");
  memory->create(rhoH0, n + 1, n + 1, "pair:rhoH0");
  memory->create(sH, n + 1, n + 1, "pair:sH");
  memory->create(rho0, n + 1, "pair:rho0");
  memory->create(soundspeed, n + 1, "pair:soundspeed");
  memory->create(B, n + 1, "pair:B");
  tpair =
      static_cast<TypePair *>(memory->smalloc(sizeof(TypePair) * (n + 1) * (n + 1), "pair:tpair"));
  for (int k = 0; k < (n + 1) * (n + 1); k++)
    tpair[k] = TypePair{-1.0, 1.0, 0, 0, 0, 1, 0, 0, 0, 0};
  for (int i = 0; i <= n; i++) {
    rho0[i] = 1.0;    // types without coefficients: finite (unused) p/rho^2
    soundspeed[i] = B[i] = 0.0;
    for (int j = 0; j <= n; j++) {
      setflag[i][j] = 0;
      cut[i][j] = cutsq[i][j] = viscosity[i][j] = 0.0;
      wcoef[i][j] = hdiff[i][j] = eta2[i][j] = csum[i][j] = rhoH0[i][j] = sH[i][j] = 0.0;
      ddt[i][j] = 0;
    }
  }
}

/* ----------------------------------------------------------------------
   pair_style sph/wcsph [kernel lucy|cubic|wendland] [diffusion none|molteni|fourtakas]
                        [delta d] [gravity gx gy gz]
------------------------------------------------------------------------- */

void PairSPHWCSPH::settings(int narg, char **arg)
{
  kernel_kind = LUCY;
  diffusion = DIFF_NONE;
  delta = 0.1;
  gvec[0] = gvec[1] = gvec[2] = 0.0;
  gravity_set = 0;

  int iarg = 0;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "kernel") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR, "Pair style sph/wcsph keyword kernel needs lucy, cubic or wendland");
      if (strcmp(arg[iarg + 1], "lucy") == 0)
        kernel_kind = LUCY;
      else if (strcmp(arg[iarg + 1], "cubic") == 0)
        kernel_kind = CUBIC;
      else if (strcmp(arg[iarg + 1], "wendland") == 0)
        kernel_kind = WENDLAND;
      else
        error->all(FLERR, "Pair style sph/wcsph: unknown kernel {} (lucy, cubic or wendland)",
                   arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "diffusion") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR,
                   "Pair style sph/wcsph keyword diffusion needs none, molteni or fourtakas");
      if (strcmp(arg[iarg + 1], "none") == 0)
        diffusion = DIFF_NONE;
      else if (strcmp(arg[iarg + 1], "molteni") == 0)
        diffusion = DIFF_MOLTENI;
      else if (strcmp(arg[iarg + 1], "fourtakas") == 0)
        diffusion = DIFF_FOURTAKAS;
      else
        error->all(FLERR,
                   "Pair style sph/wcsph: unknown diffusion {} (none, molteni or "
                   "fourtakas)",
                   arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "delta") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Pair style sph/wcsph keyword delta needs a value");
      delta = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (delta <= 0.0 || delta > 1.0)
        error->all(FLERR, "Pair style sph/wcsph delta = {} must be in (0, 1]", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "gravity") == 0) {
      if (iarg + 4 > narg)
        error->all(FLERR, "Pair style sph/wcsph keyword gravity needs gx gy gz [length/time^2]");
      for (int k = 0; k < 3; k++) gvec[k] = utils::numeric(FLERR, arg[iarg + 1 + k], false, lmp);
      gravity_set = 1;
      iarg += 4;
    } else {
      error->all(FLERR, "Pair style sph/wcsph: unknown keyword {}", arg[iarg]);
    }
  }
  if (diffusion == DIFF_FOURTAKAS && !gravity_set)
    error->all(FLERR,
               "Pair style sph/wcsph diffusion fourtakas needs keyword gravity gx gy gz "
               "(the body acceleration of its hydrostatic correction)");
  if (diffusion != DIFF_FOURTAKAS && gravity_set)
    error->all(FLERR, "Pair style sph/wcsph: keyword gravity is only used by diffusion fourtakas");
}

/* ----------------------------------------------------------------------
   pair_coeff I J rho0 c0 alpha support [ddt yes|no]
------------------------------------------------------------------------- */

void PairSPHWCSPH::coeff(int narg, char **arg)
{
  if (narg != 6 && narg != 8)
    error->all(FLERR,
               "Pair sph/wcsph coefficients: I J rho0 [mass/volume] c0 [velocity] alpha "
               "[-] support [length] [ddt yes|no]; got {} values",
               narg);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double rho0_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double c0_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double alpha_one = utils::numeric(FLERR, arg[4], false, lmp);
  const double cut_one = utils::numeric(FLERR, arg[5], false, lmp);
  if (rho0_one <= 0.0) error->all(FLERR, "Pair sph/wcsph rho0 = {} must be > 0", arg[2]);
  if (c0_one <= 0.0) error->all(FLERR, "Pair sph/wcsph c0 = {} must be > 0", arg[3]);
  if (alpha_one < 0.0) error->all(FLERR, "Pair sph/wcsph alpha = {} must be >= 0", arg[4]);
  if (cut_one <= 0.0) error->all(FLERR, "Pair sph/wcsph support = {} must be > 0", arg[5]);
  int ddt_one = 1;
  if (narg == 8) {
    if (strcmp(arg[6], "ddt") != 0)
      error->all(FLERR, "Pair sph/wcsph coefficients: unknown keyword {} (ddt yes|no)", arg[6]);
    if (strcmp(arg[7], "yes") == 0)
      ddt_one = 1;
    else if (strcmp(arg[7], "no") == 0)
      ddt_one = 0;
    else
      error->all(FLERR, "Pair sph/wcsph coefficients: ddt {} must be yes or no", arg[7]);
  }

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    rho0[i] = rho0_one;
    soundspeed[i] = c0_one;
    B[i] = c0_one * c0_one * rho0_one / 7.0;
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      viscosity[i][j] = alpha_one;
      cut[i][j] = cut_one;
      ddt[i][j] = ddt_one;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Pair sph/wcsph: no type pair in {} {}", arg[0], arg[1]);
}

/* ---------------------------------------------------------------------- */

void PairSPHWCSPH::init_style()
{
  neighbor->add_request(this);
  typemix_known = 0;    // init_one may change the type-pair constants: classify again
}

double PairSPHWCSPH::init_one(int i, int j)
{
  if (setflag[i][j] == 0)
    error->all(FLERR, "Pair sph/wcsph: coefficients for types {} {} are not set", i, j);
  cut[j][i] = cut[i][j];
  viscosity[j][i] = viscosity[i][j];
  ddt[j][i] = ddt[i][j];

  const int dim = domain->dimension;
  const double H = cut[i][j];
  const double h = 0.5 * H;
  double w;
  if (kernel_kind == LUCY) {
    const double H2 = H * H;
    w = (dim == 3) ? -25.066903536973515383 / (H2 * H2 * H2 * H)
                   : -19.098593171027440292 / (H2 * H2 * H2);
  } else if (kernel_kind == CUBIC) {
    const double s = (dim == 3) ? 1.0 / (PI * h * h * h) : 10.0 / (7.0 * PI * h * h);
    w = s / (h * h);
  } else {
    const double a = (dim == 3) ? 21.0 / (16.0 * PI * h * h * h) : 7.0 / (4.0 * PI * h * h);
    w = -5.0 * a / (h * h);
  }
  const double cbar = 0.5 * (soundspeed[i] + soundspeed[j]);
  const double rbar = 0.5 * (rho0[i] + rho0[j]);
  const double bbar = 0.5 * (B[i] + B[j]);
  wcoef[i][j] = wcoef[j][i] = w;
  hdiff[i][j] = hdiff[j][i] = 2.0 * delta * h * cbar;
  eta2[i][j] = eta2[j][i] = 0.01 * h * h;
  csum[i][j] = csum[j][i] = soundspeed[i] + soundspeed[j];
  rhoH0[i][j] = rhoH0[j][i] = rbar;
  sH[i][j] = sH[j][i] = rbar / bbar;

  if (diffusion == DIFF_FOURTAKAS && ddt[i][j]) {
    const double g = std::sqrt(gvec[0] * gvec[0] + gvec[1] * gvec[1] + gvec[2] * gvec[2]);
    const double smax = sH[i][j] * g * H;
    if (smax > SMAX)
      error->all(FLERR,
                 "Pair sph/wcsph diffusion fourtakas: rho0 |g| support / B = {:.3g} for "
                 "types {} {} exceeds {} (c0 too small for this support and gravity)",
                 smax, i, j, SMAX);
  }
  const int nt1 = atom->ntypes + 1;
  for (int a = 0; a < 2; a++) {
    const int it = a ? j : i, jt = a ? i : j;
    tpair[it * nt1 + jt] = TypePair{H * H,
                                    H,
                                    w,
                                    viscosity[i][j] * csum[i][j],
                                    ddt[i][j] * hdiff[i][j],
                                    eta2[i][j],
                                    rhoH0[i][j],
                                    sH[i][j],
                                    atom->mass[jt],
                                    0.0};
  }
  return H;
}

/* ---------------------------------------------------------------------- */

void *PairSPHWCSPH::extract(const char *str, int &dim)
{
  if (strcmp(str, "cut") == 0) {
    dim = 2;
    return (void *) cut;
  }
  if (strcmp(str, "soundspeed") == 0) {
    dim = 1;
    return (void *) soundspeed;
  }
  // the viscous CFL term for fix sph/integrate: an int flag to switch it on, the double result
  if (strcmp(str, "sph/wcsph:want_viscmax") == 0) {
    dim = 0;
    return (void *) &want_viscmax;
  }
  if (strcmp(str, "sph/wcsph:viscmax") == 0) {
    dim = 0;
    return (void *) &viscmax;
  }
  return nullptr;
}

double PairSPHWCSPH::memory_usage()
{
  return Pair::memory_usage() + 2.0 * static_cast<double>(nmax_prho) * sizeof(double) +
      (2.0 * domain->dimension + 4.0) * static_cast<double>(nmax_pack) * sizeof(double);
}
