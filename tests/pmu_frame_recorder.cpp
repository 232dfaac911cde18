// pmu_frame_recorder SCENARIO DOMAIN OUT.csv: every PMU frame of every area the scenario's
// case has, on DDS domain DOMAIN, one line per SG sample (step, generator, the 4 states,
// bus frequency, valid), until 3 s pass without a frame after the first or 60 s without
// any. For launch.c37118's round trip through `pmu_gateway --connect`.
#include <chrono>
#include <fstream>
#include <iomanip>
#include <iostream>

#include "comm/endpoints.hpp"
#include "comm/wams_profiles.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: " << argv[0] << " SCENARIO DOMAIN OUT.csv\n";
    return 2;
  }
  wadc::Scenario s = wadc::comm::LoadRunScenario(argv[1]);
  wadc::comm::Participant participant("pmu_frame_recorder", std::stoi(argv[2]),
                                      wadc::comm::RunProfileFiles(s));
  wadc::comm::DataWaiter waiter;
  std::vector<std::unique_ptr<wadc::comm::PmuReader>> readers;
  for (const wadc::Area& a : s.grid.areas) {
    readers.push_back(std::make_unique<wadc::comm::PmuReader>(
        participant, wadc::comm::topic::PmuOfArea(a.id), wadc::comm::kWamsProfile));
    waiter.Attach(*readers.back());
  }
  std::ofstream out(argv[3]);
  out << "step,generator,delta,omega,E,Efd,bus_frequency_hz,valid\n" << std::setprecision(17);
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  auto last = started;
  bool any = false;
  while (Clock::now() - (any ? last : started) <
         (any ? std::chrono::seconds(3) : std::chrono::seconds(60))) {
    waiter.Wait(std::chrono::milliseconds(100));
    for (auto& r : readers) {
      for (const wadc::msg::PmuFrame& f : r->Take()) {
        any = true;
        last = Clock::now();
        for (std::size_t i = 0; i < f.generators().size(); ++i) {
          out << f.step() << ',' << f.generators()[i];
          for (int q = 0; q < 4; ++q) out << ',' << f.state()[4 * i + q];
          out << ',' << f.bus_frequency_hz()[i] << ',' << int{f.valid()[i]} << '\n';
        }
      }
    }
  }
  return any ? 0 : 1;
}
