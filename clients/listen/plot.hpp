// imupos-listen --svg: the trajectories it received, top and side view, with the truth if given.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "imupos/csv/csv.hpp"
#include "listen/store.hpp"

namespace imupos::listen {

// One device: the evaluation's trajectory plot (with the truth); several: one line per device.
std::string Plot(const std::map<std::string, Device>& devices,
                 const std::vector<csv::TrajRow>& truth);

}  // namespace imupos::listen
