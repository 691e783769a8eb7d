/* -*- c++ -*- ----------------------------------------------------------
   fix wave/damping: a passive wave-damping zone (DualSPHysics' damping
   zone, written as a force)
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wave/damping,FixWaveDamping);
// clang-format on
#else

#ifndef SEAWALL_FIX_WAVE_DAMPING_H
#define SEAWALL_FIX_WAVE_DAMPING_H

#include "fix.h"

namespace LAMMPS_NS {

class FixWaveDamping : public Fix {
 public:
  FixWaveDamping(class LAMMPS *, int, char **);
  int setmask() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;

 private:
  double xlo, xhi, rate, len;
  double local_acc[2];     // power taken out of the fluid, atoms in the zone, on this rank
  double global_acc[2];    // the same summed over ranks
  int reduced;             // 1 if global_acc matches the current local_acc
  void reduce();
};

}    // namespace LAMMPS_NS

#endif
#endif
