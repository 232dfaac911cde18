// What the gateway makes of a run's PMU samples, without DDS or sockets: one C37.118
// station per SG (docs/c37118.md, "Stations"), its configuration frames, its header frame
// and each step's data, from the case's operating point and the PMU frames' states.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "c37118/frames.hpp"
#include "core/simulation/scenario.hpp"

namespace wadc::gateway {

// One SG's sample of one step, as a PMU frame (idl/wadc.idl, PmuFrame) carries it.
struct GeneratorSample {
  int generator = 0;
  long long step = 0;
  double time_s = 0.0;            // the time stamp the data frame gets (simulated or wall clock)
  std::array<double, 4> state{};  // delta (rad), omega (rad/s), E, Efd (pu): deviations
  double bus_frequency_hz = 0.0;
  bool valid = true;
};

// A step's samples of every SG; an SG whose sample did not come is absent.
struct StepSamples {
  long long step = 0;
  double time_s = 0.0;
  std::vector<const GeneratorSample*> by_generator;  // null where absent
};

class PmuStations {
 public:
  explicit PmuStations(const Scenario& s);

  int generators() const { return static_cast<int>(bus_voltage_.size()); }
  // The configuration of `stream` (the same stations in its number format), stamped `now`.
  c37118::Config ConfigOf(const C37118Stream& stream, const c37118::Timestamp& now) const;
  std::string HeaderText() const;
  // A step's PMU blocks in engineering units; DFREQ from the SG's previous sample.
  std::vector<c37118::PmuData> Measure(const StepSamples& step);

  // The other way (pmu_gateway --connect): the SG of each station of `config`, by the
  // station name's first word (an SG id of the case). Throws c37118::FrameError (kMismatch)
  // naming a station that is no SG of the case or carries no phasor and two analogs.
  std::vector<int> GeneratorsOf(const c37118::Config& config) const;
  // The samples a data frame carries, read back as Measure wrote them (E is not carried:
  // 0); `generators` from GeneratorsOf.
  std::vector<GeneratorSample> SamplesOf(const c37118::DataFrame& d,
                                         const std::vector<int>& generators, long long step,
                                         double time_s) const;

 private:
  std::string case_name_;
  double nominal_hz_ = 60.0;
  double data_rate_hz_ = 100.0;
  double voltage_base_v_ = 0.0;                    // phase-to-neutral volts of 1 pu
  std::vector<std::string> ids_;                   // the SGs' ids
  std::vector<int> bus_ids_;                       // their terminal buses
  std::vector<std::complex<double>> bus_voltage_;  // the power flow's, pu
  std::vector<double> last_freq_hz_;               // NaN until a sample came
  std::vector<long long> last_step_;
  double step_s_ = 0.01;
};

// Collects samples of the SGs by step and gives each step once all its SGs are in, or,
// incomplete, once a sample `max_lag_steps` later has arrived (the others then are absent).
// Steps come out in order, each once; a sample of a step already given is counted late.
class StepAssembler {
 public:
  StepAssembler(int generators, int max_lag_steps);
  void Add(const GeneratorSample& sample);
  // Steps ready to send, oldest first; `flush`: every step held, complete or not.
  std::vector<StepSamples> Ready(bool flush = false);
  long late() const { return late_; }

 private:
  struct Pending {
    double time_s = 0.0;
    std::vector<GeneratorSample> samples;
  };
  StepSamples Give(long long step, const Pending& p) const;

  int generators_;
  int max_lag_steps_;
  std::map<long long, Pending> pending_;
  std::map<long long, Pending> given_;  // kept until Ready's result is used: pointers in it
  long long next_ = -1;                 // steps below this one were given
  long late_ = 0;
};

}  // namespace wadc::gateway
