#include "node.h"

#include <chrono>
#include <thread>

namespace roamer {

FusionSmootherNode::FusionSmootherNode(service::Context& ctx) : ctx_(ctx) {}

void FusionSmootherNode::Spin() {
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ++spins_;
}

void FusionSmootherNode::UpdateHealth(int64_t) { ctx_.health().Set("main_loop_iterations", spins_); }

}  // namespace roamer
