#pragma once
#include "roamer/service/service.h"

namespace roamer {

/// Skeleton node: starts, reports health, stops. The service's real work replaces it.
class LidarBridgeNode : public service::Node {
 public:
  explicit LidarBridgeNode(service::Context& ctx);
  void Spin() override;
  void UpdateHealth(int64_t now_ns) override;

 private:
  service::Context& ctx_;
  uint64_t spins_ = 0;
};

}  // namespace roamer
