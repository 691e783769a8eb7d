/* -*- c++ -*- ----------------------------------------------------------
   fix sph/integrate: WCSPH time integration with density, velocity and
   position consistent at the force call (schemes pc, symplectic, verlet)
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(sph/integrate,FixSPHIntegrate);
// clang-format on
#else

#ifndef SEAWALL_FIX_SPH_INTEGRATE_H
#define SEAWALL_FIX_SPH_INTEGRATE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixSPHIntegrate : public Fix {
 public:
  enum { PC, SYMPLECTIC, VERLET };

  FixSPHIntegrate(class LAMMPS *, int, char **);
  ~FixSPHIntegrate() override;
  int setmask() override;
  void init() override;
  void setup_pre_force(int) override;
  void pre_force(int) override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void end_of_step() override;
  void reset_dt() override;
  double compute_scalar() override;

  void write_restart(FILE *) override;
  void restart(char *) override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  double memory_usage() override;

  static constexpr int NSTATE = 4;

 private:
  int scheme;
  int euler_every;    // verlet: one Euler step every N steps
  double cfl;         // > 0: adaptive dt of the DualSPHysics form
  double dtv, dtf;

  // per-atom state, NSTATE values:
  //   pc:         rho^n, drho^n, rho seen by the last force call, -
  //   symplectic: v^n (3), rho^n (the start of the current two-step cycle)
  //   verlet:     v^(n-1) (3), rho^(n-1)
  double **state;
  bigint nstep;    // steps integrated since the fix was defined (kept in restart files)
  int started;     // 1 once the state holds a step (or came from a restart file)

  // adaptive dt
  class Pair *wcsph;
  int *want_viscmax;
  double *viscmax;
  double hmax, c0max;

  void compute_cfl_dt();
};

}    // namespace LAMMPS_NS

#endif
#endif
