// The SICK LMS2xx serial stream (drivers/sick_lms200/lms2xx_protocol.h): any bytes, fed in
// chunks of the size the first byte gives, yield only telegrams that encode back to a stream
// giving the same telegram, and measured values are decoded or refused with invalid_argument
// (what the link does: it waits for the next scan).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "drivers/sick_lms200/lms2xx_protocol.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace lms = pilesafe::drivers::lms2xx;
  using pilesafe::fuzz::Require;
  if (size == 0) return 0;
  const std::size_t chunk = std::size_t{data[0]} + 1;
  lms::Parser parser;
  for (std::size_t at = 1; at < size; at += chunk) {
    parser.Feed({data + at, std::min(chunk, size - at)});
    while (auto telegram = parser.Next()) {
      lms::Parser again;
      again.Feed(lms::Encode(*telegram));
      const auto decoded = again.Next();
      Require(decoded && *decoded == *telegram, "a telegram parsed encodes back to itself");
      if (telegram->command != lms::kMeasuredValues) continue;
      try {
        const lms::Scan scan = lms::DecodeMeasuredValues(telegram->data);
        Require(scan.ranges_m.size() <= 1024, "a scan has at most the count word's 10 bits of values");
        for (const float r : scan.ranges_m) Require(std::isnan(r) || (r >= 0.0f && r <= 81.92f), "ranges are 13-bit");
      } catch (const std::invalid_argument&) {
      }
    }
  }
  return 0;
}
