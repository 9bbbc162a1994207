#include "localizer/model/ply.h"

#include <cstdint>

#include "localizer/base/file_util.h"

namespace vl {
namespace {

template <typename T>
void Put(std::ostream& out, T value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

}  // namespace

void WritePly(const std::filesystem::path& path, const Model& model,
              bool with_cameras) {
  model.CheckConsistent();
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "ply\nformat binary_little_endian 1.0\n"
      << "comment vl model " << model.provenance.dataset << "\n"
      << "element vertex " << model.points.size() << "\n"
      << "property double x\nproperty double y\nproperty double z\n"
      << "property uint observations\n";
  if (with_cameras) {
    out << "element camera " << model.frames.size() << "\n"
        << "property double x\nproperty double y\nproperty double z\n"
        << "property int frame\n";
  }
  out << "end_header\n";
  for (std::size_t i = 0; i < model.points.size(); ++i) {
    const Eigen::Vector3d p = model.WorldPoint(i);
    Put<double>(out, p.x());
    Put<double>(out, p.y());
    Put<double>(out, p.z());
    Put<uint32_t>(out, model.observations[i]);
  }
  if (with_cameras) {
    for (const ModelFrame& f : model.frames) {
      const Eigen::Vector3d c =
          model.world_from_model * f.cam_from_model.Inverse().translation;
      Put<double>(out, c.x());
      Put<double>(out, c.y());
      Put<double>(out, c.z());
      Put<int32_t>(out, f.frame_index);
    }
  }
  file.Commit();
}

}  // namespace vl
