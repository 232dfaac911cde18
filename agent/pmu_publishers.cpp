#include "agent/pmu_publishers.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "comm/wams_profiles.hpp"
#include "core/models/machine_model.hpp"
#include "process/roles.hpp"
#include "process/step_profile.hpp"

namespace wadc::agent {

PmuPublishers::PmuPublishers(comm::Participant& participant, const Scenario& s,
                             const std::vector<int>& generators, Frames frames) {
  const comm::WamsProfiles profiles = comm::ReadWamsProfiles(comm::LinkProfileFile(s), s.grid);
  auto open = [&](int area_id, int16_t key, const std::string& profile) -> Stream& {
    Stream& stream = streams_.emplace_back();
    stream.writer =
        std::make_unique<comm::PmuWriter>(participant, comm::topic::PmuOfArea(area_id), profile);
    stream.frame.stream(key);
    stream.frame.area(static_cast<int16_t>(area_id));
    stream.readers = process::WamsReaders(s, area_id);
    return stream;
  };
  for (int g : generators) {
    const int area_id = s.grid.AreaOfGenerator(g);
    if (frames == Frames::kPerGenerator) {
      open(area_id, static_cast<int16_t>(g), profiles.profile_names[g])
          .frame.generators()
          .push_back(static_cast<int16_t>(g));
      continue;
    }
    const auto key = static_cast<int16_t>(-area_id);
    auto same = std::find_if(streams_.begin(), streams_.end(),
                             [key](const Stream& st) { return st.frame.stream() == key; });
    Stream& stream = same != streams_.end() ? *same : open(area_id, key, comm::kWamsProfile);
    stream.frame.generators().push_back(static_cast<int16_t>(g));
  }
}

void PmuPublishers::Publish(const msg::PlantMeasurement& m) {
  constexpr int kStates = kWadcStatesPerGenerator;
  for (Stream& stream : streams_) {
    msg::PmuFrame& f = stream.frame;
    f.step(m.step());
    f.source_time_s(m.time_s());
    f.state().clear();
    f.bus_frequency_hz().clear();
    f.valid().clear();
    for (int16_t g : f.generators()) {
      bool valid = true;
      for (int q = 0; q < kStates; ++q) {
        const double x = m.wadc_state()[kStates * g + q];
        f.state().push_back(x);
        valid = valid && std::isfinite(x);
      }
      f.bus_frequency_hz().push_back(m.bus_frequency_hz()[g]);
      f.valid().push_back(valid);
    }
    f.wall_time_s(process::UnixSeconds());
    stream.writer->Write(f);
  }
}

bool PmuPublishers::Matched() const {
  return std::all_of(streams_.begin(), streams_.end(),
                     [](const Stream& st) { return st.writer->matched() >= st.readers; });
}

}  // namespace wadc::agent
