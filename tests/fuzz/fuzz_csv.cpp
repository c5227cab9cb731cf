// SPDX-License-Identifier: MIT
// Fuzz target: the command-line tools' CSV plumbing (examples/replay/csv.hpp: the chunked line
// reader, field trimming, number parsing; the writer's round trip), on any bytes. The promise
// checked: no crash, no undefined behaviour; the reader returns exactly the input's lines (in
// any chunk size); a parsed finite number written by the writer reads back bit for bit.
// The harness is thin on purpose: the tools' own parsing is checked by their CLI tests.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "fuzz_input.hpp"
#include "replay/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;  // small chunks exercise the refill path
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  // An in-memory file (fmemopen needs a non-empty buffer: an empty input reads from "\0" with size 0).
  std::string storage = text.empty() ? std::string(1, '\0') : text;
  std::FILE* file = fmemopen(storage.data(), text.size() == 0 ? 1 : text.size(), "r");
  if (file == nullptr) return 0;
  if (text.empty()) (void)std::fgetc(file);  // at the end at once
  std::string joined;
  std::vector<double> values;  // the first finite numbers parsed: written and read back below
  {
    csv::LineReader reader(file, chunk);
    std::string_view line;
    bool first = true;
    while (reader.next(line)) {
      if (!first) joined += '\n';
      first = false;
      joined.append(line.data(), line.size());
      std::size_t start = 0;
      for (;;) {  // every comma-separated field
        const std::size_t comma = line.find(',', start);
        const std::string_view field = line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
        const std::string_view trimmed = csv::trim(field);
        ARMS_FUZZ_CHECK(trimmed.size() <= field.size());
        double value = 0;
        if (csv::parse_double(field, value) && std::isfinite(value) && values.size() < 64) values.push_back(value);
        if (comma == std::string_view::npos) break;
        start = comma + 1;
      }
    }
    ARMS_FUZZ_CHECK(!reader.failed());
  }
  std::fclose(file);
  if (!values.empty()) {  // one writer, one row per number, read back bit for bit
    std::vector<char> buffer(values.size() * 40 + 1, '\0');
    std::FILE* out = fmemopen(buffer.data(), buffer.size() - 1, "w");
    if (out != nullptr) {
      {
        csv::Writer writer(out);
        for (const double v : values) {
          writer.field(v);
          writer.end_row();
        }
        ARMS_FUZZ_CHECK(writer.flush());
      }
      std::fclose(out);
      std::string_view written(buffer.data());
      for (const double v : values) {
        const std::size_t newline = written.find('\n');
        ARMS_FUZZ_CHECK(newline != std::string_view::npos);
        double back = 0;
        ARMS_FUZZ_CHECK(csv::parse_double(written.substr(0, newline), back));
        ARMS_FUZZ_CHECK(std::memcmp(&back, &v, sizeof v) == 0);
        written.remove_prefix(newline + 1);
      }
    }
  }
  // The lines joined again are the input, less one final '\n'.
  std::string expected = text;
  if (!expected.empty() && expected.back() == '\n') expected.pop_back();
  ARMS_FUZZ_CHECK(joined == expected);
  return 0;
}
