/* -*- c++ -*- ----------------------------------------------------------
   fix wave/paddle: rigid piston wavemaker, eq. (6) of Viccione et al. or
   a displacement table (time series) interpolated by a clamped cubic spline
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wave/paddle,FixWavePaddle);
// clang-format on
#else

#ifndef SEAWALL_FIX_WAVE_PADDLE_H
#define SEAWALL_FIX_WAVE_PADDLE_H

#include "fix.h"
#include "paddle_spline.h"

#include <string>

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
  void write_restart(FILE *) override;
  void restart(char *) override;

  // the law (or the table's spline) and its exact derivative at simulation time t [s]
  double position(double t) const;
  double velocity(double t) const;

 private:
  double x0, amplitude, lambda, omega, tstart;
  double *xoff;    // per-atom x offset from the paddle position, fixed at creation

  // table form: the displacement from x0 [m] and the target elevation [m] (a third column)
  // at times from start [s]; empty for the eq. (6) form
  std::string table_file;
  PaddleSpline table, target;

  // absorb: fluid group, depth h [m], g [m/s^2], band width [m], the face's offset from the
  // paddle position [m], the two bands' rest volumes [m^2], the integral of u_c [m], the
  // drift's time constant [s] (0: off) of the pull back to the table and of the running mean
  // of eta_m - eta_t [m] taken out of the correction, and the last measured and target
  // elevations [m] and correction [m/s]
  int absorb, fluid_groupbit;
  double depth, gravity, band, face_offset, vrest[2], drift, drift_time, err_mean, eta_meas,
      eta_tgt, ucorr;

  double elapsed_time() const;
  void apply(double t);
  void band_volumes(double xface, double *vol) const;
  void absorption(double t, bool advance);
};

}    // namespace LAMMPS_NS

#endif
#endif
