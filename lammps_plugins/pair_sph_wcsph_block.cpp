/* ----------------------------------------------------------------------
   pair sph/wcsph: the blocked pair loop (compute() takes it unless a pairwise
   virial is tallied or type pairs differ in support, rho0 or c0; then the
   per-pair loop eval() in pair_sph_wcsph_pair.cpp). Same physics and, to
   round-off, the same numbers as eval().
------------------------------------------------------------------------- */

#include "pair_sph_wcsph.h"

#include "atom.h"
#include "domain.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace SPHWCSPH;

// pair entries per block: the block arrays (~20 of them) stay in L1, and the arithmetic loop
// is long enough for the vector remainder not to matter
static constexpr int NBLOCK = 128;

/* ----------------------------------------------------------------------
   one record per owned and ghost atom, then eval_block() for this style's
   dimension, kernel, diffusion and type-pair mix
------------------------------------------------------------------------- */

void PairSPHWCSPH::compute_blocked()
{
  const int nall = atom->nlocal + atom->nghost;
  const double *const rho = atom->rho;
  const int *const type = atom->type;
  // one record per owned and ghost atom (ghost rho and vest are current:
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
}

/* ----------------------------------------------------------------------
   the blocked pair loop. The half lists of consecutive atoms i are cut into
   blocks of NBLOCK entries (a block holds the end of one atom's list, whole
   lists and the start of the next: lists of ~10-20 entries, as in 2D SPH,
   would leave a short vector loop and its remainder per atom):
   (1) gather: each entry's differences and sums of i's and j's record into
   small contiguous arrays (structure of arrays); (2) arithmetic: every entry
   of the block without a branch (the cutoff, the approaching-pair test of
   the viscosity and the kernel's pieces are selects), written so the
   compiler vectorises it; entries beyond the cutoff give exact zeros;
   (3) scatter, in list order: the j updates, and i's sums added to f[i]
   once, after i's last entry (carried across blocks), as eval() does. The
   expressions are eval()'s to round-off (the 2D loop leaves out the z
   terms, which are exact zeros there).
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

  // per block entry: the pair's differences and the sums the arithmetic needs
  alignas(64) double bdx[NB], bdy[NB], bdz[NB], bvx[NB], bvy[NB], bvz[NB];
  alignas(64) double bps[NB], brs[NB], bdr[NB], bvj[NB], bmj[NB], bmi[NB], bai[NB];
  alignas(64) double bav[NB], bhd[NB];
  alignas(64) double bfx[NB], bfy[NB], bfz[NB], bdi[NB], bdj[NB], bde[NB], bvm[NB], bre[NB];
  alignas(64) int bj[NB];
  // the block's runs: atom i, where its entries end, whether its list ends there
  int runi[NB], runend[NB], rundone[NB];
  // i's sums, carried into the next block while its list continues there (added to f[i]
  // once, after its last neighbour, as eval() does)
  double fxi = 0.0, fyi = 0.0, fzi = 0.0, drhoi = 0.0, desphi = 0.0;

  int ii = 0, kk = 0;    // next atom of ilist, next entry of its list
  while (ii < inum) {
    // (1) gather: entries of consecutive atoms i until the block is full
    int n = 0, nrun = 0;
    while (n < NB && ii < inum) {
      const int i = ilist[ii];
      const int jnum = numneigh[i];
      const int m = MIN(NB - n, jnum - kk);
      const int *const jlist = firstneigh[i] + kk;
      const double *const pi = pk + (bigint) REC * i;
      const double xi = pi[0], yi = pi[1], zi = (DIM == 3) ? pi[2] : 0.0;
      const double vxi = pi[DIM], vyi = pi[DIM + 1], vzi = (DIM == 3) ? pi[DIM + 2] : 0.0;
      const double rhoi = pi[2 * DIM], pri = pi[2 * DIM + 1], irhoi = pi[2 * DIM + 2];
      const double mi = pi[2 * DIM + 3];
      const TypePair *const tpi = tpair + type[i] * nt1;
      for (int k = 0; k < m; k++) {
        const int j = jlist[k] & NEIGHMASK;
        const int e = n + k;
        bj[e] = j;
        const double *const pj = pk + (bigint) REC * j;
        bdx[e] = xi - pj[0];
        bdy[e] = yi - pj[1];
        if (DIM == 3) bdz[e] = zi - pj[2];
        bvx[e] = vxi - pj[DIM];
        bvy[e] = vyi - pj[DIM + 1];
        if (DIM == 3) bvz[e] = vzi - pj[DIM + 2];
        const double rhoj = pj[2 * DIM];
        bps[e] = pri + pj[2 * DIM + 1];
        brs[e] = rhoi + rhoj;
        if (DIFF != DIFF_NONE) {
          bdr[e] = rhoi - rhoj;
          bvj[e] = pj[2 * DIM + 2];    // 1/rho_j
          bai[e] = irhoi;
        }
        if (MIX == MIXED) {
          const TypePair &c = tpi[type[j]];
          bmj[e] = pj[2 * DIM + 3];
          bmi[e] = mi;
          bav[e] = -c.avisc * H;
          bhd[e] = c.hd;
        }
      }
      runi[nrun] = i;
      n += m;
      runend[nrun] = n;
      kk += m;
      rundone[nrun++] = (kk == jnum);
      if (kk == jnum) {
        ii++;
        kk = 0;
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
      double dvdr = delx * bvx[k] + dely * bvy[k];
      if (DIM == 3) dvdr += delz * bvz[k];
      // Monaghan (1992) viscosity on approaching pairs (see eval()); the select on dvdr:
      // min(dvdr, 0) gives a zero term for receding pairs, and the gathered coefficient is
      // loaded for every pair, which the vectoriser needs
      const double av = (MIX == MIXED) ? bav[k] : mavH0;
      const double dvn = (dvdr < 0.0) ? dvdr : 0.0;
      // with diffusion the two divisions (viscosity, diffusion) share one reciprocal: the
      // divider is the loop's slowest unit
      const double dv = (rsq + hv) * brs[k];
      const double de2 = rsq + eta2c;
      const double rcp = (DIFF != DIFF_NONE) ? 1.0 / (dv * de2) : 0.0;
      const double fvisc = (DIFF != DIFF_NONE) ? av * dvn * de2 * rcp : av * dvn / dv;
      const double mi = (MIX == MIXED) ? bmi[k] : m0;
      const double mj = (MIX == MIXED) ? bmj[k] : m0;
      const double fpair = -mi * mj * (bps[k] + fvisc) * wfd;
      double di = mj * dvdr * wfd;
      double dj = mi * dvdr * wfd;
      if (DIFF != DIFF_NONE) {
        double drh = bdr[k];
        if (DIFF == DIFF_FOURTAKAS) {
          double gr = gx * delx + gy * dely;
          if (DIM == 3) gr += gz * delz;
          const double s = sHc * gr;
          const double s2 = s * s;
          drh -= rhoH * s * (H1 + s2 * (H3 + s2 * (H5 + s2 * H7)));
        }
        const double hd = (MIX == MIXED) ? bhd[k] : hd0;
        const double psi = hd * drh * rsq * wfd * dv * rcp;
        di += psi * mj * bvj[k];
        dj -= psi * mi * bai[k];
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

    // (3) scatter, in list order: each run's sums to its atom i, every entry to its j
    int k = 0;
    for (int r = 0; r < nrun; r++) {
      const int i = runi[r];
      const int kend = runend[r];
      for (; k < kend; k++) {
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
      if (!rundone[r]) break;    // the last run; its atom's list goes on in the next block
      ff[3 * i] += fxi;
      ff[3 * i + 1] += fyi;
      if (DIM == 3) ff[3 * i + 2] += fzi;
      drho[i] += drhoi;
      desph[i] += desphi;
      fxi = fyi = fzi = drhoi = desphi = 0.0;
    }
    if (vmax_on)
      for (int e = 0; e < n; e++) {
        const double a = bvm[e] / bre[e];
        vm = (a > vm) ? a : vm;
      }
  }
  viscmax = vm;
}

