#include "imupos/sim/truth_rows.hpp"

#include "imupos/core/conventions.hpp"

namespace imupos::sim {

csv::TrajRow TruthRow(std::int64_t t_ns, const TruthState& truth) {
  csv::TrajRow row;
  row.t_s = core::NsToS(t_ns);
  row.p_nav_m = truth.p_nav_m;
  row.v_nav_m_s = truth.v_nav_m_s;
  row.q_nav_body = truth.q_nav_body;
  row.still = truth.still;
  return row;
}

std::vector<csv::TrajRow> TruthRows(const SimulatedRun& run) {
  std::vector<csv::TrajRow> rows;
  rows.reserve(run.samples.size());
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    rows.push_back(TruthRow(run.samples[i].t_ns, run.truth[i]));
  }
  return rows;
}

}  // namespace imupos::sim
