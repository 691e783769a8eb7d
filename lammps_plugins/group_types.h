/* -*- c++ -*- ----------------------------------------------------------
   Shared set-up checks of the seawall fixes that act between a fluid group
   and a boundary group through a fix neighbor list.
------------------------------------------------------------------------- */

#ifndef SEAWALL_GROUP_TYPES_H
#define SEAWALL_GROUP_TYPES_H

#include "lmptype.h"

#include <utility>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
}

namespace Seawall {

struct GroupTypes {
  std::vector<int> fluid;       // [ntypes + 1]: 1 if an atom of that type is in the fluid group
  std::vector<int> boundary;    // the same for the boundary group (over all ranks)
  LAMMPS_NS::bigint in_both;    // atoms in both groups (all ranks)
};

// the atom types of two groups, over all ranks (collective: every rank calls it)
GroupTypes group_types(LAMMPS_NS::LAMMPS *lmp, int fluid_bit, int boundary_bit);

// A fix's neighbor list holds only type pairs that the pair style gives a cutoff. The first
// (fluid type, boundary type) whose pair cutoff is shorter than range (1 - rel_tol), or
// {0, 0} if every pair covers it.
std::pair<int, int> short_type_pair(LAMMPS_NS::LAMMPS *lmp, const GroupTypes &types, double range,
                                    double rel_tol = 0.0);

}    // namespace Seawall

#endif
