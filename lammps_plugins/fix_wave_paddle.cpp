/* ----------------------------------------------------------------------
   fix wave/paddle

   Moves a group rigidly along x as a piston wavemaker with the damped
   sinusoid of Viccione et al. eq. (6):

     x_p(t) = x0 + A [1 - exp(lambda tau)] sin(omega tau),  tau = t - tstart

   and sets v and vest (read by pair sph/taitwater) to its exact derivative

     v_p(t) = A [(1 - e^{lambda tau}) omega cos(omega tau)
                 - lambda e^{lambda tau} sin(omega tau)].

   The paper's eq. (7) drops the factor A on the second term; we keep it.
   t is the true elapsed simulation time (update->atime based), so the law
   stays exact under fix dt/reset and continues across read_restart.
------------------------------------------------------------------------- */

#include "fix_wave_paddle.h"

#include "atom.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixWavePaddle::FixWavePaddle(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), xoff(nullptr)
{
  if (narg < 7)
    error->all(FLERR, "Fix {} needs 4 arguments: x0 [length] A [length] lambda [1/time] "
               "omega [rad/time]; got {}", style, narg - 3);

  x0 = utils::numeric(FLERR, arg[3], false, lmp);
  amplitude = utils::numeric(FLERR, arg[4], false, lmp);
  lambda = utils::numeric(FLERR, arg[5], false, lmp);
  omega = utils::numeric(FLERR, arg[6], false, lmp);
  tstart = 0.0;

  if (amplitude < 0.0) error->all(FLERR, "Fix {} amplitude A = {} must be >= 0", style, arg[4]);
  if (lambda > 0.0)
    error->all(FLERR, "Fix {} damping lambda = {} must be <= 0 (a growing exponential "
               "would never settle)", style, arg[5]);
  if (omega < 0.0) error->all(FLERR, "Fix {} omega = {} must be >= 0", style, arg[6]);

  int iarg = 7;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "start") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix {} keyword start needs a time value", style);
      tstart = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else {
      error->all(FLERR, "Fix {}: unknown keyword {}", style, arg[iarg]);
    }
  }

  time_integrate = 1;    // LAMMPS then warns if another integrator also moves these atoms
  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extvector = 0;
  create_attribute = 1;
  maxexchange = 1;

  FixWavePaddle::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);

  // each atom keeps its offset to the paddle position at the time the fix is defined;
  // after read_restart that time is the restart time, so the offsets are recovered exactly
  const double xp = position(elapsed_time());
  double **x = atom->x;
  int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) xoff[i] = (mask[i] & groupbit) ? x[i][0] - xp : 0.0;
}

/* ---------------------------------------------------------------------- */

FixWavePaddle::~FixWavePaddle()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(xoff);
}

/* ---------------------------------------------------------------------- */

int FixWavePaddle::setmask()
{
  return INITIAL_INTEGRATE;
}

/* ----------------------------------------------------------------------
   simulation time now; during initial_integrate ntimestep is already n+1
------------------------------------------------------------------------- */

double FixWavePaddle::elapsed_time() const
{
  return update->atime + static_cast<double>(update->ntimestep - update->atimestep) * update->dt;
}

double FixWavePaddle::position(double t) const
{
  const double tau = t - tstart;
  if (tau <= 0.0) return x0;
  return x0 + amplitude * (1.0 - std::exp(lambda * tau)) * std::sin(omega * tau);
}

double FixWavePaddle::velocity(double t) const
{
  const double tau = t - tstart;
  if (tau <= 0.0) return 0.0;
  const double e = std::exp(lambda * tau);
  return amplitude * ((1.0 - e) * omega * std::cos(omega * tau) - lambda * e * std::sin(omega * tau));
}

/* ----------------------------------------------------------------------
   put the group on the law at time t: x, v and vest (if the atom style has it)
------------------------------------------------------------------------- */

void FixWavePaddle::apply(double t)
{
  const double xp = position(t);
  const double vp = velocity(t);
  double **x = atom->x;
  double **v = atom->v;
  double **vest = atom->vest_flag ? atom->vest : nullptr;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    x[i][0] = xp + xoff[i];
    v[i][0] = vp;
    v[i][1] = 0.0;
    v[i][2] = 0.0;
    if (vest) {
      vest[i][0] = vp;
      vest[i][1] = 0.0;
      vest[i][2] = 0.0;
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixWavePaddle::init()
{
  // velocities (and vest) must be right for the first force evaluation of a run;
  // init() runs before setup() builds the ghost atoms, so ghosts inherit them
  apply(elapsed_time());
}

void FixWavePaddle::initial_integrate(int /*vflag*/)
{
  apply(elapsed_time());
}

/* ---------------------------------------------------------------------- */

double FixWavePaddle::compute_vector(int n)
{
  const double t = elapsed_time();
  return (n == 0) ? position(t) : velocity(t);
}

/* ---------------------------------------------------------------------- */

void FixWavePaddle::grow_arrays(int nmax)
{
  memory->grow(xoff, nmax, "wave/paddle:xoff");
}

void FixWavePaddle::copy_arrays(int i, int j, int /*delflag*/)
{
  xoff[j] = xoff[i];
}

void FixWavePaddle::set_arrays(int i)
{
  // an atom created later (e.g. create_atoms) joins the paddle where it is
  xoff[i] = (atom->mask[i] & groupbit) ? atom->x[i][0] - position(elapsed_time()) : 0.0;
}

int FixWavePaddle::pack_exchange(int i, double *buf)
{
  buf[0] = xoff[i];
  return 1;
}

int FixWavePaddle::unpack_exchange(int nlocal, double *buf)
{
  xoff[nlocal] = buf[0];
  return 1;
}

double FixWavePaddle::memory_usage()
{
  return static_cast<double>(atom->nmax) * sizeof(double);
}
