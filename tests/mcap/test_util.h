#pragma once
// Shared helpers for the MCAP tests: build small files in memory, read integers back.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "roamer/mcap/writer.h"

namespace roamer::mcap::test {

inline uint64_t Le(const std::vector<uint8_t>& b, size_t at, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(b.at(at + i)) << (8 * i);
  return v;
}

inline std::unique_ptr<McapWriter> MemoryWriter(std::vector<uint8_t>* out,
                                                const WriterOptions& options = {}) {
  auto w = McapWriter::Open(std::make_unique<VectorSink>(out), options);
  return w ? std::move(*w) : nullptr;
}

/// The tiny file whose byte layout test_mcap_layout.cpp checks by hand: library "t", schema
/// "S"/"omgidl"/"x", channel "/a"/"cdr", one message {0xAB}, seq 7, log time 1, publish time 2.
inline std::vector<uint8_t> TinyFile() {
  std::vector<uint8_t> bytes;
  WriterOptions o;
  o.library = "t";
  auto w = MemoryWriter(&bytes, o);
  const uint16_t schema = *w->AddSchema("S", "omgidl", "x");
  const uint16_t channel = *w->AddChannel(schema, "/a", "cdr");
  const uint8_t payload[1] = {0xAB};
  OutgoingMessage m;
  m.channel_id = channel;
  m.sequence = 7;
  m.log_time_ns = 1;
  m.publish_time_ns = 2;
  m.data = payload;
  m.size = 1;
  (void)w->WriteMessage(m);
  (void)w->Close();
  return bytes;
}

}  // namespace roamer::mcap::test
