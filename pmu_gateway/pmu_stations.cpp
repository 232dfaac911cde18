#include "pmu_gateway/pmu_stations.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace wadc::gateway {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Integer formats' resolution of the analogs: rad/s and pu a bit (±32.767 rad/s, ±32.767
// pu: beyond a synchronism loss's 5 Hz bound and any field voltage).
constexpr double kSpeedPerBit = 1e-3;
constexpr double kFieldPerBit = 1e-3;
// Integer phasors: 1.5 pu at full scale of the unsigned 16-bit magnitude.
constexpr double kFullScalePu = 1.5;

}  // namespace

PmuStations::PmuStations(const Scenario& s)
    : case_name_(s.grid.name),
      nominal_hz_(s.grid.frequency_hz),
      data_rate_hz_(1.0 / s.step_s),
      voltage_base_v_(s.c37118.voltage_base_kv * 1e3 / std::sqrt(3.0)),
      step_s_(s.step_s) {
  for (const Generator& g : s.grid.generators) {
    const int b = s.grid.BusIndex(g.bus);
    ids_.push_back(g.id);
    bus_ids_.push_back(g.bus);
    bus_voltage_.push_back(std::polar(s.power_flow.vm(b), s.power_flow.va_rad(b)));
  }
  last_freq_hz_.assign(ids_.size(), kNaN);
  last_step_.assign(ids_.size(), -1);
}

c37118::Config PmuStations::ConfigOf(const C37118Stream& stream,
                                     const c37118::Timestamp& now) const {
  c37118::Config c;
  c.idcode = static_cast<std::uint16_t>(stream.idcode);
  c.time = now;
  c.time_base = 1'000'000;
  c.data_rate = static_cast<std::int16_t>(std::lround(data_rate_hz_));
  const bool floats = !stream.integer;
  for (std::size_t g = 0; g < ids_.size(); ++g) {
    c37118::PmuConfig p;
    p.station = ids_[g] + " bus " + std::to_string(bus_ids_[g]);
    p.station.resize(std::min<std::size_t>(p.station.size(), 16));
    p.idcode = static_cast<std::uint16_t>(1000 + g);
    p.format = {.phasors_float = floats,
                .phasors_polar = true,
                .analogs_float = floats,
                .freq_float = floats};
    c37118::PhasorChannel v;
    v.name = "V1 " + ids_[g];
    v.scale_per_bit = std::ceil(kFullScalePu * voltage_base_v_ / 65535.0 / 1e-5) * 1e-5;
    p.phasors.push_back(v);
    c37118::AnalogChannel speed, field;
    speed.name = "SPEED_DEV " + ids_[g];
    speed.scale_per_bit = kSpeedPerBit;
    field.name = "EFD_DEV " + ids_[g];
    field.scale_per_bit = kFieldPerBit;
    p.analogs = {speed, field};
    p.nominal_50hz = nominal_hz_ == 50.0;
    p.global_id[0] = static_cast<std::uint8_t>(g >> 8);
    p.global_id[1] = static_cast<std::uint8_t>(g);
    p.service_class = 'P';
    c.pmus.push_back(std::move(p));
  }
  return c;
}

std::string PmuStations::HeaderText() const {
  return "wadc-dds simulated PMUs of case " + case_name_ + ": one station per SG (IDCODE 1000 + " +
         "the SG's index), V1 the terminal bus's positive-sequence voltage (power-flow " +
         "voltage turned by the rotor angle deviation), FREQ the terminal bus frequency, " +
         "DFREQ its backward difference, SPEED_DEV the rotor speed deviation (rad/s), " +
         "EFD_DEV the field voltage deviation (pu). See docs/c37118.md of wadc-dds.";
}

std::vector<c37118::PmuData> PmuStations::Measure(const StepSamples& step) {
  std::vector<c37118::PmuData> blocks;
  for (std::size_t g = 0; g < ids_.size(); ++g) {
    c37118::PmuData d;
    const GeneratorSample* x = step.by_generator[g];
    if (x == nullptr) {  // absent: the standard's "data absent" with NaN values
      d.stat = c37118::stat::kAbsentData;
      d.phasors = {std::complex<double>(kNaN, kNaN)};
      d.freq_hz = d.dfreq_hz_per_s = kNaN;
      d.analogs = {kNaN, kNaN};
      blocks.push_back(d);
      continue;
    }
    d.stat = x->valid ? 0 : c37118::stat::kDoNotUse;
    const double delta = x->state[0];
    d.phasors = {voltage_base_v_ * bus_voltage_[g] * std::polar(1.0, delta)};
    d.freq_hz = x->bus_frequency_hz;
    const bool previous = last_step_[g] >= 0 && std::isfinite(last_freq_hz_[g]);
    d.dfreq_hz_per_s = previous ? (x->bus_frequency_hz - last_freq_hz_[g]) /
                                      (static_cast<double>(step.step - last_step_[g]) * step_s_)
                                : 0.0;
    d.analogs = {x->state[1], x->state[3]};
    last_freq_hz_[g] = x->bus_frequency_hz;
    last_step_[g] = step.step;
    blocks.push_back(d);
  }
  return blocks;
}

std::vector<int> PmuStations::GeneratorsOf(const c37118::Config& config) const {
  std::vector<int> generators;
  for (const c37118::PmuConfig& p : config.pmus) {
    const std::string id = p.station.substr(0, p.station.find(' '));
    const auto g = std::find(ids_.begin(), ids_.end(), id);
    if (g == ids_.end() || p.phasors.empty() || p.analogs.size() < 2) {
      throw c37118::FrameError(c37118::FrameErrorKind::kMismatch,
                               "C37.118 station '" + p.station +
                                   "': expected an SG id of the case as its name's first word, "
                                   "a phasor and two analogs (docs/c37118.md)");
    }
    generators.push_back(static_cast<int>(g - ids_.begin()));
  }
  return generators;
}

std::vector<GeneratorSample> PmuStations::SamplesOf(const c37118::DataFrame& d,
                                                    const std::vector<int>& generators,
                                                    long long step, double time_s) const {
  std::vector<GeneratorSample> samples;
  for (std::size_t i = 0; i < d.pmus.size() && i < generators.size(); ++i) {
    const c37118::PmuData& p = d.pmus[i];
    const int g = generators[i];
    if ((p.stat & c37118::stat::kDataErrorMask) == c37118::stat::kAbsentData) continue;
    GeneratorSample x;
    x.generator = g;
    x.step = step;
    x.time_s = time_s;
    const double delta =
        std::remainder(std::arg(p.phasors[0]) - std::arg(bus_voltage_[g]), 2.0 * std::numbers::pi);
    x.state = {delta, p.analogs[0], 0.0, p.analogs[1]};
    x.bus_frequency_hz = p.freq_hz;
    x.valid = (p.stat & c37118::stat::kDataErrorMask) == 0;
    samples.push_back(x);
  }
  return samples;
}

StepAssembler::StepAssembler(int generators, int max_lag_steps)
    : generators_(generators), max_lag_steps_(max_lag_steps) {}

void StepAssembler::Add(const GeneratorSample& sample) {
  if (sample.generator < 0 || sample.generator >= generators_ || sample.step < next_) {
    ++late_;
    return;
  }
  Pending& p = pending_[sample.step];
  p.time_s = sample.time_s;
  p.samples.push_back(sample);
}

StepSamples StepAssembler::Give(long long step, const Pending& p) const {
  StepSamples s;
  s.step = step;
  s.time_s = p.time_s;
  s.by_generator.assign(static_cast<std::size_t>(generators_), nullptr);
  for (const GeneratorSample& x : p.samples) s.by_generator[x.generator] = &x;
  return s;
}

std::vector<StepSamples> StepAssembler::Ready(bool flush) {
  given_.clear();
  std::vector<StepSamples> ready;
  const long long newest = pending_.empty() ? 0 : pending_.rbegin()->first;
  while (!pending_.empty()) {
    auto oldest = pending_.begin();
    const bool complete = static_cast<int>(oldest->second.samples.size()) >= generators_;
    if (!flush && !complete && newest - oldest->first < max_lag_steps_) break;
    next_ = oldest->first + 1;
    auto node = pending_.extract(oldest);
    auto placed = given_.insert(std::move(node));
    ready.push_back(Give(placed.position->first, placed.position->second));
  }
  return ready;
}

}  // namespace wadc::gateway
