/* -*- c++ -*- ----------------------------------------------------------
   fix wall/sph/lj: Lennard-Jones-like repulsive boundary particles,
   eq. (5) of Viccione et al. in the form of Monaghan (1994)
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wall/sph/lj,FixWallSPHLJ);
// clang-format on
#else

#ifndef SEAWALL_FIX_WALL_SPH_LJ_H
#define SEAWALL_FIX_WALL_SPH_LJ_H

#include "fix.h"

namespace LAMMPS_NS {

class FixWallSPHLJ : public Fix {
 public:
  FixWallSPHLJ(class LAMMPS *, int, char **);
  ~FixWallSPHLJ() override;
  int setmask() override;
  void init() override;
  void init_list(int, class NeighList *) override;
  void setup_pre_reverse(int, int) override;
  void pre_reverse(int, int) override;
  void min_pre_reverse(int, int) override;
  double compute_scalar() override;
  double compute_vector(int) override;

 private:
  char *bgroup_id;
  int bgroup, bgroupbit;
  double D, p1, p2, r0, r0sq;
  class NeighList *list;

  // fluid-boundary pairs within r0 + skin, cached at each neighbor list build: between
  // builds only these pairs can come within r0, so the per-step loop skips fluid-fluid pairs
  int npairs, maxpairs;
  int *pair_i, *pair_j;
  bigint cached_ncalls, cached_lastcall;
  int cache_stale;
  void cache_pairs();

  double local_acc[5];     // energy, force on boundary (x,y,z), pair count on this rank
  double global_acc[5];    // the same summed over ranks
  int reduced;             // 1 if global_acc matches the current local_acc
};

}    // namespace LAMMPS_NS

#endif
#endif
