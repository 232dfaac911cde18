// Decoding every wire type from arbitrary bytes, as a receiving process does with what a
// datagram carries. The first byte picks the type (its index in comm::WireTypes), the rest
// is the serialized payload (encapsulation, then CDR). A payload either decodes or is
// refused, never throws; a decoded sample encodes again, and that encoding decodes to
// the same bytes; keyed types yield a key or refuse.
#include <fastrtps/rtps/common/SerializedPayload.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "comm/wire_types.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using wadc::fuzz::Finding;

constexpr std::size_t kTypes = std::tuple_size_v<wadc::comm::WireTypes>;

std::vector<std::uint8_t> Encode(eprosima::fastdds::dds::TopicDataType& type, void* sample) {
  SerializedPayload_t payload(type.getSerializedSizeProvider(sample)());
  if (!type.serialize(sample, &payload)) {
    Finding(type.getName() + std::string(": a decoded sample does not encode again"));
  }
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

bool Decode(eprosima::fastdds::dds::TopicDataType& type, const std::uint8_t* data, std::size_t size,
            void* sample) {
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size != 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, sample);
  } catch (const std::exception& e) {
    Finding(type.getName() + std::string(": deserialize threw: ") + e.what());
  }
}

template <class Type>
void DecodeAs(const std::uint8_t* data, std::size_t size) {
  Type type;
  void* sample = type.createData();
  if (Decode(type, data, size, sample)) {
    const std::vector<std::uint8_t> once = Encode(type, sample);
    void* again = type.createData();
    if (!Decode(type, once.data(), once.size(), again) || Encode(type, again) != once) {
      Finding(type.getName() + std::string(": a decoded sample does not survive a round trip"));
    }
    type.deleteData(again);
    InstanceHandle_t key;
    try {
      type.getKey(sample, &key, false);
    } catch (const std::exception& e) {
      Finding(type.getName() + std::string(": getKey threw: ") + e.what());
    }
  }
  type.deleteData(sample);
}

template <std::size_t... I>
void DecodeAsType(std::size_t index, const std::uint8_t* data, std::size_t size,
                  std::index_sequence<I...>) {
  ((index == I ? DecodeAs<std::tuple_element_t<I, wadc::comm::WireTypes>>(data, size) : void()),
   ...);
}

template <std::size_t... I>
std::set<std::string> ListedNames(std::index_sequence<I...>) {
  return {std::tuple_element_t<I, wadc::comm::WireTypes>().getName()...};
}

// A struct added to the IDL and not to comm::WireTypes would go unfuzzed: refuse to run.
void RequireEveryIdlStructListed() {
  std::ifstream in(WADC_IDL_FILE);
  const std::string idl(std::istreambuf_iterator<char>(in), {});
  if (idl.empty()) Finding(std::string(WADC_IDL_FILE) + ": cannot read the IDL");
  const std::set<std::string> listed = ListedNames(std::make_index_sequence<kTypes>());
  const std::regex structure(R"(\bstruct\s+(\w+))");
  for (auto it = std::sregex_iterator(idl.begin(), idl.end(), structure);
       it != std::sregex_iterator(); ++it) {
    const std::string name = "wadc::msg::" + (*it)[1].str();
    if (listed.count(name) == 0) {
      Finding(name + " of " + WADC_IDL_FILE + " is not in comm::WireTypes (comm/wire_types.hpp)");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  RequireEveryIdlStructListed();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  DecodeAsType(data[0] % kTypes, data + 1, size - 1, std::make_index_sequence<kTypes>());
  return 0;
}
