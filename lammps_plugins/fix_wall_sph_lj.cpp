/* ----------------------------------------------------------------------
   fix wall/sph/lj

   Boundary particles (group B) repel fluid particles (the fix group) with
   the Lennard-Jones-like force of Viccione et al. eq. (5), written as in
   Monaghan (1994, J. Comput. Phys. 110), the reference the paper takes
   D, p1, p2 from:

     F_ik = m_i D [(r0/r)^p1 - (r0/r)^p2] r_ik / r^2   for r < r0, else 0

   D [length^2/time^2] (Monaghan: D ~ 5 g H), p1 > p2 > 0, r0 [length].
   The force on a fluid particle is its mass times the bracket, so heavy
   and light fluids are held alike. The pairs come from a half neighbor
   list (a copy of the pair style's: no list of its own to build) and the
   force is added before the reverse communication (pre_reverse), so a
   force put on a ghost fluid atom reaches its owner with the pair forces.
   Boundary atoms feel no force (they are fixed or moved by a prescribed
   law); the force the fluid exerts on the boundary group is tallied as a
   global vector.

   Energy: phi(r) = m_i D [((r0/r)^p1 - 1)/p1 - ((r0/r)^p2 - 1)/p2],
   zero at r0, so F = -dphi/dr along r_ik.
------------------------------------------------------------------------- */

#include "fix_wall_sph_lj.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "group_types.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixWallSPHLJ::FixWallSPHLJ(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), bgroup_id(nullptr), list(nullptr), npairs(0), maxpairs(0),
    pair_i(nullptr), pair_j(nullptr), cached_ncalls(-1), cached_lastcall(-1), cache_stale(1)
{
  if (narg != 8)
    error->all(FLERR, "Fix {} needs 5 arguments: boundary-group D [length^2/time^2] p1 p2 "
               "r0 [length]; got {}", style, narg - 3);

  const int jgroup = group->find(arg[3]);
  if (jgroup < 0) error->all(FLERR, "Fix {}: boundary group {} does not exist", style, arg[3]);
  if (jgroup == igroup)
    error->all(FLERR, "Fix {}: boundary group {} must differ from the fluid group", style, arg[3]);
  bgroup_id = utils::strdup(arg[3]);
  bgroup = jgroup;
  bgroupbit = group->bitmask[jgroup];

  D = utils::numeric(FLERR, arg[4], false, lmp);
  p1 = utils::numeric(FLERR, arg[5], false, lmp);
  p2 = utils::numeric(FLERR, arg[6], false, lmp);
  r0 = utils::numeric(FLERR, arg[7], false, lmp);

  if (D <= 0.0) error->all(FLERR, "Fix {} strength D = {} must be > 0", style, arg[4]);
  if (p2 <= 0.0) error->all(FLERR, "Fix {} exponent p2 = {} must be > 0", style, arg[6]);
  if (p1 <= p2)
    error->all(FLERR, "Fix {} exponents need p1 > p2 > 0 for a repulsive wall; got p1 = {}, p2 = {}",
               style, arg[5], arg[6]);
  if (r0 <= 0.0) error->all(FLERR, "Fix {} range r0 = {} must be > 0", style, arg[7]);
  r0sq = r0 * r0;

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 4;
  global_freq = 1;
  extscalar = 1;
  extvector = 1;
  energy_global_flag = 1;
  // global virial only: a pair whose fluid atom is a ghost here is tallied on this rank,
  // and fix per-atom virials are not reverse-communicated
  virial_global_flag = 1;
  respa_level_support = 0;
  dynamic_group_allow = 1;

  for (int k = 0; k < 5; k++) local_acc[k] = global_acc[k] = 0.0;
  reduced = 1;
}

/* ---------------------------------------------------------------------- */

FixWallSPHLJ::~FixWallSPHLJ()
{
  delete[] bgroup_id;
  memory->destroy(pair_i);
  memory->destroy(pair_j);
}

/* ---------------------------------------------------------------------- */

int FixWallSPHLJ::setmask()
{
  int mask = 0;
  mask |= PRE_REVERSE;
  mask |= MIN_PRE_REVERSE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixWallSPHLJ::init()
{
  const int jgroup = group->find(bgroup_id);
  if (jgroup < 0) error->all(FLERR, "Fix {}: boundary group {} no longer exists", style, bgroup_id);
  bgroup = jgroup;
  bgroupbit = group->bitmask[jgroup];

  if (!force->pair)
    error->all(FLERR, "Fix {} needs a pair style with a cutoff >= r0 = {} between fluid and "
               "boundary types (e.g. pair_style hybrid/overlay ... zero), so that the neighbor "
               "list holds those pairs", style, r0);

  // an atom in both groups is an input error
  const Seawall::GroupTypes types = Seawall::group_types(lmp, groupbit, bgroupbit);
  if (types.in_both)
    error->all(FLERR, "Fix {}: {} atoms are in both the fluid group {} and the boundary group {}",
               style, types.in_both, group->names[igroup], bgroup_id);

  // the fix's neighbor list only holds type pairs the pair style gives a cutoff:
  // every fluid-boundary type pair must reach r0, or pairs would be missed silently
  const auto [it, jt] = Seawall::short_type_pair(lmp, types, r0);
  if (it)
    error->all(FLERR, "Fix {} range r0 = {} exceeds the pair cutoff {} between fluid type {} "
               "and boundary type {}: give that type pair a cutoff >= r0 (e.g. pair_style "
               "hybrid/overlay with zero)", style, r0, std::sqrt(force->pair->cutsq[it][jt]), it,
               jt);

  // a half list like the pair style's is a copy of it, not a second build
  neighbor->add_request(this);
}

void FixWallSPHLJ::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

/* ---------------------------------------------------------------------- */

void FixWallSPHLJ::setup_pre_reverse(int eflag, int vflag)
{
  cache_stale = 1;    // setup rebuilt the lists (atoms may have been sorted or migrated)
  pre_reverse(eflag, vflag);
}

/* ----------------------------------------------------------------------
   collect the fluid / boundary pairs of the half list within r0 + skin,
   stored fluid atom first
------------------------------------------------------------------------- */

void FixWallSPHLJ::cache_pairs()
{
  double **x = atom->x;
  int *mask = atom->mask;
  const double rc = r0 + neighbor->skin;
  const double rcsq = rc * rc;
  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  npairs = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int ifluid = mask[i] & groupbit, ibound = mask[i] & bgroupbit;
    if (!ifluid && !ibound) continue;
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      int a, b;    // fluid, boundary
      if (ifluid && (mask[j] & bgroupbit)) {
        a = i;
        b = j;
      } else if (ibound && (mask[j] & groupbit)) {
        a = j;
        b = i;
      } else
        continue;
      const double delx = x[a][0] - x[b][0];
      const double dely = x[a][1] - x[b][1];
      const double delz = x[a][2] - x[b][2];
      if (delx * delx + dely * dely + delz * delz >= rcsq) continue;
      if (npairs == maxpairs) {
        maxpairs = maxpairs ? 2 * maxpairs : 1024;
        memory->grow(pair_i, maxpairs, "wall/sph/lj:pair_i");
        memory->grow(pair_j, maxpairs, "wall/sph/lj:pair_j");
      }
      pair_i[npairs] = a;
      pair_j[npairs] = b;
      npairs++;
    }
  }
  cached_ncalls = neighbor->ncalls;
  cached_lastcall = neighbor->lastcall;
  cache_stale = 0;
}

void FixWallSPHLJ::min_pre_reverse(int eflag, int vflag)
{
  pre_reverse(eflag, vflag);
}

/* ---------------------------------------------------------------------- */

void FixWallSPHLJ::pre_reverse(int /*eflag*/, int vflag)
{
  double **x = atom->x;
  double **f = atom->f;
  int *type = atom->type;
  double *mass = atom->mass;
  double *rmass = atom->rmass;
  const int nlocal = atom->nlocal;
  // newton_pair on: each pair is in one rank's half list, a force on a ghost fluid atom is
  // sent to its owner by the reverse communication that follows; off: a pair with a ghost
  // is on both ranks' lists and only the owner of the fluid atom acts on it
  const int newton_pair = force->newton_pair;

  v_init(vflag);
  for (int k = 0; k < 5; k++) local_acc[k] = 0.0;
  reduced = 0;

  // a dynamic fluid group may change membership between list builds: no caching then
  if (cache_stale || group->dynamic[igroup] || group->dynamic[bgroup] ||
      neighbor->ncalls != cached_ncalls ||
      neighbor->lastcall != cached_lastcall)
    cache_pairs();

  int ncoincident = 0;
  for (int n = 0; n < npairs; n++) {
    const int i = pair_i[n];
    const int j = pair_j[n];
    if (!newton_pair && i >= nlocal) continue;
    const double mi = rmass ? rmass[i] : mass[type[i]];
    const double delx = x[i][0] - x[j][0];
    const double dely = x[i][1] - x[j][1];
    const double delz = x[i][2] - x[j][2];
    const double rsq = delx * delx + dely * dely + delz * delz;
    if (rsq >= r0sq) continue;
    if (rsq == 0.0) {
      ncoincident++;
      continue;
    }
    const double ratio = r0 / std::sqrt(rsq);
    const double a1 = std::pow(ratio, p1);
    const double a2 = std::pow(ratio, p2);
    const double fpair = mi * D * (a1 - a2) / rsq;    // times r_ik gives the force on i
    const double fx = delx * fpair, fy = dely * fpair, fz = delz * fpair;
    f[i][0] += fx;
    f[i][1] += fy;
    f[i][2] += fz;

    local_acc[0] += mi * D * ((a1 - 1.0) / p1 - (a2 - 1.0) / p2);
    local_acc[1] -= fx;
    local_acc[2] -= fy;
    local_acc[3] -= fz;
    local_acc[4] += 1.0;

    if (vflag_global) {
      virial[0] += delx * fx;
      virial[1] += dely * fy;
      virial[2] += delz * fz;
      virial[3] += delx * fy;
      virial[4] += delx * fz;
      virial[5] += dely * fz;
    }
  }

  // per-particle problems are reported once, after the loop (error->one: no collective
  // call every step just for a check that almost never fires)
  if (ncoincident)
    error->one(FLERR, "Fix {}: {} fluid-boundary pairs at zero distance on step {}: the force "
               "is singular there (overlapping particles in the input?)", style, ncoincident,
               update->ntimestep);
}

/* ---------------------------------------------------------------------- */

double FixWallSPHLJ::compute_scalar()
{
  if (!reduced) {
    MPI_Allreduce(local_acc, global_acc, 5, MPI_DOUBLE, MPI_SUM, world);
    reduced = 1;
  }
  return global_acc[0];
}

double FixWallSPHLJ::compute_vector(int n)
{
  if (!reduced) {
    MPI_Allreduce(local_acc, global_acc, 5, MPI_DOUBLE, MPI_SUM, world);
    reduced = 1;
  }
  return global_acc[n + 1];
}
