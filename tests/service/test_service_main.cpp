// A service built from the shared skeleton with a trivial node (10 ms per Spin), for the
// skeleton's own tests: sd_notify readiness, watchdog pings, hang detection, clean stop.
#include <chrono>
#include <thread>

#include "roamer/service/service.h"

namespace {
class TestNode : public roamer::service::Node {
 public:
  explicit TestNode(roamer::service::Context& ctx) : ctx_(ctx) { ctx.config().Get("test.value", &value_); }
  void Spin() override { std::this_thread::sleep_for(std::chrono::milliseconds(10)); }
  void UpdateHealth(int64_t) override { ctx_.health().Set("value", static_cast<uint64_t>(value_)); }

 private:
  roamer::service::Context& ctx_;
  int value_ = 0;
};
}  // namespace

int main(int argc, char** argv) {
  return roamer::service::RunService(argc, argv,
                                     {"test_service", "skeleton test service",
                                      [](const roamer::service::Context& ctx) {
                                        int v = 0;
                                        ctx.config().Get("test.value", &v);
                                      }},
                                     [](roamer::service::Context& ctx) { return std::make_unique<TestNode>(ctx); });
}
