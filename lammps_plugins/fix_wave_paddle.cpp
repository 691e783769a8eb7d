/* ----------------------------------------------------------------------
   fix wave/paddle

   Moves a group rigidly along x as a piston wavemaker with the damped
   sinusoid of Viccione et al. eq. (6):

     x_p(t) = x0 + A [1 - exp(lambda tau)] sin(omega tau),  tau = t - tstart

   and sets v and vest (read by pair sph/taitwater) to its exact derivative

     v_p(t) = A [(1 - e^{lambda tau}) omega cos(omega tau)
                 - lambda e^{lambda tau} sin(omega tau)].

   The paper's eq. (7) drops the factor A on the second term; we keep it.

   The table form (fix ID group wave/paddle x0 table FILE) reads the
   displacement from x0 at times from start from a two-column file and
   interpolates it with a clamped cubic spline (zero slope at the first and
   the last knot): x and v = dx/dt come from the same piecewise cubic, v and
   the acceleration are continuous, also into the holds before the first and
   after the last knot (paddle_spline.cpp).

   Keyword absorb (table form with a third column, the target elevation at
   the paddle): first-order active absorption in the shallow-water form of
   Schaffer & Klopman (2000), as DualSPHysics' AWAS: the paddle velocity
   gains u_c = -sqrt(g/h) (eta_m - eta_t), eta_m the elevation at the paddle
   face, extrapolated from the fluid volume of two bands in front of it, and
   its position the integral of u_c (kept in the restart file).

   t is the true elapsed simulation time (update->atime based), so the law
   stays exact under fix dt/reset and continues across read_restart.
------------------------------------------------------------------------- */

#include "fix_wave_paddle.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "group.h"
#include "memory.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixWavePaddle::FixWavePaddle(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), xoff(nullptr), absorb(0), fluid_groupbit(0), depth(0.0), gravity(0.0),
    band(0.0), face_offset(0.0), vrest{0.0, 0.0}, drift(0.0), drift_time(0.0), err_mean(0.0), eta_meas(0.0),
    eta_tgt(0.0), ucorr(0.0)
{
  int iarg;
  if (narg >= 5 && strcmp(arg[4], "table") == 0) {
    if (narg < 6)
      error->all(FLERR, "Fix {} table needs a file name: x0 [length] table FILE", style);
    x0 = utils::numeric(FLERR, arg[3], false, lmp);
    amplitude = lambda = omega = 0.0;
    table_file = arg[5];
    const auto cols = read_paddle_table(lmp, style, table_file);
    table = PaddleSpline(cols[0], cols[1]);
    if (cols.size() > 2) target = PaddleSpline(cols[0], cols[2]);
    iarg = 6;
  } else {
    if (narg < 7)
      error->all(FLERR, "Fix {} needs 4 arguments: x0 [length] A [length] lambda [1/time] "
                 "omega [rad/time]; got {}", style, narg - 3);

    x0 = utils::numeric(FLERR, arg[3], false, lmp);
    amplitude = utils::numeric(FLERR, arg[4], false, lmp);
    lambda = utils::numeric(FLERR, arg[5], false, lmp);
    omega = utils::numeric(FLERR, arg[6], false, lmp);

    if (amplitude < 0.0) error->all(FLERR, "Fix {} amplitude A = {} must be >= 0", style, arg[4]);
    if (lambda > 0.0)
      error->all(FLERR, "Fix {} damping lambda = {} must be <= 0 (a growing exponential "
                 "would never settle)", style, arg[5]);
    if (omega < 0.0) error->all(FLERR, "Fix {} omega = {} must be >= 0", style, arg[6]);
    iarg = 7;
  }
  tstart = 0.0;

  while (iarg < narg) {
    if (strcmp(arg[iarg], "start") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix {} keyword start needs a time value", style);
      tstart = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else if (strcmp(arg[iarg], "absorb") == 0) {
      if (iarg + 5 > narg)
        error->all(FLERR, "Fix {} keyword absorb needs 4 values: fluid-group h [length] g "
                   "[length/time^2] width [length]", style);
      const int jgroup = group->find(arg[iarg + 1]);
      if (jgroup < 0)
        error->all(FLERR, "Fix {} absorb: fluid group {} does not exist", style, arg[iarg + 1]);
      fluid_groupbit = group->bitmask[jgroup];
      depth = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      gravity = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
      band = utils::numeric(FLERR, arg[iarg + 4], false, lmp);
      if (depth <= 0.0) error->all(FLERR, "Fix {} absorb: depth h = {} must be > 0", style, arg[iarg + 2]);
      if (gravity <= 0.0) error->all(FLERR, "Fix {} absorb: g = {} must be > 0", style, arg[iarg + 3]);
      if (band <= 0.0) error->all(FLERR, "Fix {} absorb: width = {} must be > 0", style, arg[iarg + 4]);
      absorb = 1;
      iarg += 5;
    } else if (strcmp(arg[iarg], "drift") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR, "Fix {} keyword drift needs a time constant [time]", style);
      drift_time = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (drift_time <= 0.0)
        error->all(FLERR, "Fix {} drift: time constant = {} must be > 0", style, arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "Fix {}: unknown keyword {}", style, arg[iarg]);
    }
  }
  if (drift_time > 0.0 && !absorb)
    error->all(FLERR, "Fix {} drift corrects the absorption's drift: it needs absorb", style);
  if (absorb && target.empty())
    error->all(FLERR, "Fix {} absorb needs the table form with a third column, the target "
               "elevation at the paddle{}", style,
               table.empty() ? "" : fmt::format(" ({} has 2)", table_file));

  time_integrate = 1;    // LAMMPS then warns if another integrator also moves these atoms
  vector_flag = 1;
  size_vector = absorb ? 5 : 2;
  restart_global = absorb;    // the absorption's integral of u_c and the band's rest volume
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

  if (absorb) {
    // the face is the group's front (largest offset); the band's fluid volume now is the rest
    // volume (a restart replaces it by the original run's, see restart())
    double front = -std::numeric_limits<double>::max();
    for (int i = 0; i < atom->nlocal; i++)
      if (mask[i] & groupbit) front = std::max(front, xoff[i]);
    MPI_Allreduce(&front, &face_offset, 1, MPI_DOUBLE, MPI_MAX, world);
    if (face_offset == -std::numeric_limits<double>::max())
      error->all(FLERR, "Fix {} absorb: the paddle group {} has no atoms", style, group->names[igroup]);
    band_volumes(xp + face_offset, vrest);
  }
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
  if (!table.empty()) return x0 + table.value(tau) + drift;
  if (tau <= 0.0) return x0;
  return x0 + amplitude * (1.0 - std::exp(lambda * tau)) * std::sin(omega * tau);
}

double FixWavePaddle::velocity(double t) const
{
  const double tau = t - tstart;
  if (!table.empty()) return table.slope(tau) + ucorr;
  if (tau <= 0.0) return 0.0;
  const double e = std::exp(lambda * tau);
  return amplitude * ((1.0 - e) * omega * std::cos(omega * tau) - lambda * e * std::sin(omega * tau));
}

/* ----------------------------------------------------------------------
   fluid volume per unit depth [area] (mass / rho per atom) of the fluid group
   in the two bands before the face, summed over all ranks: the first band
   [0, w] and the second [w, 2w] of distance s = x - xface, their edges away
   from the face soft (a linear ramp over edge_frac w), so that an atom moving
   across an edge changes the volumes continuously instead of by a jump of
   its whole volume; the two weights add up to the full band [0, 2w]
------------------------------------------------------------------------- */

static constexpr double edge_frac = 0.25;

static double soft_step(double s, double a, double edge)
{
  return std::min(1.0, std::max(0.0, (a + 0.5 * edge - s) / edge));
}

void FixWavePaddle::band_volumes(double xface, double *vol) const
{
  double **x = atom->x;
  int *mask = atom->mask;
  int *type = atom->type;
  double *rho = atom->rho;
  const double edge = edge_frac * band;
  const double reach = 2.0 * band + 0.5 * edge;
  double local[2] = {0.0, 0.0};
  for (int i = 0; i < atom->nlocal; i++) {
    const double s = x[i][0] - xface;
    if (!(mask[i] & fluid_groupbit) || s <= 0.0 || s >= reach) continue;
    const double m = atom->rmass_flag ? atom->rmass[i] : atom->mass[type[i]];
    const double near = soft_step(s, band, edge);
    local[0] += m / rho[i] * near;
    local[1] += m / rho[i] * (soft_step(s, 2.0 * band, edge) - near);
  }
  MPI_Allreduce(local, vol, 2, MPI_DOUBLE, MPI_SUM, world);
}

/* ----------------------------------------------------------------------
   absorption at time t: the elevations of the two bands in front of the face
   where it is now, eta_k = (V_k - V_k,rest) / w, stand at their centroids
   c1 = w/2 + edge^2 / (24 w) and c2 = 3w/2; eta_m is their linear
   extrapolation to the face (a single band's elevation is that of a point w/2
   out: a phase error of k w/2 that reflects waves); the correction
   u_c = -sqrt(g/h) (eta_m - eta_t(t)); with keyword drift T the running mean of
   eta_m - eta_t over T is taken out of it and the offset pulled back, - offset / T;
   with advance (a time step) the paddle's position gains u_c dt
------------------------------------------------------------------------- */

void FixWavePaddle::absorption(double t, bool advance)
{
  const double face = position(t - (advance ? update->dt : 0.0)) + face_offset;
  double vol[2];
  band_volumes(face, vol);
  const double eta1 = (vol[0] - vrest[0]) / band;
  const double eta2 = (vol[1] - vrest[1]) / band;
  const double edge = edge_frac * band;
  const double c1 = 0.5 * band + edge * edge / (24.0 * band);
  const double c2 = 1.5 * band;
  eta_meas = eta1 - c1 * (eta2 - eta1) / (c2 - c1);
  eta_tgt = target.value(t - tstart);
  const double err = eta_meas - eta_tgt;
  // drift: the absorption ignores what is slower than T. A steady error (the bands read a
  // mean level near the face that differs from the rest one) would otherwise hold the
  // paddle at an offset of -sqrt(g/h) T times it, and the flume's level with it; the pull
  // takes back what the running mean leaves
  ucorr = -std::sqrt(gravity / depth) * (err - err_mean);
  if (drift_time > 0.0) ucorr -= drift / drift_time;
  if (advance) {
    drift += ucorr * update->dt;
    if (drift_time > 0.0) err_mean += (err - err_mean) * update->dt / drift_time;
  }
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
  if (absorb && !atom->rho_flag)
    error->all(FLERR, "Fix {} absorb needs an atom style with density (atom_style sph)", style);
  // velocities (and vest) must be right for the first force evaluation of a run;
  // init() runs before setup() builds the ghost atoms, so ghosts inherit them
  if (absorb) absorption(elapsed_time(), false);
  apply(elapsed_time());
}

void FixWavePaddle::initial_integrate(int /*vflag*/)
{
  if (absorb) absorption(elapsed_time(), true);
  apply(elapsed_time());
}

/* ----------------------------------------------------------------------
   absorb: the integral of u_c [length], the bands' rest volumes [area] and the running
   mean of eta_m - eta_t [length], after a NaN that marks this layout (a restart of an
   earlier build starts with the integral, finite, and has no running mean)
------------------------------------------------------------------------- */

void FixWavePaddle::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  const double list[5] = {std::numeric_limits<double>::quiet_NaN(), drift, vrest[0], vrest[1],
                          err_mean};
  const int size = sizeof(list);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 5, fp);
}

void FixWavePaddle::restart(char *buf)
{
  if (!absorb) return;
  auto *list = reinterpret_cast<double *>(buf);
  const bool with_mean = std::isnan(list[0]);
  if (with_mean) list++;
  // the offsets were taken against the position without the integral: move them by it
  const double d = list[0];
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) xoff[i] -= d;
  face_offset -= d;
  drift = d;
  vrest[0] = list[1];
  vrest[1] = list[2];
  err_mean = with_mean ? list[3] : 0.0;
}

/* ---------------------------------------------------------------------- */

double FixWavePaddle::compute_vector(int n)
{
  const double t = elapsed_time();
  switch (n) {
    case 0: return position(t);
    case 1: return velocity(t);
    case 2: return eta_meas;
    case 3: return eta_tgt;
    default: return drift;
  }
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
  return static_cast<double>(atom->nmax + 6 * (table.size() + target.size())) * sizeof(double);
}
