#include "roamer/bag/ros_types.h"

#include <cmath>
#include <cstring>
#include <map>

namespace roamer::bag {

namespace {

const char* kSep = "================================================================================\nMSG: ";

// Body of each type (fields only), ROS 1 spelling; ROS 2 differs only in the Header.
const std::map<std::string, std::string>& Bodies() {
  static const std::map<std::string, std::string> b = {
      {"std_msgs/Header", ""},
      {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
      {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Quaternion", "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"},
      {"geometry_msgs/Pose", "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n"},
      {"geometry_msgs/PoseWithCovariance", "geometry_msgs/Pose pose\nfloat64[36] covariance\n"},
      {"geometry_msgs/Twist", "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n"},
      {"geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist twist\nfloat64[36] covariance\n"},
      {"geometry_msgs/PoseStamped", "std_msgs/Header header\ngeometry_msgs/Pose pose\n"},
      {"geometry_msgs/TwistStamped", "std_msgs/Header header\ngeometry_msgs/Twist twist\n"},
      {"sensor_msgs/Imu",
       "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
       "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
       "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n"},
      {"nav_msgs/Odometry",
       "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
       "geometry_msgs/TwistWithCovariance twist\n"},
      {"sensor_msgs/PointField",
       "uint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\nuint8 UINT16=4\nuint8 INT32=5\nuint8 UINT32=6\n"
       "uint8 FLOAT32=7\nuint8 FLOAT64=8\nstring name\nuint32 offset\nuint8 datatype\nuint32 count\n"},
      {"sensor_msgs/PointCloud2",
       "std_msgs/Header header\nuint32 height\nuint32 width\nsensor_msgs/PointField[] fields\nbool is_bigendian\n"
       "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n"},
  };
  return b;
}

std::string Body(const std::string& type, Dialect d) {
  if (type == "std_msgs/Header")
    return d == Dialect::kRos1 ? "uint32 seq\ntime stamp\nstring frame_id\n" : "builtin_interfaces/Time stamp\nstring frame_id\n";
  return Bodies().at(type);
}

void Deps(const std::string& type, Dialect d, std::vector<std::string>* out) {
  const std::string body = Body(type, d);
  size_t pos = 0;
  while (pos < body.size()) {
    const size_t nl = body.find('\n', pos);
    const std::string line = body.substr(pos, nl - pos);
    pos = nl + 1;
    std::string t = line.substr(0, line.find(' '));
    if (t.find('=') != std::string::npos || line.find('=') != std::string::npos) continue;
    const size_t br = t.find('[');
    if (br != std::string::npos) t = t.substr(0, br);
    if (t.find('/') == std::string::npos) continue;
    bool seen = false;
    for (const auto& s : *out) seen |= s == t;
    if (seen) continue;
    out->push_back(t);
    Deps(t, d, out);
  }
}

bool Num(const Value& m, const std::string& path, double* v, std::string* err) {
  const Value* x = m.Get(path);
  if (x == nullptr || !x->AsDouble(v)) {
    if (err->empty()) *err = "field '" + path + "' missing or not a number";
    return false;
  }
  return true;
}
Vec3 V3(const Value& m, const std::string& path, std::string* err) {
  Vec3 v;
  Num(m, path + ".x", &v.x(), err);
  Num(m, path + ".y", &v.y(), err);
  Num(m, path + ".z", &v.z(), err);
  return v;
}
Value MakeV3(const Vec3& v) {
  Value x;
  x.Set("x", Value::Float(v.x())).Set("y", Value::Float(v.y())).Set("z", Value::Float(v.z()));
  return x;
}
Value MakeQ(const Quat& q) {
  Value x;
  x.Set("x", Value::Float(q.x())).Set("y", Value::Float(q.y())).Set("z", Value::Float(q.z())).Set("w", Value::Float(q.w()));
  return x;
}
Value Zeros(size_t n) { return Value::Array(std::vector<Value>(n, Value::Float(0.0))); }
Value MakePose(const Pose3& T) {
  Value p;
  p.Set("position", MakeV3(T.p)).Set("orientation", MakeQ(T.q()));
  return p;
}
std::string FrameOf(const Value& m) {
  const Value* f = m.Get("header.frame_id");
  return f && f->kind == Value::Kind::kString ? f->s : "";
}

}  // namespace

Result<std::string> StandardDefinition(const std::string& type, Dialect dialect) {
  if (!Bodies().count(type) || type == "builtin_interfaces/Time") return Result<std::string>::Error("no standard definition of " + type);
  std::string out = Body(type, dialect);
  std::vector<std::string> deps;
  Deps(type, dialect, &deps);
  for (const std::string& t : deps) out += std::string(kSep) + t + "\n" + Body(t, dialect);
  return Result<std::string>::Ok(out);
}

std::string StandardMd5(const std::string& type) {
  static const std::map<std::string, std::string> m = {
      {"sensor_msgs/Imu", "6a62c6daae103f4ff57a132d6f95cec2"},
      {"nav_msgs/Odometry", "cd5e73d190d741a2f92e81eda573aca7"},
      {"sensor_msgs/PointCloud2", "1158d486dd51d683ce2f1be655c3c181"},
      {"geometry_msgs/PoseStamped", "d3812c3cbc69362b77dc0b19b345f8f5"},
      {"geometry_msgs/TwistStamped", "98d34b0043a2093cf9d9345ab6eef12e"},
  };
  auto it = m.find(type);
  return it == m.end() ? "*" : it->second;
}

Result<int64_t> HeaderStampNs(const Value& msg) {
  const Value* sec = msg.Get("header.stamp.sec");
  const Value* nsec = msg.Get("header.stamp.nanosec");
  if (nsec == nullptr) nsec = msg.Get("header.stamp.nsec");
  int64_t s = 0, n = 0;
  if (sec == nullptr || nsec == nullptr || !sec->AsInt(&s) || !nsec->AsInt(&n))
    return Result<int64_t>::Error("no header.stamp {sec, nanosec|nsec}");
  if (n < 0 || n >= 1'000'000'000) return Result<int64_t>::Error("header.stamp nanoseconds out of range: " + std::to_string(n));
  return Result<int64_t>::Ok(s * 1'000'000'000LL + n);
}

Result<ImuReading> ReadImu(const Value& msg) {
  ImuReading r;
  auto st = HeaderStampNs(msg);
  if (!st) return Result<ImuReading>::Error(st.reason);
  r.stamp_ns = *st;
  r.frame_id = FrameOf(msg);
  std::string err;
  r.angular_velocity = V3(msg, "angular_velocity", &err);
  r.linear_acceleration = V3(msg, "linear_acceleration", &err);
  if (!err.empty()) return Result<ImuReading>::Error(err);
  return Result<ImuReading>::Ok(r);
}

Result<PoseReading> ReadPose(const std::string& type, const Value& msg) {
  PoseReading r;
  auto st = HeaderStampNs(msg);
  if (!st) return Result<PoseReading>::Error(st.reason);
  r.stamp_ns = *st;
  r.frame_id = FrameOf(msg);
  std::string base, err;
  if (type == "nav_msgs/Odometry") {
    base = "pose.pose";
    if (const Value* c = msg.Get("child_frame_id"); c && c->kind == Value::Kind::kString) r.child_frame_id = c->s;
    r.has_twist = true;
    r.v_child_mps = V3(msg, "twist.twist.linear", &err);
    r.w_child_radps = V3(msg, "twist.twist.angular", &err);
  } else if (type == "geometry_msgs/PoseStamped") {
    base = "pose";
  } else {
    return Result<PoseReading>::Error("type " + type + " is not a pose (nav_msgs/Odometry or geometry_msgs/PoseStamped)");
  }
  r.pose.p = V3(msg, base + ".position", &err);
  Quat q;
  Num(msg, base + ".orientation.x", &q.x(), &err);
  Num(msg, base + ".orientation.y", &q.y(), &err);
  Num(msg, base + ".orientation.z", &q.z(), &err);
  Num(msg, base + ".orientation.w", &q.w(), &err);
  if (!err.empty()) return Result<PoseReading>::Error(err);
  const double n = q.norm();
  if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-3)
    return Result<PoseReading>::Error("orientation quaternion has norm " + std::to_string(n) + " (not a rotation)");
  if (!r.pose.p.allFinite()) return Result<PoseReading>::Error("position not finite");
  r.pose.R = q.normalized().toRotationMatrix();
  return Result<PoseReading>::Ok(r);
}

Result<TwistReading> ReadTwist(const std::string& type, const Value& msg) {
  TwistReading r;
  auto st = HeaderStampNs(msg);
  if (!st) return Result<TwistReading>::Error(st.reason);
  r.stamp_ns = *st;
  r.frame_id = FrameOf(msg);
  std::string base, err;
  if (type == "geometry_msgs/TwistStamped") base = "twist";
  else if (type == "nav_msgs/Odometry") base = "twist.twist";
  else return Result<TwistReading>::Error("type " + type + " is not a twist (geometry_msgs/TwistStamped or nav_msgs/Odometry)");
  r.linear_mps = V3(msg, base + ".linear", &err);
  r.angular_radps = V3(msg, base + ".angular", &err);
  if (!err.empty()) return Result<TwistReading>::Error(err);
  return Result<TwistReading>::Ok(r);
}

Result<CloudReading> ReadPointCloud(const Value& msg, const PointFieldNames& names) {
  using R = Result<CloudReading>;
  CloudReading out;
  auto st = HeaderStampNs(msg);
  if (!st) return R::Error(st.reason);
  out.stamp_ns = *st;
  out.frame_id = FrameOf(msg);
  int64_t height = 0, width = 0, point_step = 0, row_step = 0, big = 0;
  const Value* h = msg.Get("height");
  const Value* w = msg.Get("width");
  const Value* ps = msg.Get("point_step");
  const Value* rs = msg.Get("row_step");
  const Value* be = msg.Get("is_bigendian");
  const Value* data = msg.Get("data");
  const Value* fields = msg.Get("fields");
  if (!h || !w || !ps || !rs || !data || !fields || !h->AsInt(&height) || !w->AsInt(&width) || !ps->AsInt(&point_step) ||
      !rs->AsInt(&row_step) || data->kind != Value::Kind::kBytes || fields->kind != Value::Kind::kArray)
    return R::Error("not a sensor_msgs/PointCloud2 (height, width, point_step, row_step, fields, data)");
  if (be && be->AsInt(&big) && big) return R::Error("big-endian point cloud: not supported");
  if (point_step <= 0 || width < 0 || height < 0 || row_step < width * point_step)
    return R::Error("inconsistent layout: width " + std::to_string(width) + ", point_step " + std::to_string(point_step) +
                    ", row_step " + std::to_string(row_step));
  if (static_cast<uint64_t>(height) * static_cast<uint64_t>(row_step) > data->s.size())
    return R::Error("data holds " + std::to_string(data->s.size()) + " bytes, height × row_step needs " +
                    std::to_string(height * row_step));
  struct Slot {
    int64_t offset = -1;
    int64_t datatype = 0;
  };
  std::map<std::string, Slot> have;
  std::string listing;
  for (const Value& f : fields->items) {
    const Value* n = f.Get("name");
    const Value* o = f.Get("offset");
    const Value* t = f.Get("datatype");
    Slot s;
    if (!n || n->kind != Value::Kind::kString || !o || !t || !o->AsInt(&s.offset) || !t->AsInt(&s.datatype))
      return R::Error("malformed PointField");
    have[n->s] = s;
    listing += (listing.empty() ? "" : ", ") + n->s;
  }
  static const int kSize[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
  auto slot = [&](const std::string& name, Slot* s) -> Status {
    auto it = have.find(name);
    if (it == have.end()) return Status::Error("point field '" + name + "' not in the cloud (it has: " + listing + ")");
    *s = it->second;
    if (s->datatype < 1 || s->datatype > 8) return Status::Error("point field '" + name + "' has unknown datatype " + std::to_string(s->datatype));
    if (s->offset < 0 || s->offset + kSize[s->datatype] > point_step)
      return Status::Error("point field '" + name + "' at offset " + std::to_string(s->offset) + " runs past point_step " +
                           std::to_string(point_step));
    return Status::Ok();
  };
  Slot sx, sy, sz, sd, ss;
  for (auto [name, s] : {std::pair{&names.x, &sx}, {&names.y, &sy}, {&names.z, &sz}, {&names.doppler, &sd}})
    if (Status e = slot(*name, s); !e) return R::Error(e.reason);
  const bool has_snr = !names.snr.empty();
  if (has_snr)
    if (Status e = slot(names.snr, &ss); !e) return R::Error(e.reason);
  auto get = [](const uint8_t* p, const Slot& s) -> double {
    switch (s.datatype) {
      case 1: { int8_t v; std::memcpy(&v, p + s.offset, 1); return v; }
      case 2: { uint8_t v; std::memcpy(&v, p + s.offset, 1); return v; }
      case 3: { int16_t v; std::memcpy(&v, p + s.offset, 2); return v; }
      case 4: { uint16_t v; std::memcpy(&v, p + s.offset, 2); return v; }
      case 5: { int32_t v; std::memcpy(&v, p + s.offset, 4); return v; }
      case 6: { uint32_t v; std::memcpy(&v, p + s.offset, 4); return v; }
      case 7: { float v; std::memcpy(&v, p + s.offset, 4); return v; }
      default: { double v; std::memcpy(&v, p + s.offset, 8); return v; }
    }
  };
  const auto* bytes = reinterpret_cast<const uint8_t*>(data->s.data());
  out.points.reserve(static_cast<size_t>(width * height));
  for (int64_t row = 0; row < height; ++row)
    for (int64_t col = 0; col < width; ++col) {
      const uint8_t* p = bytes + row * row_step + col * point_step;
      CloudPoint c{get(p, sx), get(p, sy), get(p, sz), get(p, sd), has_snr ? get(p, ss) : 0.0};
      if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) || !std::isfinite(c.doppler) || !std::isfinite(c.snr)) {
        ++out.non_finite;
        continue;
      }
      out.points.push_back(c);
    }
  return R::Ok(std::move(out));
}

Value MakeHeader(Dialect d, int64_t stamp_ns, const std::string& frame_id, uint32_t seq) {
  Value stamp;
  const int64_t sec = stamp_ns / 1'000'000'000LL, nsec = stamp_ns % 1'000'000'000LL;
  Value h;
  if (d == Dialect::kRos1) {
    stamp.Set("sec", Value::Uint(static_cast<uint64_t>(sec))).Set("nsec", Value::Uint(static_cast<uint64_t>(nsec)));
    h.Set("seq", Value::Uint(seq));
  } else {
    stamp.Set("sec", Value::Int(sec)).Set("nanosec", Value::Uint(static_cast<uint64_t>(nsec)));
  }
  h.Set("stamp", stamp).Set("frame_id", Value::Str(frame_id));
  return h;
}

Value MakeImu(Dialect d, const ImuReading& r, uint32_t seq) {
  Value m;
  Value cov_unknown = Zeros(9);
  cov_unknown.items[0] = Value::Float(-1.0);  // REP 145: no orientation estimate
  m.Set("header", MakeHeader(d, r.stamp_ns, r.frame_id, seq))
      .Set("orientation", MakeQ(Quat::Identity()))
      .Set("orientation_covariance", cov_unknown)
      .Set("angular_velocity", MakeV3(r.angular_velocity))
      .Set("angular_velocity_covariance", Zeros(9))
      .Set("linear_acceleration", MakeV3(r.linear_acceleration))
      .Set("linear_acceleration_covariance", Zeros(9));
  return m;
}

Value MakeOdometry(Dialect d, const PoseReading& r, uint32_t seq) {
  Value pose, twist, tw;
  pose.Set("pose", MakePose(r.pose)).Set("covariance", Zeros(36));
  tw.Set("linear", MakeV3(r.v_child_mps)).Set("angular", MakeV3(r.w_child_radps));
  twist.Set("twist", tw).Set("covariance", Zeros(36));
  Value m;
  m.Set("header", MakeHeader(d, r.stamp_ns, r.frame_id, seq))
      .Set("child_frame_id", Value::Str(r.child_frame_id))
      .Set("pose", pose)
      .Set("twist", twist);
  return m;
}

Value MakePoseStamped(Dialect d, const PoseReading& r, uint32_t seq) {
  Value m;
  m.Set("header", MakeHeader(d, r.stamp_ns, r.frame_id, seq)).Set("pose", MakePose(r.pose));
  return m;
}

Value MakeTwistStamped(Dialect d, const TwistReading& r, uint32_t seq) {
  Value tw, m;
  tw.Set("linear", MakeV3(r.linear_mps)).Set("angular", MakeV3(r.angular_radps));
  m.Set("header", MakeHeader(d, r.stamp_ns, r.frame_id, seq)).Set("twist", tw);
  return m;
}

Value MakePointCloud(Dialect d, int64_t stamp_ns, const std::string& frame_id, uint32_t seq,
                     const std::vector<CloudPoint>& points, const PointFieldNames& names) {
  std::vector<std::string> fnames = {names.x, names.y, names.z, names.doppler};
  if (!names.snr.empty()) fnames.push_back(names.snr);
  std::vector<Value> fields;
  for (size_t i = 0; i < fnames.size(); ++i) {
    Value f;
    f.Set("name", Value::Str(fnames[i])).Set("offset", Value::Uint(4 * i)).Set("datatype", Value::Uint(7)).Set("count", Value::Uint(1));
    fields.push_back(f);
  }
  const uint32_t step = static_cast<uint32_t>(4 * fnames.size());
  std::string data(points.size() * step, '\0');
  for (size_t k = 0; k < points.size(); ++k) {
    const float v[5] = {static_cast<float>(points[k].x), static_cast<float>(points[k].y), static_cast<float>(points[k].z),
                        static_cast<float>(points[k].doppler), static_cast<float>(points[k].snr)};
    std::memcpy(&data[k * step], v, step);
  }
  Value m;
  m.Set("header", MakeHeader(d, stamp_ns, frame_id, seq))
      .Set("height", Value::Uint(1))
      .Set("width", Value::Uint(points.size()))
      .Set("fields", Value::Array(std::move(fields)))
      .Set("is_bigendian", Value::Bool(false))
      .Set("point_step", Value::Uint(step))
      .Set("row_step", Value::Uint(step * points.size()))
      .Set("data", Value::Bytes(std::move(data)))
      .Set("is_dense", Value::Bool(true));
  return m;
}

}  // namespace roamer::bag
