#include "roamer/sim/radar_scene.h"

#include "roamer/sim/param_tables.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "radar_rng.h"

namespace roamer::sim {

namespace {

constexpr char kMagic[8] = {'R', 'D', 'R', 'S', 'C', 'N', '0', '1'};
constexpr uint32_t kVersion = 1;
constexpr uint32_t kHeaderBytes = 8 + 32;  // seed + corridor box
constexpr size_t kReflectorBytes = 48;
constexpr size_t kMoverBytes = 72;
constexpr size_t kFixedBytes = 8 + 4 + 4 + kHeaderBytes + 4 + 4;

uint64_t Fnv1a64(const char* data, size_t n) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<uint8_t>(data[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

// The file is little-endian; the project targets x86-64/aarch64 Linux, both little-endian, so
// values are copied as they are in memory (checked once below).
bool HostIsLittleEndian() {
  const uint16_t one = 1;
  uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

template <typename T>
void Put(std::string* s, T v) {
  char buf[sizeof(T)];
  std::memcpy(buf, &v, sizeof(T));
  s->append(buf, sizeof(T));
}

template <typename T>
T Take(const std::string& s, size_t* pos) {
  T v;
  std::memcpy(&v, s.data() + *pos, sizeof(T));
  *pos += sizeof(T);
  return v;
}

bool Finite(const Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

// Distance from (x, y) to the route polyline's segments (horizontal).
double DistanceToRoute(const std::vector<Vec3>& route, double x, double y) {
  double best = std::numeric_limits<double>::infinity();
  if (route.size() == 1) return std::hypot(x - route[0].x(), y - route[0].y());
  for (size_t i = 0; i + 1 < route.size(); ++i) {
    const double ax = route[i].x(), ay = route[i].y();
    const double dx = route[i + 1].x() - ax, dy = route[i + 1].y() - ay;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? ((x - ax) * dx + (y - ay) * dy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const double d2 = std::pow(x - ax - t * dx, 2) + std::pow(y - ay - t * dy, 2);
    best = std::min(best, d2);
  }
  return std::sqrt(best);
}

}  // namespace

const char* ToString(RadarWindow w) { return EnumName(w); }

Status ObjectKindParams::Validate(const std::string& name) const {
  if (Status s = CheckRanges(ObjectKindParamTable(), *this); !s) return Status::Error("objects." + name + "." + s.reason);
  if (swerling != 0 && swerling != 1 && swerling != 3)
    return Status::Error("objects." + name + ".swerling: must be 0, 1 or 3");
  return Status::Ok();
}

Status RadarSimParams::Validate() const {
  if (Status s = CheckRanges(RadarSimParamTable(), *this); !s) return s;
  if (!(ground_far_fan_half_deg >= ground_main_fan_half_deg))
    return Status::Error("clutter.ground_far_fan_half_deg: must be >= clutter.ground_main_fan_half_deg");
  if (!(object_corridor_m > trail_clear_half_width_m))
    return Status::Error("objects.trail_clear_half_width_m: must be < objects.corridor_m");
  for (auto [k, n] : {std::pair{&rock, "rock"}, {&bush, "bush"}, {&tree, "tree"}, {&post, "post"}}) {
    if (auto s = k->Validate(n); !s) return s;
  }
  if (!(mover_speed_max_mps >= mover_speed_min_mps))
    return Status::Error("movers.speed_max_mps: must be >= movers.speed_min_mps");
  if (!(interference_inr_max_db >= interference_inr_min_db))
    return Status::Error("interference.inr_max_db: must be >= interference.inr_min_db");
  return Status::Ok();
}

RadarScene RadarScene::FromObjects(std::vector<StaticReflector> reflectors,
                                   std::vector<MovingReflector> movers, double x_min_m,
                                   double y_min_m, double x_max_m, double y_max_m, uint64_t seed) {
  RadarScene s;
  s.reflectors_ = std::move(reflectors);
  s.movers_ = std::move(movers);
  s.x_min_ = x_min_m;
  s.y_min_ = y_min_m;
  s.x_max_ = x_max_m;
  s.y_max_ = y_max_m;
  s.seed_ = seed;
  return s;
}

RadarScene RadarScene::Generate(const TerrainModel& terrain, const std::vector<Vec3>& route,
                                const RadarSimParams& p, uint64_t seed) {
  using radar_rng::Key;
  using radar_rng::Rng;
  RadarScene s;
  s.seed_ = seed;
  if (route.empty()) return s;
  double x0 = route[0].x(), x1 = x0, y0 = route[0].y(), y1 = y0;
  for (const Vec3& q : route) {
    x0 = std::min(x0, q.x());
    x1 = std::max(x1, q.x());
    y0 = std::min(y0, q.y());
    y1 = std::max(y1, q.y());
  }
  const double m = p.object_corridor_m;
  s.x_min_ = x0 - m;
  s.x_max_ = x1 + m;
  s.y_min_ = y0 - m;
  s.y_max_ = y1 + m;
  const double box_area = (s.x_max_ - s.x_min_) * (s.y_max_ - s.y_min_);

  // Area objects: a Poisson number over the box, kept where they fall inside the corridor, so
  // the density inside the corridor is exactly density_per_m2 (a thinned Poisson process).
  const std::pair<const ObjectKindParams*, uint8_t> kinds[] = {
      {&p.rock, 0}, {&p.bush, 1}, {&p.tree, 2}, {&p.post, 3}};
  const uint64_t streams[] = {radar_rng::kSceneRock, radar_rng::kSceneBush, radar_rng::kSceneTree,
                              radar_rng::kScenePost};
  for (int i = 0; i < 4; ++i) {
    const ObjectKindParams& k = *kinds[i].first;
    Rng rng(Key(seed, streams[i]));
    const uint64_t n = rng.Poisson(k.density_per_m2 * box_area);
    for (uint64_t j = 0; j < n; ++j) {
      const double x = rng.Uniform(s.x_min_, s.x_max_);
      const double y = rng.Uniform(s.y_min_, s.y_max_);
      const double rcs_db = k.rcs_median_dbsm + k.rcs_sigma_db * rng.Normal();
      const double d = DistanceToRoute(route, x, y);
      if (d < p.trail_clear_half_width_m || d > m) continue;
      StaticReflector r;
      r.p_world_m = {x, y, terrain.Height(x, y) + k.height_m};
      r.rcs_m2 = std::pow(10.0, rcs_db / 10.0);
      r.radius_m = k.radius_m;
      r.kind = kinds[i].second;
      s.reflectors_.push_back(r);
    }
  }
  // Marker posts along the trail edge, alternating sides.
  if (p.post_spacing_m > 0.0 && route.size() >= 2) {
    Rng rng(Key(seed, radar_rng::kScenePost, 1));
    double next_s = p.post_spacing_m * rng.Uniform(), s_acc = 0.0;
    int side = 1;
    for (size_t i = 0; i + 1 < route.size(); ++i) {
      const Vec3 d = route[i + 1] - route[i];
      const double len = std::hypot(d.x(), d.y());
      while (len > 0.0 && next_s <= s_acc + len) {
        const double t = (next_s - s_acc) / len;
        const double lat = side * (p.trail_clear_half_width_m + 0.3 + 0.7 * rng.Uniform());
        const double x = route[i].x() + t * d.x() - lat * d.y() / len;
        const double y = route[i].y() + t * d.y() + lat * d.x() / len;
        StaticReflector r;
        r.p_world_m = {x, y, terrain.Height(x, y) + p.post.height_m};
        r.rcs_m2 = std::pow(10.0, (p.post.rcs_median_dbsm + p.post.rcs_sigma_db * rng.Normal()) / 10.0);
        r.radius_m = p.post.radius_m;
        r.kind = 3;
        s.reflectors_.push_back(r);
        side = -side;
        next_s += p.post_spacing_m;
      }
      s_acc += len;
    }
  }
  // Movers: placed beside a random point of the route at the time a vehicle progressing
  // uniformly over the horizon would pass it, so some of them are actually seen.
  {
    std::vector<double> arc(route.size(), 0.0);
    for (size_t i = 1; i < route.size(); ++i)
      arc[i] = arc[i - 1] + std::hypot(route[i].x() - route[i - 1].x(), route[i].y() - route[i - 1].y());
    const double length = arc.back();
    Rng rng(Key(seed, radar_rng::kSceneMover));
    const uint64_t n = rng.Poisson(p.movers_per_minute * p.mover_time_horizon_s / 60.0);
    for (uint64_t j = 0; j < n && length > 0.0; ++j) {
      const double sq = rng.Uniform(0.0, length);
      const size_t i = std::min<size_t>(
          std::upper_bound(arc.begin(), arc.end(), sq) - arc.begin(), route.size() - 1);
      const size_t i0 = i == 0 ? 0 : i - 1;
      const Vec3 dir = route[std::max<size_t>(i, 1)] - route[std::max<size_t>(i, 1) - 1];
      const double len = std::max(1e-9, std::hypot(dir.x(), dir.y()));
      const double lat = (rng.Uniform() < 0.5 ? -1.0 : 1.0) * rng.Uniform(5.0, 40.0);
      MovingReflector mv;
      const double x = route[i0].x() - lat * dir.y() / len;
      const double y = route[i0].y() + lat * dir.x() / len;
      mv.p0_world_m = {x, y, terrain.Height(x, y) + 1.0};
      const double heading = rng.Uniform(-M_PI, M_PI);
      const double speed = rng.Uniform(p.mover_speed_min_mps, p.mover_speed_max_mps);
      mv.v_world_mps = {speed * std::cos(heading), speed * std::sin(heading), 0.0};
      mv.t_start_s = std::max(0.0, sq / length * p.mover_time_horizon_s - 0.5 * p.mover_lifetime_s);
      mv.t_end_s = mv.t_start_s + p.mover_lifetime_s;
      mv.rcs_m2 = std::pow(10.0, (p.mover_rcs_median_dbsm + 4.0 * rng.Normal()) / 10.0);
      s.movers_.push_back(mv);
    }
  }
  return s;
}

std::string RadarScene::Serialize() const {
  std::string b;
  b.reserve(kFixedBytes + 8 + reflectors_.size() * kReflectorBytes + movers_.size() * kMoverBytes);
  b.append(kMagic, 8);
  Put<uint32_t>(&b, kVersion);
  Put<uint32_t>(&b, kHeaderBytes);
  Put<uint64_t>(&b, seed_);
  Put(&b, x_min_);
  Put(&b, y_min_);
  Put(&b, x_max_);
  Put(&b, y_max_);
  Put<uint32_t>(&b, static_cast<uint32_t>(reflectors_.size()));
  Put<uint32_t>(&b, static_cast<uint32_t>(movers_.size()));
  for (const StaticReflector& r : reflectors_) {
    Put(&b, r.p_world_m.x());
    Put(&b, r.p_world_m.y());
    Put(&b, r.p_world_m.z());
    Put(&b, r.rcs_m2);
    Put(&b, r.radius_m);
    Put<uint8_t>(&b, r.kind);
    b.append(7, '\0');
  }
  for (const MovingReflector& mv : movers_) {
    for (int k = 0; k < 3; ++k) Put(&b, mv.p0_world_m[k]);
    for (int k = 0; k < 3; ++k) Put(&b, mv.v_world_mps[k]);
    Put(&b, mv.t_start_s);
    Put(&b, mv.t_end_s);
    Put(&b, mv.rcs_m2);
  }
  Put<uint64_t>(&b, Fnv1a64(b.data(), b.size()));
  return b;
}

Result<RadarScene> RadarScene::Deserialize(const std::string& b, const std::string& origin) {
  using R = Result<RadarScene>;
  auto fail = [&](const std::string& why) { return R::Error(origin + ": radar scene: " + why); };
  if (!HostIsLittleEndian()) return fail("big-endian hosts are not supported");
  if (b.size() < kFixedBytes + 8)
    return fail("truncated: " + std::to_string(b.size()) + " bytes, a scene needs at least " +
                std::to_string(kFixedBytes + 8));
  if (std::memcmp(b.data(), kMagic, 8) != 0) return fail("bad magic (not a radar scene file)");
  size_t pos = 8;
  const uint32_t version = Take<uint32_t>(b, &pos);
  if (version != kVersion) return fail("unsupported version " + std::to_string(version));
  const uint32_t header = Take<uint32_t>(b, &pos);
  if (header != kHeaderBytes) return fail("unexpected header size " + std::to_string(header));
  RadarScene s;
  s.seed_ = Take<uint64_t>(b, &pos);
  s.x_min_ = Take<double>(b, &pos);
  s.y_min_ = Take<double>(b, &pos);
  s.x_max_ = Take<double>(b, &pos);
  s.y_max_ = Take<double>(b, &pos);
  const uint32_t ns = Take<uint32_t>(b, &pos);
  const uint32_t nm = Take<uint32_t>(b, &pos);
  const uint64_t expect = kFixedBytes + uint64_t{ns} * kReflectorBytes + uint64_t{nm} * kMoverBytes + 8;
  if (b.size() < expect)
    return fail("truncated: " + std::to_string(b.size()) + " bytes, the counts (" + std::to_string(ns) +
                " reflectors, " + std::to_string(nm) + " movers) need " + std::to_string(expect));
  if (b.size() > expect)
    return fail(std::to_string(b.size() - expect) + " trailing bytes after the checksum");
  uint64_t stored;
  std::memcpy(&stored, b.data() + expect - 8, 8);
  if (stored != Fnv1a64(b.data(), expect - 8)) return fail("checksum mismatch (corrupt file)");
  if (!std::isfinite(s.x_min_) || !std::isfinite(s.x_max_) || !std::isfinite(s.y_min_) ||
      !std::isfinite(s.y_max_) || s.x_max_ < s.x_min_ || s.y_max_ < s.y_min_)
    return fail("invalid corridor box");
  s.reflectors_.resize(ns);
  for (uint32_t i = 0; i < ns; ++i) {
    StaticReflector& r = s.reflectors_[i];
    const double x = Take<double>(b, &pos), y = Take<double>(b, &pos), z = Take<double>(b, &pos);
    r.p_world_m = {x, y, z};
    r.rcs_m2 = Take<double>(b, &pos);
    r.radius_m = Take<double>(b, &pos);
    r.kind = Take<uint8_t>(b, &pos);
    pos += 7;
    if (!Finite(r.p_world_m) || !(r.rcs_m2 >= 0.0) || !std::isfinite(r.rcs_m2) ||
        !(r.radius_m >= 0.0) || !std::isfinite(r.radius_m))
      return fail("reflector " + std::to_string(i) + " has a non-finite or negative value");
    if (r.kind > 3) return fail("reflector " + std::to_string(i) + " has unknown kind " + std::to_string(r.kind));
  }
  s.movers_.resize(nm);
  for (uint32_t i = 0; i < nm; ++i) {
    MovingReflector& mv = s.movers_[i];
    for (int k = 0; k < 3; ++k) mv.p0_world_m[k] = Take<double>(b, &pos);
    for (int k = 0; k < 3; ++k) mv.v_world_mps[k] = Take<double>(b, &pos);
    mv.t_start_s = Take<double>(b, &pos);
    mv.t_end_s = Take<double>(b, &pos);
    mv.rcs_m2 = Take<double>(b, &pos);
    if (!Finite(mv.p0_world_m) || !Finite(mv.v_world_mps) || !std::isfinite(mv.t_start_s) ||
        !std::isfinite(mv.t_end_s) || mv.t_end_s < mv.t_start_s || !(mv.rcs_m2 >= 0.0) ||
        !std::isfinite(mv.rcs_m2))
      return fail("mover " + std::to_string(i) + " has a non-finite or inconsistent value");
  }
  return R::Ok(std::move(s));
}

Status RadarScene::Write(const std::string& path) const {
  const std::string bytes = Serialize();
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) return Status::Error(path + ": cannot open for writing");
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) return Status::Error(path + ": write failed");
  return Status::Ok();
}

Result<RadarScene> RadarScene::Read(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Result<RadarScene>::Error(path + ": cannot open radar scene file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return Deserialize(ss.str(), path);
}

bool RadarScene::operator==(const RadarScene& o) const { return Serialize() == o.Serialize(); }

}  // namespace roamer::sim
