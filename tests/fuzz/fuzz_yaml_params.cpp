// libFuzzer target: the strict YAML parameter reader (config/param_reader.h) and every area loader
// the services and tools run on it (vehicle, smoother, IMU/CAN reader, LiDAR bridge, radar driver,
// radar simulator, scenario). The input is one YAML document handed to each loader in turn, as
// if it were that loader's file. Besides ASan/UBSan: the only way a loader may refuse is a
// ConfigError with a message (any other exception escaping is a bug: the services print
// ConfigError as their one clear line), and a loaded vehicle has finite extrinsics.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>

#include "roamer/config/estimation_yaml.h"
#include "roamer/config/imu_can_yaml.h"
#include "roamer/config/lidar_yaml.h"
#include "roamer/config/param_reader.h"
#include "roamer/config/radar_sim_yaml.h"
#include "roamer/config/radar_yaml.h"
#include "roamer/config/scenario_yaml.h"
#include "roamer/config/vehicle_yaml.h"

using namespace roamer;
using config::ConfigError;
using config::ParamReader;

namespace {

void Expect(const char* loader, const std::function<void()>& load) {
  try {
    load();
  } catch (const ConfigError& e) {
    if (e.what()[0] == '\0') {
      std::fprintf(stderr, "%s: ConfigError without a message\n", loader);
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: escaped as a non-ConfigError exception: %s\n", loader, e.what());
    std::abort();
  }
}

bool Finite(const Pose3& T) { return T.R.allFinite() && T.p.allFinite(); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  const std::string origin = "fuzz.yaml";
  Expect("ParamReader", [&] { ParamReader::FromString(yaml, origin).Finish(); });
  VehicleParams vehicle;
  Expect("LoadVehicle", [&] {
    const ParamReader r = ParamReader::FromString(yaml, origin);
    const VehicleParams v = config::LoadVehicle(r);
    if (!Finite(v.T_imu_lidar) || !Finite(v.T_imu_radar)) {
      std::fprintf(stderr, "LoadVehicle accepted a non-finite extrinsic\n");
      std::abort();
    }
  });
  Expect("LoadSmoother", [&] {
    const ParamReader r = ParamReader::FromString(yaml, origin);
    (void)config::LoadSmoother(r.Child("smoother"));
  });
  Expect("LoadImuCanReader", [&] { (void)config::LoadImuCanReader(ParamReader::FromString(yaml, origin)); });
  Expect("LoadLidarBridge", [&] {
    (void)config::LoadLidarBridge(ParamReader::FromString(yaml, origin), vehicle, "/nonexistent");
  });
  Expect("LoadRadarDriver", [&] { (void)config::LoadRadarDriver(ParamReader::FromString(yaml, origin), "/nonexistent"); });
  Expect("LoadRadarSim", [&] { (void)config::LoadRadarSimString(yaml, origin); });
  Expect("LoadScenario", [&] { (void)config::LoadScenarioString(yaml, origin); });
  return 0;
}
