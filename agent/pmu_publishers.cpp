#include "agent/pmu_publishers.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "comm/wams_profiles.hpp"
#include "core/models/machine_model.hpp"

namespace wadc::agent {

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

PmuPublishers::PmuPublishers(comm::Participant& participant, const Scenario& s, const std::vector<int>& generators)
    : s_(s) {
  const comm::WamsProfiles profiles = comm::ReadWamsProfiles(comm::LinkProfileFile(s), s.grid);
  for (int g : generators) {
    generators_.push_back(g);
    writers_.push_back(std::make_unique<comm::PmuWriter>(participant, comm::topic::kPmu, profiles.profile_names[g]));
  }
}

void PmuPublishers::Publish(const msg::PlantMeasurement& m) {
  constexpr int kStates = kWadcStatesPerGenerator;
  for (std::size_t k = 0; k < generators_.size(); ++k) {
    const int g = generators_[k];
    msg::PmuSample sample;
    sample.generator(static_cast<int16_t>(g));
    sample.area(static_cast<int16_t>(s_.grid.AreaOfGenerator(g)));
    sample.step(m.step());
    sample.source_time_s(m.time_s());
    bool valid = true;
    for (int q = 0; q < kStates; ++q) {
      sample.state()[q] = m.wadc_state()[kStates * g + q];
      valid = valid && std::isfinite(sample.state()[q]);
    }
    sample.bus_frequency_hz(m.bus_frequency_hz()[g]);
    sample.quality(valid ? msg::kSampleValid : msg::kSampleInvalid);
    sample.wall_time_s(WallSeconds());
    writers_[k]->Write(sample);
  }
}

bool PmuPublishers::Matched(int readers) const {
  return std::all_of(writers_.begin(), writers_.end(),
                     [readers](const auto& w) { return w->matched() >= readers; });
}

}  // namespace wadc::agent
