/* ----------------------------------------------------------------------
   fix wave/damping

   A passive damping zone for the end of a wave flume: the atoms of the
   group with xlo <= x <= xhi feel

     F_i = -m_i rate s^2 v_i,   s = (x_i - xlo) / (xhi - xlo),

   so the damping rises from 0 at xlo to `rate` [1/time] at xhi. This is
   DualSPHysics' damping zone (its quadratic ramp and redumax), written as
   a force instead of a velocity reduction, so that any integrator takes it
   and a restart carries no state. It is what `fix addforce` with atom-style
   variables on a block region computes, at the cost of one comparison per
   atom outside the zone instead of a variable evaluation over the group.
------------------------------------------------------------------------- */

#include "fix_wave_damping.h"

#include "atom.h"
#include "error.h"
#include "utils.h"

#include <mpi.h>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixWaveDamping::FixWaveDamping(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), reduced(1)
{
  if (narg != 6)
    error->all(FLERR, "Fix {} needs 3 arguments: xlo [length] xhi [length] rate [1/time]; got {}",
               style, narg - 3);

  xlo = utils::numeric(FLERR, arg[3], false, lmp);
  xhi = utils::numeric(FLERR, arg[4], false, lmp);
  rate = utils::numeric(FLERR, arg[5], false, lmp);
  if (!(xhi > xlo))
    error->all(FLERR, "Fix {} zone xlo = {} to xhi = {}: xhi must be > xlo", style, arg[3], arg[4]);
  if (!(rate > 0.0)) error->all(FLERR, "Fix {} rate = {} must be > 0 (1/time)", style, arg[5]);
  len = xhi - xlo;

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 1;
  global_freq = 1;
  extscalar = 1;
  extvector = 1;
  respa_level_support = 0;
  dynamic_group_allow = 1;

  local_acc[0] = local_acc[1] = global_acc[0] = global_acc[1] = 0.0;
}

/* ---------------------------------------------------------------------- */

int FixWaveDamping::setmask()
{
  int mask = 0;
  mask |= POST_FORCE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixWaveDamping::setup(int vflag)
{
  post_force(vflag);
}

/* ---------------------------------------------------------------------- */

void FixWaveDamping::post_force(int /*vflag*/)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int nlocal = atom->nlocal;

  double power = 0.0, count = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (x[i][0] < xlo || x[i][0] > xhi) continue;
    const double s = (x[i][0] - xlo) / len;
    const double m = rmass ? rmass[i] : mass[type[i]];
    // the order of fix addforce's -mass*rate*s^2*v, so both give the same numbers
    const double c = -m * rate * (s * s);
    const double fx = c * v[i][0], fy = c * v[i][1], fz = c * v[i][2];
    f[i][0] += fx;
    f[i][1] += fy;
    f[i][2] += fz;
    power -= fx * v[i][0] + fy * v[i][1] + fz * v[i][2];
    count += 1.0;
  }
  local_acc[0] = power;
  local_acc[1] = count;
  reduced = 0;
}

/* ---------------------------------------------------------------------- */

void FixWaveDamping::reduce()
{
  if (reduced) return;
  MPI_Allreduce(local_acc, global_acc, 2, MPI_DOUBLE, MPI_SUM, world);
  reduced = 1;
}

/* ----------------------------------------------------------------------
   power the zone takes out of the fluid (energy/time, >= 0)
------------------------------------------------------------------------- */

double FixWaveDamping::compute_scalar()
{
  reduce();
  return global_acc[0];
}

/* ----------------------------------------------------------------------
   number of atoms in the zone
------------------------------------------------------------------------- */

double FixWaveDamping::compute_vector(int /*n*/)
{
  reduce();
  return global_acc[1];
}
