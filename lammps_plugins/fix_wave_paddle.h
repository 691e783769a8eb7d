/* -*- c++ -*- ----------------------------------------------------------
   fix wave/paddle: rigid piston wavemaker, eq. (6) of Viccione et al.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wave/paddle,FixWavePaddle);
// clang-format on
#else

#ifndef SEAWALL_FIX_WAVE_PADDLE_H
#define SEAWALL_FIX_WAVE_PADDLE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixWavePaddle : public Fix {
 public:
  FixWavePaddle(class LAMMPS *, int, char **);
  ~FixWavePaddle() override;
  int setmask() override;
  void init() override;
  void initial_integrate(int) override;
  double compute_vector(int) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  double memory_usage() override;

  // the law and its exact derivative at simulation time t [s]
  double position(double t) const;
  double velocity(double t) const;

 private:
  double x0, amplitude, lambda, omega, tstart;
  double *xoff;    // per-atom x offset from the paddle position, fixed at creation

  double elapsed_time() const;
  void apply(double t);
};

}    // namespace LAMMPS_NS

#endif
#endif
