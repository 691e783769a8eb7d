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

   One fused pass over the half list (newton on or off) does force, drho,
   desph and the diffusion term. p/rho^2 (and 1/rho) are computed once per
   step for owned and ghost atoms (ghost rho is forward-communicated by
   atom_style sph), kernel and gradient are polynomials in r, the per
   type-pair constants sit in one contiguous struct per type pair (set in
   init_one), the viscosity takes one division. Two loops: the blocked one
   (pair_sph_wcsph_block.cpp: two list entries per vector step, in two
   branch-free passes), unless a pairwise virial is tallied (per atom, or
   global with newton off) or type pairs differ in support or EOS: then
   the per-pair eval() (pair_sph_wcsph_pair.cpp).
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
using namespace SPHWCSPH;

static constexpr double PI = 3.14159265358979323846;



/* ---------------------------------------------------------------------- */

PairSPHWCSPH::PairSPHWCSPH(LAMMPS *lmp, const char *name) :
    Pair(lmp), stylename(name), rho0(nullptr), soundspeed(nullptr), B(nullptr), cut(nullptr), viscosity(nullptr),
    ddt(nullptr), wcoef(nullptr), hdiff(nullptr), eta2(nullptr), csum(nullptr), rhoH0(nullptr),
    sH(nullptr), tpair(nullptr), prho(nullptr), nmax_prho(0), pack(nullptr), sums(nullptr),
    nmax_pack(0), steps(nullptr), nsteps(0), maxsteps(0), steps_ncalls(-1), steps_list(nullptr),
    steps_nall(-1),
    typemix(GENERAL), typemix_known(0), tpfirst(-1), want_viscmax(0), viscmax(0.0),
    nblocked(0.0)
{
  if ((atom->esph_flag != 1) || (atom->rho_flag != 1) || (atom->vest_flag != 1))
    error->all(FLERR,
               "Pair {} needs the atom attributes rho, esph and vest (atom_style sph)", name);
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
  memory->sfree(sums);
  memory->sfree(steps);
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

  // the pair has no energy (ev_setup zeroed the tallies): an energy request alone leaves the
  // blocked loop on (LAMMPS asks for energy on every step with a dump or fix ave/time output),
  // as does a global virial by F.r (newton on); a pairwise virial (global with newton off,
  // per atom) takes the per-pair loop, as do type pairs that differ in support or in rho0/c0
  if (!vflag_either && typemix != GENERAL) {
    nblocked += 1.0;
    compute_blocked();
  } else {
    compute_per_pair();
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
      const TypePair &c = tpair[i * nt1 + j];
      if (c.used == 0.0) continue;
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
  if (rho0_one <= 0.0) error->all(FLERR, "Pair {} rho0 = {} must be > 0", stylename, arg[2]);
  if (c0_one <= 0.0) error->all(FLERR, "Pair {} c0 = {} must be > 0", stylename, arg[3]);
  if (alpha_one < 0.0) error->all(FLERR, "Pair {} alpha = {} must be >= 0", stylename, arg[4]);
  if (cut_one <= 0.0) error->all(FLERR, "Pair {} support = {} must be > 0", stylename, arg[5]);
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
  if (count == 0) error->all(FLERR, "Pair {}: no type pair in {} {}", stylename, arg[0], arg[1]);
}

/* ---------------------------------------------------------------------- */

void PairSPHWCSPH::init_style()
{
  neighbor->add_request(this);
  typemix_known = 0;    // init_one may change the type-pair constants: classify again
  if (allocated)
    for (int k = 0; k < (atom->ntypes + 1) * (atom->ntypes + 1); k++) tpair[k].used = 0.0;
  steps_ncalls = -1;    // the blocked loop's steps: made again from the set-up's list
}

double PairSPHWCSPH::init_one(int i, int j)
{
  if (setflag[i][j] == 0)
    error->all(FLERR, "Pair {}: coefficients for types {} {} are not set", stylename, i, j);
  // rho0 and c0 are per type, set by the pair_coeff lines whose I range holds the type (as in
  // sph/taitwater): a type met only as J would have p = 0 whatever its density
  for (const int t : {i, j})
    if (soundspeed[t] <= 0.0)
      error->all(FLERR,
                 "Pair {}: type {} has no rho0 and c0: give it a pair_coeff line with it in "
                 "the I range (e.g. pair_coeff {} {} ... or a range such as 1*{} 1*{})",
                 stylename, t, t, t, atom->ntypes, atom->ntypes);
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
                                    1.0};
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
  if (strcmp(str, "sph/wcsph:blocked") == 0) {
    dim = 0;
    return (void *) &nblocked;
  }
  return nullptr;
}

double PairSPHWCSPH::memory_usage()
{
  return Pair::memory_usage() + 2.0 * static_cast<double>(nmax_prho) * sizeof(double) +
      (4.0 * domain->dimension + 8.0) *
      static_cast<double>(nmax_pack) * sizeof(double) + 3.0 * maxsteps * sizeof(int);
}
