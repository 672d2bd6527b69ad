#include "roamer/config/estimation_yaml.h"

#include "roamer/config/param_table_yaml.h"

namespace roamer::config {

estimation::SmootherParams LoadSmoother(const ParamReader& r) {
  estimation::SmootherParams p;
  LoadTable(r, estimation::SmootherParamTable(), &p);
  ValidateOrFail(r, p);
  return p;
}

}  // namespace roamer::config
