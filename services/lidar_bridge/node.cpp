#include "node.h"

#include <chrono>
#include <thread>

namespace roamer {

LidarBridgeNode::LidarBridgeNode(service::Context& ctx) : ctx_(ctx) {}

void LidarBridgeNode::Spin() {
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ++spins_;
}

void LidarBridgeNode::UpdateHealth(int64_t) { ctx_.health().Set("main_loop_iterations", spins_); }

}  // namespace roamer
