#include "roamer/can/candump.h"

#include <cstdio>
#include <string_view>

namespace roamer::can {
namespace {

constexpr char kHex[] = "0123456789ABCDEF";

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

void AppendHex(std::string* s, uint32_t v, int digits) {
  for (int i = digits - 1; i >= 0; --i) s->push_back(kHex[(v >> (4 * i)) & 0xF]);
}

std::string Quote(std::string_view s) {
  // Error messages show at most 40 characters of the offending text.
  std::string q = "'";
  q.append(s.substr(0, 40));
  if (s.size() > 40) q += "...";
  q += "'";
  return q;
}

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

}  // namespace

std::string FormatCandumpLine(const TimedFrame& f) {
  std::string s;
  s.reserve(48 + 2 * f.frame.len);
  // Round to the nearest microsecond with floor semantics, so e.g. 999'999'600 ns → 1.000000 s.
  const int64_t us = (f.stamp_ns >= 0) ? (f.stamp_ns + 500) / 1000 : -((-f.stamp_ns + 499) / 1000);
  int64_t sec = us / 1'000'000;
  int64_t usec = us % 1'000'000;
  if (usec < 0) {
    usec += 1'000'000;
    sec -= 1;
  }
  char head[48];
  std::snprintf(head, sizeof(head), "(%010lld.%06lld) ", static_cast<long long>(sec),
                static_cast<long long>(usec));
  s += head;
  s += f.iface;
  s += ' ';
  const CanFrame& c = f.frame;
  if (c.error) {
    AppendHex(&s, (c.id & kMaxExtendedId) | kCandumpErrFlag, 8);
  } else if (c.extended) {
    AppendHex(&s, c.id & kMaxExtendedId, 8);
  } else {
    AppendHex(&s, c.id & kMaxStandardId, 3);
  }
  s += '#';
  if (c.fd && !c.error) {
    s += '#';
    s.push_back(kHex[c.fd_flags & 0xF]);
  } else if (c.rtr && !c.error) {
    s += 'R';
    if (c.len > 0 && c.len <= kMaxClassicLen) s.push_back(kHex[c.len]);
    return s;
  }
  const uint8_t max_len = c.fd ? kMaxFdLen : kMaxClassicLen;
  const uint8_t n = c.len <= max_len ? c.len : max_len;
  for (uint8_t i = 0; i < n; ++i) AppendHex(&s, c.data[i], 2);
  return s;
}

Status ParseCandumpLine(const std::string& line, TimedFrame* out) {
  std::string_view v(line);
  while (!v.empty() && IsSpace(v.back())) v.remove_suffix(1);
  while (!v.empty() && IsSpace(v.front())) v.remove_prefix(1);
  if (v.empty()) return Status::Error("empty line");
  *out = TimedFrame{};

  // --- (sec.usec)
  if (v.front() != '(') return Status::Error("expected '(' before the timestamp, got " + Quote(v));
  const size_t close = v.find(')');
  if (close == std::string_view::npos) return Status::Error("timestamp has no closing ')'");
  const std::string_view ts = v.substr(1, close - 1);
  const size_t dot = ts.find('.');
  if (dot == std::string_view::npos) {
    return Status::Error("timestamp " + Quote(ts) + " has no '.' (expected sec.usec)");
  }
  const std::string_view sec_text = ts.substr(0, dot);
  const std::string_view usec_text = ts.substr(dot + 1);
  if (sec_text.empty()) return Status::Error("timestamp " + Quote(ts) + " has no seconds");
  if (usec_text.size() != 6) {
    return Status::Error("timestamp " + Quote(ts) + ": expected 6 fractional digits (usec), got " +
                         std::to_string(usec_text.size()));
  }
  // int64 nanoseconds hold up to ~9.22e9 s: allow 10 digits and check the value.
  if (sec_text.size() > 10) return Status::Error("timestamp " + Quote(ts) + ": seconds too large");
  int64_t sec = 0;
  for (char c : sec_text) {
    if (c < '0' || c > '9')
      return Status::Error("timestamp " + Quote(ts) + ": non-digit in seconds");
    sec = sec * 10 + (c - '0');
  }
  int64_t usec = 0;
  for (char c : usec_text) {
    if (c < '0' || c > '9') {
      return Status::Error("timestamp " + Quote(ts) + ": non-digit in microseconds");
    }
    usec = usec * 10 + (c - '0');
  }
  if (sec > 9'000'000'000LL) return Status::Error("timestamp " + Quote(ts) + ": seconds too large");
  out->stamp_ns = sec * 1'000'000'000LL + usec * 1000;
  v.remove_prefix(close + 1);

  // --- interface
  if (v.empty() || !IsSpace(v.front())) {
    return Status::Error("expected whitespace after the timestamp");
  }
  while (!v.empty() && IsSpace(v.front())) v.remove_prefix(1);
  size_t end = 0;
  while (end < v.size() && !IsSpace(v[end])) ++end;
  if (end == v.size()) return Status::Error("missing frame after interface " + Quote(v));
  const std::string_view iface = v.substr(0, end);
  // IFNAMSIZ is 16 including the terminating NUL.
  if (iface.size() > 15) return Status::Error("interface name " + Quote(iface) + " longer than 15");
  out->iface = std::string(iface);
  v.remove_prefix(end);
  while (!v.empty() && IsSpace(v.front())) v.remove_prefix(1);

  // --- frame token, then an optional direction token (candump -x: "R" or "T")
  end = 0;
  while (end < v.size() && !IsSpace(v[end])) ++end;
  std::string_view tok = v.substr(0, end);
  std::string_view rest = v.substr(end);
  while (!rest.empty() && IsSpace(rest.front())) rest.remove_prefix(1);
  if (!rest.empty() && rest != "R" && rest != "T") {
    return Status::Error("unexpected text after the frame: " + Quote(rest));
  }

  const size_t hash = tok.find('#');
  if (hash == std::string_view::npos) return Status::Error("frame " + Quote(tok) + " has no '#'");
  const std::string_view id_text = tok.substr(0, hash);
  if (id_text.size() != 3 && id_text.size() != 8) {
    return Status::Error("id " + Quote(id_text) + ": expected 3 (11-bit) or 8 (29-bit) hex digits");
  }
  uint32_t id = 0;
  for (char c : id_text) {
    const int h = HexValue(c);
    if (h < 0) return Status::Error("id " + Quote(id_text) + ": not hexadecimal");
    id = (id << 4) | static_cast<uint32_t>(h);
  }
  CanFrame& f = out->frame;
  if (id_text.size() == 3) {
    if (id > kMaxStandardId) return Status::Error("id " + Quote(id_text) + " exceeds 11 bits");
    f.id = id;
  } else if (id & kCandumpErrFlag) {
    if (id & ~(kMaxExtendedId | kCandumpErrFlag)) {
      return Status::Error("error frame id " + Quote(id_text) + " has EFF/RTR bits set");
    }
    f.error = true;
    f.id = id & kMaxExtendedId;
  } else {
    if (id > kMaxExtendedId) return Status::Error("id " + Quote(id_text) + " exceeds 29 bits");
    f.extended = true;
    f.id = id;
  }

  std::string_view data = tok.substr(hash + 1);
  uint8_t max_len = kMaxClassicLen;
  if (!data.empty() && data.front() == '#') {
    if (f.error) return Status::Error("error frame cannot be CAN FD");
    data.remove_prefix(1);
    if (data.empty()) return Status::Error("CAN FD frame " + Quote(tok) + " has no flags nibble");
    const int flags = HexValue(data.front());
    if (flags < 0) return Status::Error("CAN FD flags " + Quote(data.substr(0, 1)) + " not hex");
    f.fd = true;
    f.fd_flags = static_cast<uint8_t>(flags);
    data.remove_prefix(1);
    max_len = kMaxFdLen;
  } else if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    if (f.error) return Status::Error("error frame cannot be a remote frame");
    f.rtr = true;
    data.remove_prefix(1);
    if (data.size() > 1) return Status::Error("remote frame " + Quote(tok) + ": trailing data");
    if (data.size() == 1) {
      const int dlc = HexValue(data.front());
      if (dlc < 0 || dlc > kMaxClassicLen) {
        return Status::Error("remote frame " + Quote(tok) + ": DLC must be 0..8");
      }
      f.len = static_cast<uint8_t>(dlc);
    }
    return Status::Ok();
  }

  uint8_t n = 0;
  while (!data.empty()) {
    if (data.front() == '.') {
      data.remove_prefix(1);
      continue;
    }
    if (data.front() == '_') {
      // len8_dlc suffix of classic 8-byte frames ("_9".."_F"): DLC > 8 carrying 8 bytes.
      if (f.fd || n != kMaxClassicLen || data.size() != 2 || HexValue(data[1]) < 9) {
        return Status::Error("frame " + Quote(tok) + ": bad '_<dlc>' suffix");
      }
      break;
    }
    if (data.size() < 2) return Status::Error("frame " + Quote(tok) + ": odd number of hex digits");
    const int hi = HexValue(data[0]);
    const int lo = HexValue(data[1]);
    if (hi < 0 || lo < 0) return Status::Error("frame " + Quote(tok) + ": data not hexadecimal");
    if (n >= max_len) {
      return Status::Error("frame " + Quote(tok) + ": more than " + std::to_string(max_len) +
                           " data bytes");
    }
    f.data[n++] = static_cast<uint8_t>((hi << 4) | lo);
    data.remove_prefix(2);
  }
  if (f.fd && !IsValidFdLength(n)) {
    return Status::Error("CAN FD frame " + Quote(tok) + ": " + std::to_string(n) +
                         " bytes is not a valid FD length");
  }
  f.len = n;
  return Status::Ok();
}

}  // namespace roamer::can
