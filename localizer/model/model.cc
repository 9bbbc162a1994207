#include "localizer/model/model.h"

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include "localizer/base/error.h"
#include "localizer/base/file_util.h"

namespace vl {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the .vlm writer assumes a little-endian host");

constexpr char kMagic[8] = {'V', 'L', 'M', 'O', 'D', 'E', 'L', '\0'};

std::array<uint32_t, 256> MakeCrcTable() {
  std::array<uint32_t, 256> table{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

class Writer {
 public:
  template <typename T>
  void Put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&value);
    out_.append(p, sizeof(T));
  }
  void PutBytes(const void* data, std::size_t size) {
    out_.append(static_cast<const char*>(data), size);
  }
  void PutString(const std::string& s) {
    Put<uint64_t>(s.size());
    out_.append(s);
  }
  void PutVector(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) Put<double>(v[i]);
  }
  void PutQuaternion(const Eigen::Quaterniond& q) {
    Put<double>(q.w());
    Put<double>(q.x());
    Put<double>(q.y());
    Put<double>(q.z());
  }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

// Every read is bounds-checked, and counts are checked against the bytes
// left before anything is allocated, so a hostile file cannot make the
// loader read out of bounds or allocate without limit.
class Reader {
 public:
  Reader(const char* data, std::size_t size, const std::string& name)
      : data_(data), size_(size), name_(name) {}

  template <typename T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>);
    Need(sizeof(T));
    T value;
    std::memcpy(&value, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  double GetFinite(const char* what) {
    const double v = Get<double>();
    if (!std::isfinite(v)) Fail(std::string("non-finite ") + what);
    return v;
  }
  void GetBytes(void* out, std::size_t size) {
    Need(size);
    std::memcpy(out, data_ + pos_, size);
    pos_ += size;
  }
  std::string GetString() {
    const uint64_t n = Get<uint64_t>();
    Need(n);
    std::string s(data_ + pos_, n);
    pos_ += n;
    return s;
  }
  Eigen::Vector3d GetVector(const char* what) {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = GetFinite(what);
    return v;
  }
  Eigen::Quaterniond GetQuaternion() {
    const double w = GetFinite("quaternion"), x = GetFinite("quaternion"),
                 y = GetFinite("quaternion"), z = GetFinite("quaternion");
    Eigen::Quaterniond q(w, x, y, z);
    if (std::abs(q.norm() - 1.0) > 1e-6) Fail("non-unit quaternion");
    return q;
  }
  // A count of records of `record_bytes` each that must fit in what is left.
  std::size_t GetCount(std::size_t record_bytes, const char* what) {
    const uint64_t n = Get<uint64_t>();
    if (record_bytes > 0 && n > (size_ - pos_) / record_bytes) {
      Fail(std::string("corrupt payload (") + what + " count " +
           std::to_string(n) + " exceeds the data)");
    }
    return static_cast<std::size_t>(n);
  }
  bool AtEnd() const { return pos_ == size_; }
  [[noreturn]] void Fail(const std::string& problem) const {
    throw FileError(name_, problem);
  }

 private:
  void Need(std::size_t n) const {
    if (n > size_ - pos_) Fail("corrupt payload (ends inside a record)");
  }

  const char* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  const std::string& name_;
};

void PutCamera(Writer& w, const Camera& c) {
  w.Put<uint32_t>(static_cast<uint32_t>(c.model));  // 0, 1, 2 as the enum.
  w.Put<int32_t>(c.width);
  w.Put<int32_t>(c.height);
  for (double v : {c.fx, c.fy, c.cx, c.cy, c.k1, c.k2, c.p1, c.p2, c.k3, c.k4,
                   c.k5, c.k6}) {
    w.Put<double>(v);
  }
  w.PutString(c.source);
  w.Put<double>(c.rms_px);
  w.Put<double>(c.readout_s);
  w.Put<uint32_t>(static_cast<uint32_t>(c.readout));  // 0-3 as the enum.
}

// The camera as `version` stores it: version 1 has no rational terms,
// source or RMS, version 2 no rolling shutter.
Camera GetCamera(Reader& r, uint32_t version) {
  Camera c;
  const uint32_t model = r.Get<uint32_t>();
  if (model > (version < 2 ? 1u : 2u)) {
    r.Fail("corrupt payload (unknown camera model)");
  }
  c.model = static_cast<Camera::Model>(model);
  c.width = r.Get<int32_t>();
  c.height = r.Get<int32_t>();
  for (double* v :
       {&c.fx, &c.fy, &c.cx, &c.cy, &c.k1, &c.k2, &c.p1, &c.p2, &c.k3}) {
    *v = r.GetFinite("camera parameter");
  }
  if (version < 2) return c;
  for (double* v : {&c.k4, &c.k5, &c.k6}) *v = r.GetFinite("camera parameter");
  c.source = r.GetString();
  c.rms_px = r.GetFinite("camera RMS");
  if (c.rms_px < 0.0) r.Fail("negative camera RMS");
  if (version < 3) return c;
  c.readout_s = r.GetFinite("camera read-out time");
  if (!IsReadoutTime(c.readout_s))
    r.Fail("camera read-out time outside [0, 1) s");
  const uint32_t readout = r.Get<uint32_t>();
  if (readout > 3u) r.Fail("corrupt payload (unknown read-out direction)");
  c.readout = static_cast<Camera::Readout>(readout);
  return c;
}

}  // namespace

uint32_t Crc32(const void* data, std::size_t size, uint32_t crc) {
  static const std::array<uint32_t, 256> table = MakeCrcTable();
  const auto* p = static_cast<const uint8_t*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) {
    crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
  }
  return ~crc;
}

void Model::CheckConsistent() const {
  CheckOption(observations.size() == points.size(),
              "model: " + std::to_string(points.size()) + " points but " +
                  std::to_string(observations.size()) + " observation counts");
  CheckOption(
      descriptor_point.size() == static_cast<std::size_t>(descriptors.rows()),
      "model: " + std::to_string(descriptors.rows()) + " descriptors but " +
          std::to_string(descriptor_point.size()) + " descriptor point ids");
  for (uint32_t id : descriptor_point) {
    CheckOption(id < points.size(), "model: descriptor names point " +
                                        std::to_string(id) + " of " +
                                        std::to_string(points.size()));
  }
}

std::string SerializeModel(const Model& model) {
  model.CheckConsistent();
  Writer w;
  PutCamera(w, model.camera);
  w.Put<double>(model.world_from_model.scale);
  w.PutQuaternion(model.world_from_model.rotation);
  w.PutVector(model.world_from_model.translation);
  w.Put<uint8_t>(model.geo_origin.has_value() ? 1 : 0);
  const GeoPoint origin = model.geo_origin.value_or(GeoPoint{});
  w.Put<double>(origin.lat);
  w.Put<double>(origin.lon);
  w.Put<double>(origin.alt);

  w.Put<uint64_t>(model.points.size());
  for (std::size_t i = 0; i < model.points.size(); ++i) {
    w.PutVector(model.points[i]);
    w.Put<uint32_t>(model.observations[i]);
  }
  w.Put<uint64_t>(model.descriptors.rows());
  for (Eigen::Index i = 0; i < model.descriptors.rows(); ++i) {
    w.Put<uint32_t>(model.descriptor_point[i]);
    w.PutBytes(model.descriptors.row(i).data(), kDescriptorDim);
  }
  w.Put<uint64_t>(model.locations.size());
  for (const NamedLocation& l : model.locations) {
    w.Put<int32_t>(l.id);
    w.PutString(l.name);
    w.PutVector(l.position);
  }
  w.Put<uint64_t>(model.frames.size());
  for (const ModelFrame& f : model.frames) {
    w.Put<int32_t>(f.frame_index);
    w.Put<double>(f.timestamp);
    w.PutQuaternion(f.cam_from_model.rotation);
    w.PutVector(f.cam_from_model.translation);
  }
  w.PutString(model.provenance.tool_version);
  w.PutString(model.provenance.dataset);
  w.PutString(model.provenance.created_utc);
  w.PutString(model.provenance.settings_json);

  const std::string& payload = w.str();
  Writer file;
  file.PutBytes(kMagic, sizeof(kMagic));
  file.Put<uint32_t>(kModelVersion);
  file.Put<uint32_t>(0);
  file.Put<uint64_t>(payload.size());
  file.Put<uint32_t>(Crc32(payload.data(), payload.size()));
  file.str().append(payload);
  return std::move(file.str());
}

namespace {

// The payload of a .vlm file's bytes, after checking the magic, version
// (into *version), size and checksum of its header.
std::string_view CheckedPayload(const std::string& bytes,
                                const std::string& name, uint32_t* version) {
  if (bytes.size() < sizeof(kMagic) ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    throw FileError(name, "not a vl model (wrong magic)");
  }
  if (bytes.size() < kModelHeaderBytes) {
    throw FileError(name, "truncated (" + std::to_string(bytes.size()) +
                              " bytes, shorter than the header)");
  }
  Reader header(bytes.data(), kModelHeaderBytes, name);
  char magic[sizeof(kMagic)];
  header.GetBytes(magic, sizeof(magic));
  *version = header.Get<uint32_t>();
  if (*version < kOldestModelVersion || *version > kModelVersion) {
    throw FileError(name, "unsupported model version " +
                              std::to_string(*version) +
                              " (this build reads versions " +
                              std::to_string(kOldestModelVersion) + " to " +
                              std::to_string(kModelVersion) + ")");
  }
  header.Get<uint32_t>();
  const uint64_t payload_size = header.Get<uint64_t>();
  const uint32_t crc = header.Get<uint32_t>();
  const std::size_t have = bytes.size() - kModelHeaderBytes;
  if (payload_size > have) {
    throw FileError(
        name, "truncated (header says " + std::to_string(payload_size) +
                  " payload bytes, file has " + std::to_string(have) + ")");
  }
  if (payload_size < have) {
    throw FileError(name, "corrupt (" + std::to_string(have - payload_size) +
                              " bytes after the payload)");
  }
  const char* payload = bytes.data() + kModelHeaderBytes;
  if (Crc32(payload, payload_size) != crc) {
    throw FileError(name, "corrupt (checksum mismatch)");
  }
  return std::string_view(payload, payload_size);
}

// The payload's sections, in file order (see SerializeModel).
void GetAlignment(Reader& r, Model* model) {
  model->world_from_model.scale = r.GetFinite("scale");
  if (!(model->world_from_model.scale > 0.0)) {
    r.Fail("non-positive model scale");
  }
  model->world_from_model.rotation = r.GetQuaternion();
  model->world_from_model.translation = r.GetVector("translation");
  const uint8_t has_origin = r.Get<uint8_t>();
  GeoPoint origin;
  origin.lat = r.GetFinite("latitude");
  origin.lon = r.GetFinite("longitude");
  origin.alt = r.GetFinite("altitude");
  if (has_origin > 1) r.Fail("corrupt payload (geo origin flag)");
  if (has_origin) model->geo_origin = origin;
}

void GetPointsAndDescriptors(Reader& r, Model* model) {
  const std::size_t num_points = r.GetCount(kModelBytesPerPoint, "point");
  model->points.resize(num_points);
  model->observations.resize(num_points);
  for (std::size_t i = 0; i < num_points; ++i) {
    model->points[i] = r.GetVector("point coordinate");
    model->observations[i] = r.Get<uint32_t>();
  }
  const std::size_t num_desc =
      r.GetCount(kModelBytesPerDescriptor, "descriptor");
  model->descriptors.resize(static_cast<Eigen::Index>(num_desc),
                            kDescriptorDim);
  model->descriptor_point.resize(num_desc);
  for (std::size_t i = 0; i < num_desc; ++i) {
    const uint32_t id = r.Get<uint32_t>();
    if (id >= num_points) {
      r.Fail("corrupt payload (descriptor names a missing point)");
    }
    model->descriptor_point[i] = id;
    r.GetBytes(model->descriptors.row(static_cast<Eigen::Index>(i)).data(),
               kDescriptorDim);
  }
}

void GetLocationsAndFrames(Reader& r, Model* model) {
  const std::size_t num_locations = r.GetCount(4 + 8 + 24, "location");
  model->locations.resize(num_locations);
  for (NamedLocation& l : model->locations) {
    l.id = r.Get<int32_t>();
    l.name = r.GetString();
    l.position = r.GetVector("location");
  }
  const std::size_t num_frames = r.GetCount(4 + 8 + 32 + 24, "frame");
  model->frames.resize(num_frames);
  for (ModelFrame& f : model->frames) {
    f.frame_index = r.Get<int32_t>();
    f.timestamp = r.GetFinite("frame time");
    const Eigen::Quaterniond q = r.GetQuaternion();
    f.cam_from_model = Rigid3d(q, r.GetVector("frame position"));
  }
}

void GetProvenance(Reader& r, Model* model) {
  model->provenance.tool_version = r.GetString();
  model->provenance.dataset = r.GetString();
  model->provenance.created_utc = r.GetString();
  model->provenance.settings_json = r.GetString();
}

}  // namespace

Model ParseModel(const std::string& bytes, const std::string& name) {
  uint32_t version = 0;
  const std::string_view payload = CheckedPayload(bytes, name, &version);
  Reader r(payload.data(), payload.size(), name);
  Model model;
  model.camera = GetCamera(r, version);
  GetAlignment(r, &model);
  GetPointsAndDescriptors(r, &model);
  GetLocationsAndFrames(r, &model);
  GetProvenance(r, &model);
  if (!r.AtEnd()) r.Fail("corrupt payload (unexpected bytes at the end)");
  return model;
}

void SaveModel(const std::filesystem::path& path, const Model& model) {
  WriteFileAtomic(path, SerializeModel(model));
}

Model LoadModel(const std::filesystem::path& path) {
  return ParseModel(ReadFile(path), path.string());
}

}  // namespace vl
