// SPDX-License-Identifier: MIT
// Fuzz target: the scenario CSV reader (motion/scenario_csv.hpp), from text and from a stream, on
// any bytes. The promise checked: no crash, no undefined behaviour, no exception; an error names
// a line; a scenario that reads back is written (to_csv) and reads back the same, and the stream
// reader agrees with the text reader.
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "arms/motion.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  arms::motion::Scenario s;
  const arms::motion::ParseResult r = arms::motion::parse_scenario(std::string_view(text), s);
  if (!r.ok()) {
    ARMS_FUZZ_CHECK(s.empty());
    ARMS_FUZZ_CHECK(r.line >= 1);
    ARMS_FUZZ_CHECK(!r.message().empty());
  } else {
    const std::string written = arms::motion::to_csv(s, "fuzz");
    arms::motion::Scenario back;
    ARMS_FUZZ_CHECK(arms::motion::parse_scenario(std::string_view(written), back).ok());
    ARMS_FUZZ_CHECK(back == s);
  }
  std::istringstream stream(text);
  arms::motion::Scenario from_stream;
  const arms::motion::ParseResult rs = arms::motion::parse_scenario(stream, from_stream);
  ARMS_FUZZ_CHECK(rs.ok() == r.ok());
  if (rs.ok()) ARMS_FUZZ_CHECK(from_stream == s);
  return 0;
}
