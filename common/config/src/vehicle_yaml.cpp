#include "roamer/config/vehicle_yaml.h"

#include "roamer/config/param_table_yaml.h"
#include "roamer/core/vehicle_params.h"

namespace roamer::config {

VehicleParams LoadVehicle(const ParamReader& r) {
  VehicleParams v;
  // The extrinsics are structured values (a translation list and a rotation list), not rows.
  r.Get("extrinsics.T_imu_radar", &v.T_imu_radar);
  r.Get("extrinsics.T_imu_lidar", &v.T_imu_lidar);
  LoadTable(r, VehicleParamTable(), &v);
  ValidateOrFail(r, v);
  return v;
}

VehicleParams LoadVehicleFile(const std::string& path) {
  const ParamReader r = ParamReader::FromFile(path);
  VehicleParams v = LoadVehicle(r);
  r.Finish();
  return v;
}

}  // namespace roamer::config
