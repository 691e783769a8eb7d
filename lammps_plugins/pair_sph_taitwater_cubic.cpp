/* ----------------------------------------------------------------------
   pair sph/taitwater/cubic

   Weakly compressible SPH of Viccione et al.: continuity (3a), momentum with
   Monaghan's artificial viscosity (3b), Tait EOS (4) with gamma = 7 and
   B = c0^2 rho0 / 7, exactly as LAMMPS' pair sph/taitwater computes them,
   but with the cubic spline kernel (2) of Monaghan & Lattanzio (1985) in
   place of the Lucy kernel. The pair cutoff is the kernel support 2h:

     W(q) = s / h^d * { 1 - 3/2 q^2 + 3/4 q^3   0 <= q < 1
                      { 1/4 (2 - q)^3           1 <= q < 2,    q = r / h
     s = 10 / (7 pi) in 2D, 1 / pi in 3D.

   (The paper prints the same polynomial as 2/3 - q^2 + q^3/2 with q = r/2h,
   which contradicts its own support 2h; q = r/h is the consistent reading.)
   Velocities are read from vest, as in sph/taitwater, so moving boundaries
   and the velocity-Verlet predictor of fix sph behave identically.
------------------------------------------------------------------------- */

#include "pair_sph_taitwater_cubic.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"

#include <cmath>

using namespace LAMMPS_NS;

static constexpr double PI = 3.14159265358979323846;

/* ---------------------------------------------------------------------- */

PairSPHTaitwaterCubic::PairSPHTaitwaterCubic(LAMMPS *lmp) :
    Pair(lmp), rho0(nullptr), soundspeed(nullptr), B(nullptr), cut(nullptr), viscosity(nullptr)
{
  if ((atom->esph_flag != 1) || (atom->rho_flag != 1) || (atom->vest_flag != 1))
    error->all(FLERR, "Pair sph/taitwater/cubic needs the atom attributes rho, esph and vest "
               "(atom_style sph)");
  restartinfo = 0;
  single_enable = 0;
}

PairSPHTaitwaterCubic::~PairSPHTaitwaterCubic()
{
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(cut);
    memory->destroy(viscosity);
    memory->destroy(rho0);
    memory->destroy(soundspeed);
    memory->destroy(B);
  }
}

/* ---------------------------------------------------------------------- */

double PairSPHTaitwaterCubic::kernel(double r, double support, int dim)
{
  const double h = 0.5 * support;
  const double q = r / h;
  const double s = (dim == 3) ? 1.0 / (PI * h * h * h) : 10.0 / (7.0 * PI * h * h);
  if (q < 1.0) return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
  if (q < 2.0) return s * 0.25 * (2.0 - q) * (2.0 - q) * (2.0 - q);
  return 0.0;
}

double PairSPHTaitwaterCubic::kernel_gradient_over_r(double r, double support, int dim)
{
  // (dW/dq)(1/h) / r = s/h^d * {-3 + 9/4 q} / h^2   for q < 1 (no 1/r singularity at 0)
  //                  = s/h^d * {-3/4 (2 - q)^2 / q} / h^2   for 1 <= q < 2
  const double h = 0.5 * support;
  const double q = r / h;
  const double s = (dim == 3) ? 1.0 / (PI * h * h * h) : 10.0 / (7.0 * PI * h * h);
  if (q < 1.0) return s * (-3.0 + 2.25 * q) / (h * h);
  if (q < 2.0) return s * (-0.75 * (2.0 - q) * (2.0 - q) / q) / (h * h);
  return 0.0;
}

/* ---------------------------------------------------------------------- */

void PairSPHTaitwaterCubic::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  double **x = atom->x;
  double **f = atom->f;
  double **vest = atom->vest;
  double *rho = atom->rho;
  double *drho = atom->drho;
  double *desph = atom->desph;
  double *mass = atom->mass;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int dim = domain->dimension;

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double mi = mass[itype];
    // p_i / rho_i^2 from eq. (4)
    const double ri = rho[i] / rho0[itype];
    const double ri7 = ri * ri * ri * ri * ri * ri * ri;
    const double pi_rho2 = B[itype] * (ri7 - 1.0) / (rho[i] * rho[i]);
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      const double delx = x[i][0] - x[j][0];
      const double dely = x[i][1] - x[j][1];
      const double delz = x[i][2] - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsq[itype][jtype]) continue;

      const double support = cut[itype][jtype];
      const double wfd = kernel_gradient_over_r(std::sqrt(rsq), support, dim);
      const double mj = mass[jtype];
      const double rj = rho[j] / rho0[jtype];
      const double rj7 = rj * rj * rj * rj * rj * rj * rj;
      const double pj_rho2 = B[jtype] * (rj7 - 1.0) / (rho[j] * rho[j]);

      const double dvdr = delx * (vest[i][0] - vest[j][0]) + dely * (vest[i][1] - vest[j][1]) +
          delz * (vest[i][2] - vest[j][2]);
      // Monaghan (1992) viscosity on approaching pairs, with sph/taitwater's h = support
      double pi_visc = 0.0;
      if (dvdr < 0.0) {
        const double mu = support * dvdr / (rsq + 0.01 * support * support);
        pi_visc = -viscosity[itype][jtype] * (soundspeed[itype] + soundspeed[jtype]) * mu /
            (rho[i] + rho[j]);
      }

      const double fpair = -mi * mj * (pi_rho2 + pj_rho2 + pi_visc) * wfd;
      const double de = -0.5 * fpair * dvdr;
      f[i][0] += delx * fpair;
      f[i][1] += dely * fpair;
      f[i][2] += delz * fpair;
      drho[i] += mj * dvdr * wfd;
      desph[i] += de;
      if (newton_pair || j < nlocal) {
        f[j][0] -= delx * fpair;
        f[j][1] -= dely * fpair;
        f[j][2] -= delz * fpair;
        drho[j] += mi * dvdr * wfd;
        desph[j] += de;
      }
      if (evflag) ev_tally(i, j, nlocal, newton_pair, 0.0, 0.0, fpair, delx, dely, delz);
    }
  }

  if (vflag_fdotr) virial_fdotr_compute();
}

/* ---------------------------------------------------------------------- */

void PairSPHTaitwaterCubic::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(cut, n + 1, n + 1, "pair:cut");
  memory->create(viscosity, n + 1, n + 1, "pair:viscosity");
  memory->create(rho0, n + 1, "pair:rho0");
  memory->create(soundspeed, n + 1, "pair:soundspeed");
  memory->create(B, n + 1, "pair:B");
}

void PairSPHTaitwaterCubic::settings(int narg, char **arg)
{
  if (narg != 0)
    error->all(FLERR, "Pair style sph/taitwater/cubic takes no settings; got {}", arg[0]);
}

void PairSPHTaitwaterCubic::coeff(int narg, char **arg)
{
  if (narg != 6)
    error->all(FLERR, "Pair sph/taitwater/cubic coefficients: I J rho0 [mass/volume] c0 "
               "[velocity] alpha [-] support [length]; got {} values", narg);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const double rho0_one = utils::numeric(FLERR, arg[2], false, lmp);
  const double c0_one = utils::numeric(FLERR, arg[3], false, lmp);
  const double alpha_one = utils::numeric(FLERR, arg[4], false, lmp);
  const double cut_one = utils::numeric(FLERR, arg[5], false, lmp);
  if (rho0_one <= 0.0) error->all(FLERR, "Pair sph/taitwater/cubic rho0 = {} must be > 0", arg[2]);
  if (c0_one <= 0.0) error->all(FLERR, "Pair sph/taitwater/cubic c0 = {} must be > 0", arg[3]);
  if (alpha_one < 0.0) error->all(FLERR, "Pair sph/taitwater/cubic alpha = {} must be >= 0", arg[4]);
  if (cut_one <= 0.0)
    error->all(FLERR, "Pair sph/taitwater/cubic support = {} must be > 0", arg[5]);

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    rho0[i] = rho0_one;
    soundspeed[i] = c0_one;
    B[i] = c0_one * c0_one * rho0_one / 7.0;
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      viscosity[i][j] = alpha_one;
      cut[i][j] = cut_one;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Pair sph/taitwater/cubic: no type pair in {} {}", arg[0], arg[1]);
}

double PairSPHTaitwaterCubic::init_one(int i, int j)
{
  if (setflag[i][j] == 0)
    error->all(FLERR, "Pair sph/taitwater/cubic: coefficients for types {} {} are not set", i, j);
  cut[j][i] = cut[i][j];
  viscosity[j][i] = viscosity[i][j];
  return cut[i][j];
}
