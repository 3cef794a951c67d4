#include "io/h5md_reader.hpp"

#include <H5Cpp.h>

#include <tuple>

#include <fmt/format.h>

#include "shaker/scene.hpp"

namespace shaker {

namespace {

// H5Lexists fails on a path whose parent is missing: test each prefix in turn.
bool path_exists(const H5::H5File& file, const std::string& path) {
  for (std::size_t slash = path.find('/'); ; slash = path.find('/', slash + 1)) {
    if (!file.nameExists(path.substr(0, slash))) return false;
    if (slash == std::string::npos) return true;
  }
}

bool has_attribute(const H5::Group& g, const std::string& name) { return g.attrExists(name); }

double real_attribute(const H5::Group& g, const std::string& name, double fallback) {
  if (!has_attribute(g, name)) return fallback;
  double value = fallback;
  g.openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &value);
  return value;
}

std::string string_attribute(const H5::Group& g, const std::string& name, const std::string& fallback) {
  if (!has_attribute(g, name)) return fallback;
  H5::Attribute attribute = g.openAttribute(name);
  std::string value;
  attribute.read(attribute.getStrType(), value);
  return value;
}

// The x component of a [frames][3] element of the box, or nothing when the file has none.
std::vector<double> box_column(const H5::H5File& file, const std::string& path, hsize_t frames) {
  if (!path_exists(file, path)) return {};
  H5::DataSet set = file.openDataSet(path);
  hsize_t dims[2] = {0, 0};
  if (set.getSpace().getSimpleExtentNdims() != 2) throw std::runtime_error(path + " is not [frames][3]");
  set.getSpace().getSimpleExtentDims(dims);
  if (dims[0] != frames || dims[1] != 3)
    throw std::runtime_error(fmt::format("{} holds {} x {} values, not {} frames x 3", path, dims[0], dims[1], frames));
  std::vector<double> rows(3 * frames), x(frames);
  if (frames > 0) set.read(rows.data(), H5::PredType::NATIVE_DOUBLE);
  for (hsize_t k = 0; k < frames; ++k) x[k] = rows[3 * k];
  return x;
}

}  // namespace

struct H5mdReader::Impl {
  std::filesystem::path path;
  H5::H5File file;
  StoredRunInfo run;
  H5::DataSet position, velocity, spin;
  bool has_spin = false;

  void read_rows(H5::DataSet& set, std::size_t k, std::vector<Vec3>& out) const {
    H5::DataSpace space = set.getSpace();
    hsize_t dims[3] = {0, 0, 0};
    if (space.getSimpleExtentNdims() != 3) throw std::runtime_error("a particle dataset is not [frames][N][3]");
    space.getSimpleExtentDims(dims);
    if (dims[1] != static_cast<hsize_t>(run.info.n) || dims[2] != 3)
      throw std::runtime_error(fmt::format("a particle dataset holds {} x {} values per frame, not N = {} x 3", dims[1], dims[2], run.info.n));
    if (k >= dims[0]) throw std::runtime_error(fmt::format("frame {} of {} does not exist", k, dims[0]));
    const hsize_t offset[3] = {k, 0, 0}, count[3] = {1, dims[1], 3};
    space.selectHyperslab(H5S_SELECT_SET, count, offset);
    H5::DataSpace memory(3, count);
    out.resize(dims[1]);
    set.read(out.front().data(), H5::PredType::NATIVE_DOUBLE, memory, space);
  }
};

H5mdReader::H5mdReader(const std::filesystem::path& run_h5) : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  m.path = run_h5;
  H5::Exception::dontPrint();
  if (!std::filesystem::exists(run_h5)) throw std::runtime_error(fmt::format("'{}' does not exist", run_h5.string()));
  try {
    m.file = H5::H5File(run_h5.string(), H5F_ACC_RDONLY);
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("'{}' is not a readable HDF5 file (truncated or corrupted?): {}", run_h5.string(), e.getDetailMsg()));
  }
  try {
    if (!path_exists(m.file, "parameters") || !path_exists(m.file, "particles/all/position/value"))
      throw std::runtime_error("it has no /parameters group or no particles/all/position (not written by shaker?)");
    const H5::Group params = m.file.openGroup("parameters");
    auto& info = m.run.info;
    info.n = static_cast<int>(real_attribute(params, "N", 0));
    info.box_side = real_attribute(params, "L", 0);
    info.lambda = real_attribute(params, "lambda", 0);
    info.inertia_q = real_attribute(params, "q", 0.4);
    info.scene_name = string_attribute(params, "name", run_h5.parent_path().filename().string());
    info.out_dir = run_h5.parent_path();
    info.periodic_x = boundary_named(string_attribute(params, "x_boundary", "walls")) == Boundary::Periodic;
    info.periodic_yz = boundary_named(string_attribute(params, "lateral", "walls")) == Boundary::Periodic;
    m.run.law = shaker_law_named(string_attribute(params, "law", "sawtooth"));  // files before the attribute: saw-tooth
    m.run.phase = real_attribute(params, "phase", 0);
    if (info.n <= 0 || info.box_side <= 0) throw std::runtime_error("/parameters lacks N or L");

    // Each sphere's mass and diameter (files before they were stored: one species, 1 and 1).
    for (const auto& [path, target, scale] : {std::tuple{"particles/all/mass", &info.masses, 1.0},
                                              std::tuple{"particles/all/diameter", &info.radii, 0.5}}) {
      if (!path_exists(m.file, path)) continue;
      H5::DataSet set = m.file.openDataSet(path);
      std::vector<double> column(static_cast<std::size_t>(set.getSpace().getSimpleExtentNpoints()));
      if (column.size() != static_cast<std::size_t>(info.n))
        throw std::runtime_error(fmt::format("{} holds {} values, not N = {}", path, column.size(), info.n));
      set.read(column.data(), H5::PredType::NATIVE_DOUBLE);
      for (double v : column) target->push_back(static_cast<float>(scale * v));
    }

    m.position = m.file.openDataSet("particles/all/position/value");
    m.velocity = m.file.openDataSet("particles/all/velocity/value");
    m.has_spin = path_exists(m.file, "particles/all/angular_velocity/value");
    if (m.has_spin) m.spin = m.file.openDataSet("particles/all/angular_velocity/value");
    info.rough = m.has_spin;

    H5::DataSet times = m.file.openDataSet("particles/all/position/time");
    hsize_t frames = 0;
    times.getSpace().getSimpleExtentDims(&frames);
    if (frames > 0 && times.getStorageSize() < frames * sizeof(double))
      throw std::runtime_error("particles/all/position/time is truncated");
    m.run.frame_times.resize(frames);
    if (frames > 0) times.read(m.run.frame_times.data(), H5::PredType::NATIVE_DOUBLE);
    m.run.frame_box_x = box_column(m.file, "particles/all/box/displacement/value", frames);
    m.run.frame_box_v = box_column(m.file, "particles/all/box/velocity/value", frames);
    if (m.run.frame_box_x.empty() || m.run.frame_box_v.empty()) {  // written before they were stored
      const BoxMotion box(m.run.law, info.lambda, m.run.phase);
      m.run.frame_box_x.clear();
      m.run.frame_box_v.clear();
      for (double t : m.run.frame_times) {
        m.run.frame_box_x.push_back(box.X(t));
        m.run.frame_box_v.push_back(box.V(t));
      }
    }
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("'{}' is damaged (truncated or corrupted?): {}", run_h5.string(), e.getDetailMsg()));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("'{}': {}", run_h5.string(), e.what()));
  } catch (const std::invalid_argument& e) {  // an unknown name of a kind
    throw std::runtime_error(fmt::format("'{}': /parameters: {}", run_h5.string(), e.what()));
  }
}

H5mdReader::~H5mdReader() = default;

const StoredRunInfo& H5mdReader::run() const { return impl_->run; }

void H5mdReader::read_frame(std::size_t k, std::vector<Vec3>& position, std::vector<Vec3>& velocity,
                            std::vector<Vec3>& spin) const {
  try {
    impl_->read_rows(impl_->position, k, position);
    impl_->read_rows(impl_->velocity, k, velocity);
    if (impl_->has_spin) impl_->read_rows(impl_->spin, k, spin);
    else spin.clear();
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("'{}' frame {} is damaged (checksum or read error): {}", impl_->path.string(), k, e.getDetailMsg()));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("'{}' frame {}: {}", impl_->path.string(), k, e.what()));
  }
}

EnergySample stored_frame_energies(const StoredRunInfo& run, std::size_t k, const std::vector<Vec3>& velocity,
                                   const std::vector<Vec3>& spin) {
  EnergySample e;
  e.time = run.frame_times[k];
  e.box_x = run.frame_box_x[k];
  e.box_v = run.frame_box_v[k];
  // Each sphere weighs its mass (a mixture's, stored in the file; else 1): energies 1/2 m v^2,
  // the centre of mass moving at sum m v / sum m, moments of inertia q m a^2.
  const auto mass = [&](std::size_t i) { return run.info.masses.size() == velocity.size() ? double{run.info.masses[i]} : 1.0; };
  Vec3 momentum = Vec3::Zero();
  double total = 0;
  for (std::size_t i = 0; i < velocity.size(); ++i) {
    momentum += mass(i) * velocity[i];
    total += mass(i);
  }
  const Vec3 mean = momentum / total;
  const Vec3 box_velocity(e.box_v, 0, 0);
  for (std::size_t i = 0; i < velocity.size(); ++i) {
    const Vec3& v = velocity[i];
    e.lab += 0.5 * mass(i) * v.cwiseProduct(v);
    e.box += 0.5 * mass(i) * (v - box_velocity).cwiseProduct(v - box_velocity);
    e.com += 0.5 * mass(i) * (v - mean).cwiseProduct(v - mean);
  }
  for (std::size_t i = 0; i < spin.size(); ++i) {
    const double a = run.info.radii.size() == spin.size() ? double{run.info.radii[i]} : run.info.radius;
    e.rot += 0.5 * (run.info.inertia_q * a * a * mass(i)) * spin[i].cwiseProduct(spin[i]);
  }
  const double n = static_cast<double>(velocity.size());
  e.lab /= n;
  e.box /= n;
  e.com /= n;
  if (!spin.empty()) e.rot /= n;
  return e;
}

}  // namespace shaker
