#include "core/learning/design_metadata.hpp"

#include "core/control/structured_gain.hpp"
#include "core/io/file_fingerprint.hpp"

namespace wadc {

nlohmann::json DesignMetadata(const TrainingScenario& s, const Eigen::MatrixXd& pattern,
                              double wall_s, long resumed_from) {
  return {{"design", s.design},
          {"scenario", s.file},
          {"case", s.case_file},
          {"case_fnv1a64", FileFnv1a64({s.case_file})},
          {"risk_constrained", s.risk_constrained},
          {"c", s.tolerance_c},
          {"seed", s.sgdmax.seed},
          {"free_entries", FreeEntries(pattern)},
          {"rows", pattern.rows()},
          {"statistics",
           {{"follow", s.statistics_offline ? "offline" : "gain"},
            {"max_delay_s", s.statistics_max_delay_s},
            {"loss", s.statistics_loss},
            {"channel_draws", s.statistics_runs},
            {"kept_per_draw", s.statistics_kept_per_run}}},
          {"wall_time_s", wall_s},
          {"resumed_from", resumed_from}};
}

}  // namespace wadc
