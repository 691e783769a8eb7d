/* ----------------------------------------------------------------------
   fix sph/integrate

   Time integration of WCSPH atoms (atom_style sph: x, v, vest, rho, esph)
   that hands the pair style a state in which position, velocity estimate
   and density belong to the same time. LAMMPS' fix sph adds dt/2 drho
   before the force call but moves x a whole step, so the pair sees x at
   n+1 and rho at n+1/2; only the artificial viscosity keeps that stable
   (c0 dt/h ~ alpha). Three schemes, one force evaluation per LAMMPS step:

   pc (default)  velocity Verlet for x and v with the density predicted to
                 the full step before the force call and corrected by the
                 trapezoid rule after it:
                   v* = v^n + dt f^n/m,  x^{n+1} = x^n + dt (v^n + dt/2 f^n/m),
                   rho* = rho^n + dt drho^n            -> force at n+1
                   v^{n+1} = v^n + dt/2 (f^n + f^{n+1})/m,
                   rho^{n+1} = rho^n + dt/2 (drho^n + drho^{n+1})
                 (vest = v*: what the pair reads). Second order.
   symplectic    DualSPHysics' symplectic position Verlet, whose step Dt
                 has two force evaluations; here each LAMMPS step is one
                 of them, so Dt = 2 dt: an odd step goes to the half state
                   x += dt v^n, v = v^n + dt f^n/m, rho = rho^n + dt drho^n,
                 an even one closes the cycle from the half-state forces
                   v^{n+1} = v^n + 2 dt f/m, x += dt v^{n+1},
                   rho^{n+1} = rho^n (2 - e)/(2 + e), e = -2 dt drho / rho.
                 Second order in Dt. The state after an odd step is the
                 (consistent) predicted half state.
   verlet        DualSPHysics' Verlet: leapfrog v^{n+1} = v^{n-1} + 2 dt f^n/m
                 (rho alike), x^{n+1} = x^n + dt v^n + dt^2/2 f^n/m, with a
                 forward Euler step every N steps against the odd-even
                 decoupling of the leapfrog.

   All updates of a step except the pc corrector happen in
   initial_integrate; the force call then sees x, vest and rho of the step's
   end time, the time at which fix wave/paddle places the paddle.

   Per-atom state (NSTATE values) moves with atoms between ranks and is
   written to restart files together with the step count, so that a run
   continued from a restart file takes the same steps as one that never
   stopped. For pc, setup gives the pair the predicted density rho* of
   the last step (kept per atom) and restores rho^{n+1} after the force
   call, so the first force after a restart (or a new run command) is the
   one the uninterrupted run had.

   Optional: keyword cfl C sets dt after every step (symplectic: every
   cycle) to C min(min_i sqrt(h/|a_i|), h/(c0 + h max_ij |v_ij.r_ij|/
   (r_ij^2 + eta^2))), the DualSPHysics form, with h, c0 and the viscous
   term from pair sph/wcsph.
------------------------------------------------------------------------- */

#include "fix_sph_integrate.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "output.h"
#include "pair.h"
#include "update.h"

#include <cfloat>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const scheme_name[] = {"pc", "symplectic", "verlet"};

/* ---------------------------------------------------------------------- */

FixSPHIntegrate::FixSPHIntegrate(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), state(nullptr), wcsph(nullptr), want_viscmax(nullptr), viscmax(nullptr)
{
  if (!atom->rho_flag || !atom->vest_flag || !atom->esph_flag)
    error->all(FLERR, "Fix {} needs the atom attributes rho, esph and vest (atom_style sph)",
               style);

  scheme = PC;
  euler_every = 40;
  cfl = 0.0;
  int euler_given = 0;
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "scheme") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR, "Fix {} keyword scheme needs pc, symplectic or verlet", style);
      if (strcmp(arg[iarg + 1], "pc") == 0)
        scheme = PC;
      else if (strcmp(arg[iarg + 1], "symplectic") == 0)
        scheme = SYMPLECTIC;
      else if (strcmp(arg[iarg + 1], "verlet") == 0)
        scheme = VERLET;
      else
        error->all(FLERR, "Fix {}: unknown scheme {} (pc, symplectic or verlet)", style,
                   arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "euler_every") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix {} keyword euler_every needs N [steps]", style);
      euler_every = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (euler_every < 1)
        error->all(FLERR, "Fix {} euler_every = {} must be >= 1 step", style, arg[iarg + 1]);
      euler_given = 1;
      iarg += 2;
    } else if (strcmp(arg[iarg], "cfl") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix {} keyword cfl needs a number", style);
      cfl = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (cfl <= 0.0 || cfl > 2.0)
        error->all(FLERR, "Fix {} cfl = {} must be in (0, 2]", style, arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "Fix {}: unknown keyword {}", style, arg[iarg]);
    }
  }
  if (euler_given && scheme != VERLET)
    error->all(FLERR, "Fix {}: keyword euler_every is only used by scheme verlet", style);

  time_integrate = 1;
  restart_global = 1;
  restart_peratom = 1;
  maxexchange = NSTATE;
  comm_forward = 4;    // rho and vest, re-sent in setup after they are set
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 0;
  dynamic_group_allow = 0;
  nevery = 1;

  nstep = 0;
  started = 0;
  hmax = c0max = 0.0;

  FixSPHIntegrate::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) FixSPHIntegrate::set_arrays(i);
}

FixSPHIntegrate::~FixSPHIntegrate()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(state);
}

/* ---------------------------------------------------------------------- */

int FixSPHIntegrate::setmask()
{
  // PRE_FORCE for setup_pre_force (LAMMPS calls it only for fixes with PRE_FORCE set);
  // pre_force itself does nothing
  int mask = INITIAL_INTEGRATE | PRE_FORCE;
  if (scheme == PC) mask |= FINAL_INTEGRATE;
  if (cfl > 0.0) mask |= END_OF_STEP;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixSPHIntegrate::init()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;

  // pc re-evaluates the last force in setup from the stored predicted density: a wall
  // pressure fix that reads the fluid density must see it, i.e. come after this fix
  if (scheme == PC) {
    for (auto &ifix : modify->get_fix_list()) {
      if (ifix == this) break;
      if (strcmp(ifix->style, "sph/wall/pressure") == 0 && comm->me == 0)
        error->warning(FLERR,
                       "Fix {}: fix sph/wall/pressure {} is defined before it, so the "
                       "first force of a run continued from a restart file will differ "
                       "slightly from the uninterrupted run's",
                       style, ifix->id);
    }
  }

  if (cfl > 0.0) {
    wcsph = force->pair_match("sph/wcsph", 0);
    if (!wcsph)
      error->all(FLERR,
                 "Fix {} cfl {} needs pair sph/wcsph (alone or in pair hybrid): its "
                 "kernel support, sound speed and viscous term set the time step",
                 style, cfl);
    int dim;
    want_viscmax = static_cast<int *>(wcsph->extract("sph/wcsph:want_viscmax", dim));
    viscmax = static_cast<double *>(wcsph->extract("sph/wcsph:viscmax", dim));
    auto cut = static_cast<double **>(wcsph->extract("cut", dim));
    auto c0 = static_cast<double *>(wcsph->extract("soundspeed", dim));
    if (!want_viscmax || !viscmax || !cut || !c0)
      error->all(FLERR, "Fix {}: pair sph/wcsph does not provide its CFL terms", style);
    *want_viscmax = 1;
    // the smallest h and the largest c0 among the type pairs of pair sph/wcsph
    double hmin = DBL_MAX;
    c0max = 0.0;
    for (int i = 1; i <= atom->ntypes; i++)
      for (int j = i; j <= atom->ntypes; j++) {
        if (!wcsph->setflag[i][j]) continue;
        hmin = MIN(hmin, 0.5 * cut[i][j]);
        c0max = MAX(c0max, MAX(c0[i], c0[j]));
      }
    if (hmin == DBL_MAX)
      error->all(FLERR, "Fix {} cfl: pair sph/wcsph has no type pair with coefficients", style);
    hmax = hmin;
  }
}

/* ---------------------------------------------------------------------- */

void FixSPHIntegrate::setup_pre_force(int /*vflag*/)
{
  double **v = atom->v;
  double **vest = atom->vest;
  double *rho = atom->rho;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  if (scheme == PC && started) {
    // the force of the last step saw the predicted density: evaluate it again on that
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      const double rhonew = rho[i];
      rho[i] = state[i][2];
      state[i][0] = rhonew;
    }
    comm->forward_comm(this);
    return;
  }
  if (scheme == PC) {
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & groupbit) state[i][2] = rho[i];
  }
  // a fresh start (and symplectic / verlet always: their force sees v itself). The ghosts
  // were made before this, with the old vest: send the new one (LAMMPS' fix sph does not,
  // so its first force after a run command uses stale ghost velocities)
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    vest[i][0] = v[i][0];
    vest[i][1] = v[i][1];
    vest[i][2] = v[i][2];
  }
  comm->forward_comm(this);
}

void FixSPHIntegrate::pre_force(int /*vflag*/) {}

void FixSPHIntegrate::setup(int /*vflag*/)
{
  if (scheme == PC && started) {
    double *rho = atom->rho;
    int *mask = atom->mask;
    for (int i = 0; i < atom->nlocal; i++)
      if (mask[i] & groupbit) rho[i] = state[i][0];
  }
  if (cfl > 0.0 && (scheme != SYMPLECTIC || nstep % 2 == 0)) compute_cfl_dt();
}

/* ---------------------------------------------------------------------- */

void FixSPHIntegrate::initial_integrate(int /*vflag*/)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double **vest = atom->vest;
  double *rho = atom->rho;
  double *drho = atom->drho;
  double *esph = atom->esph;
  double *desph = atom->desph;
  double *mass = atom->mass;
  double *rmass = atom->rmass;
  int *type = atom->type;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  if (scheme == PC) {
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      const double dtfm = dtf / (rmass ? rmass[i] : mass[type[i]]);
      double *s = state[i];
      s[0] = rho[i];
      s[1] = drho[i];
      esph[i] += dtf * desph[i];
      for (int k = 0; k < 3; k++) {
        vest[i][k] = v[i][k] + 2.0 * dtfm * f[i][k];
        v[i][k] += dtfm * f[i][k];
        x[i][k] += dtv * v[i][k];
      }
      rho[i] += dtv * drho[i];
      s[2] = rho[i];
    }
  } else if (scheme == SYMPLECTIC) {
    const int closing = (nstep % 2 == 1);
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      const double dtm = dtv * force->ftm2v / (rmass ? rmass[i] : mass[type[i]]);
      double *s = state[i];
      esph[i] += dtv * desph[i];
      if (!closing) {
        // to the half state with the forces of the full state
        for (int k = 0; k < 3; k++) {
          s[k] = v[i][k];
          x[i][k] += dtv * v[i][k];
          v[i][k] += dtm * f[i][k];
          vest[i][k] = v[i][k];
        }
        s[3] = rho[i];
        rho[i] += dtv * drho[i];
      } else {
        // close the cycle with the forces of the half state
        for (int k = 0; k < 3; k++) {
          v[i][k] = s[k] + 2.0 * dtm * f[i][k];
          x[i][k] += dtv * v[i][k];
          vest[i][k] = v[i][k];
        }
        const double eps = -2.0 * dtv * drho[i] / rho[i];
        rho[i] = s[3] * (2.0 - eps) / (2.0 + eps);
      }
    }
  } else {
    const int euler = (nstep % euler_every == 0);
    for (int i = 0; i < nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      const double dtm = dtv * force->ftm2v / (rmass ? rmass[i] : mass[type[i]]);
      double *s = state[i];
      esph[i] += dtv * desph[i];
      for (int k = 0; k < 3; k++) {
        const double vn = v[i][k];
        x[i][k] += dtv * vn + 0.5 * dtv * dtm * f[i][k];
        v[i][k] = euler ? vn + dtm * f[i][k] : s[k] + 2.0 * dtm * f[i][k];
        vest[i][k] = v[i][k];
        s[k] = vn;
      }
      const double rn = rho[i];
      rho[i] = euler ? rn + dtv * drho[i] : s[3] + 2.0 * dtv * drho[i];
      s[3] = rn;
    }
  }
  nstep++;
  started = 1;
}

/* ---------------------------------------------------------------------- */

void FixSPHIntegrate::final_integrate()
{
  // pc only: the trapezoid corrector
  double **v = atom->v;
  double **f = atom->f;
  double *rho = atom->rho;
  double *drho = atom->drho;
  double *esph = atom->esph;
  double *desph = atom->desph;
  double *mass = atom->mass;
  double *rmass = atom->rmass;
  int *type = atom->type;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = dtf / (rmass ? rmass[i] : mass[type[i]]);
    v[i][0] += dtfm * f[i][0];
    v[i][1] += dtfm * f[i][1];
    v[i][2] += dtfm * f[i][2];
    esph[i] += dtf * desph[i];
    rho[i] = state[i][0] + dtf * (state[i][1] + drho[i]);
  }
}

/* ---------------------------------------------------------------------- */

void FixSPHIntegrate::end_of_step()
{
  if (scheme == SYMPLECTIC && nstep % 2 == 1) return;    // dt is fixed within a cycle
  compute_cfl_dt();
}

/* ----------------------------------------------------------------------
   dt = C min(min_i sqrt(h / |a_i|), h / (c0 + h max_ij |v_ij . r_ij| / (r^2 + eta^2)))
   applied like fix dt/reset: accumulated time first, then every style told
------------------------------------------------------------------------- */

void FixSPHIntegrate::compute_cfl_dt()
{
  double **f = atom->f;
  double *mass = atom->mass;
  double *rmass = atom->rmass;
  int *type = atom->type;
  int *mask = atom->mask;
  double amax2 = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double m = rmass ? rmass[i] : mass[type[i]];
    const double a2 = (f[i][0] * f[i][0] + f[i][1] * f[i][1] + f[i][2] * f[i][2]) / (m * m);
    amax2 = MAX(amax2, a2);
  }
  double all;
  MPI_Allreduce(&amax2, &all, 1, MPI_DOUBLE, MPI_MAX, world);
  const double h = hmax;
  const double amax = std::sqrt(all) * force->ftm2v;
  const double dt_force = (amax > 0.0) ? std::sqrt(h / amax) : DBL_MAX;
  const double dt_sound = h / (c0max + h * (*viscmax));
  const double dt = cfl * MIN(dt_force, dt_sound);
  if (!std::isfinite(dt) || dt <= 0.0)
    error->all(FLERR, "Fix {}: adaptive time step {} on step {} (non-finite forces?)", style, dt,
               update->ntimestep);
  if (dt == update->dt) return;

  update->update_time();
  update->dt = dt;
  update->dt_default = 0;
  if (force->pair) force->pair->reset_dt();
  for (auto &ifix : modify->get_fix_list()) ifix->reset_dt();
  output->reset_dt();
}

void FixSPHIntegrate::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

double FixSPHIntegrate::compute_scalar()
{
  return update->dt;
}

/* ---------------------------------------------------------------------- */

void FixSPHIntegrate::write_restart(FILE *fp)
{
  double list[4] = {static_cast<double>(scheme), static_cast<double>(nstep),
                    static_cast<double>(started), static_cast<double>(euler_every)};
  if (comm->me == 0) {
    int size = 4 * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 4, fp);
  }
}

void FixSPHIntegrate::restart(char *buf)
{
  auto list = reinterpret_cast<double *>(buf);
  const int saved = static_cast<int>(list[0]);
  if (saved != scheme)
    error->all(FLERR, "Fix {} {}: the restart file holds the state of scheme {}, not {}", style, id,
               scheme_name[saved], scheme_name[scheme]);
  nstep = static_cast<bigint>(list[1]);
  started = static_cast<int>(list[2]);
  if (scheme == VERLET && static_cast<int>(list[3]) != euler_every && comm->me == 0)
    error->warning(FLERR, "Fix {}: euler_every {} differs from the restart file's {}", style,
                   euler_every, static_cast<int>(list[3]));
}

/* ---------------------------------------------------------------------- */

void FixSPHIntegrate::grow_arrays(int nmax)
{
  memory->grow(state, nmax, NSTATE, "sph/integrate:state");
}

void FixSPHIntegrate::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int k = 0; k < NSTATE; k++) state[j][k] = state[i][k];
}

void FixSPHIntegrate::set_arrays(int i)
{
  // an atom created later starts from its own state
  double *s = state[i];
  if (scheme == PC) {
    s[0] = s[2] = atom->rho[i];
    s[1] = 0.0;
    s[3] = 0.0;
  } else {
    for (int k = 0; k < 3; k++) s[k] = atom->v[i][k];
    s[3] = atom->rho[i];
  }
}

int FixSPHIntegrate::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < NSTATE; k++) buf[k] = state[i][k];
  return NSTATE;
}

int FixSPHIntegrate::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < NSTATE; k++) state[nlocal][k] = buf[k];
  return NSTATE;
}

int FixSPHIntegrate::pack_restart(int i, double *buf)
{
  buf[0] = NSTATE + 1;
  for (int k = 0; k < NSTATE; k++) buf[k + 1] = state[i][k];
  return NSTATE + 1;
}

void FixSPHIntegrate::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < NSTATE; k++) state[nlocal][k] = extra[nlocal][m++];
}

int FixSPHIntegrate::size_restart(int /*nlocal*/)
{
  return NSTATE + 1;
}

int FixSPHIntegrate::maxsize_restart()
{
  return NSTATE + 1;
}

/* ---------------------------------------------------------------------- */

int FixSPHIntegrate::pack_forward_comm(int n, int *list, double *buf, int /*pbc_flag*/,
                                       int * /*pbc*/)
{
  double *rho = atom->rho;
  double **vest = atom->vest;
  int m = 0;
  for (int k = 0; k < n; k++) {
    const int j = list[k];
    buf[m++] = rho[j];
    buf[m++] = vest[j][0];
    buf[m++] = vest[j][1];
    buf[m++] = vest[j][2];
  }
  return m;
}

void FixSPHIntegrate::unpack_forward_comm(int n, int first, double *buf)
{
  double *rho = atom->rho;
  double **vest = atom->vest;
  int m = 0;
  for (int i = first; i < first + n; i++) {
    rho[i] = buf[m++];
    vest[i][0] = buf[m++];
    vest[i][1] = buf[m++];
    vest[i][2] = buf[m++];
  }
}

double FixSPHIntegrate::memory_usage()
{
  return static_cast<double>(atom->nmax) * NSTATE * sizeof(double);
}
