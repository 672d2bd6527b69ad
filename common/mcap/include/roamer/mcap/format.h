#pragma once
// Constants of the MCAP container format, major version 0 (https://mcap.dev/spec).
// All integers are little-endian; strings, byte arrays and maps carry a uint32 byte-length prefix,
// except a chunk's `records` field, which has a uint64 one.
#include <cstdint>
#include <string>

namespace roamer::mcap {

/// 0x89 'M' 'C' 'A' 'P' '0' '\r' '\n': begins and ends every file ('0' is the major version).
inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};
inline constexpr size_t kMagicSize = 8;
/// Every record is <opcode:uint8><content length:uint64><content>.
inline constexpr size_t kRecordPrefixSize = 9;

/// Record opcodes (spec "Records"). 0x80..0xFF are application extensions and are skipped.
enum class Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// "Header", "Chunk", ... or "opcode 0x5a" for an unknown one; used in error messages.
std::string OpcodeName(uint8_t opcode);

/// Footer content: summary_start (8) + summary_offset_start (8) + summary_crc (4).
inline constexpr uint64_t kFooterContentSize = 20;

}  // namespace roamer::mcap
