// libFuzzer target: the strict MCAP reader (mcap/reader.h), which roamer_mcap runs on recordings
// from anywhere. Each input is read twice: strictly, and with recover_truncated and without CRC checks. Besides
// ASan/UBSan (every message view is touched end to end, so a view past the buffer is caught):
// an error says why, messages refer to known channels and are sorted by log time, and the
// per-topic summary counts every message once.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "roamer/mcap/reader.h"

using namespace roamer;

static void Check(const uint8_t* data, size_t size, bool recover, bool check_crcs) {
  mcap::ReaderOptions options;
  options.recover_truncated = recover;
  options.check_crcs = check_crcs;
  auto r = mcap::McapReader::FromBytes(std::vector<uint8_t>(data, data + size), options);
  if (!r) {
    if (r.reason.empty()) std::abort();
    return;
  }
  const mcap::McapReader& reader = *r;
  uint64_t last_log_time = 0;
  volatile uint8_t sink = 0;
  for (const auto& m : reader.messages()) {
    if (!reader.channels().count(m.channel_id)) std::abort();
    if (m.log_time_ns < last_log_time) std::abort();
    last_log_time = m.log_time_ns;
    if (m.size) sink = sink ^ m.data[0] ^ m.data[m.size - 1];
  }
  uint64_t listed = 0;
  for (const auto& t : reader.Topics()) listed += t.message_count;
  if (listed != reader.messages().size()) std::abort();
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Check(data, size, /*recover=*/false, /*check_crcs=*/true);
  // Without CRC checks mutated chunks get past the checksums into the record parsing.
  Check(data, size, /*recover=*/true, /*check_crcs=*/false);
  return 0;
}
