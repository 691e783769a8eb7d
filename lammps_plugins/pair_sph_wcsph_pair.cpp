/* ----------------------------------------------------------------------
   pair sph/wcsph: the per-pair loop (compute() takes it when a pairwise
   virial is tallied or type pairs differ in support, rho0 or c0; otherwise
   the blocked loop of pair_sph_wcsph_block.cpp). One fused pass over the
   half list, newton on or off, with energy/virial tallies when asked.
------------------------------------------------------------------------- */

#include "pair_sph_wcsph.h"

#include "atom.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace SPHWCSPH;

/* ---------------------------------------------------------------------- */

void PairSPHWCSPH::compute_per_pair()
{
  const int nall = atom->nlocal + atom->nghost;
  const double *const rho = atom->rho;
  const int *const type = atom->type;
  // p / rho^2 of every owned and ghost atom, once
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
