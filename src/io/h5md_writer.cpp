// run.h5 in the H5MD 1.1 layout (https://www.nongnu.org/h5md/), units and frames of reference
// as io/h5md_layout.hpp says:
//
//   particles/all/position          box frame: x relative to the moving box, inside [0, L]^3
//   particles/all/velocity          lab frame, sampled with position (hard-linked step, time)
//   particles/all/angular_velocity  rough spheres only (a custom element), likewise
//   particles/all/box               edges [frames][3][3] (the cube L, time-dependent so that every
//                                   particle frame has its box), displacement and velocity
//                                   [frames][3] (X(t), 0, 0) and (V(t), 0, 0): the box's motion
//   particles/all/mass              each sphere's mass [N], time-independent (a dataset, as H5MD
//                                   allows), and particles/all/diameter [N] (not an H5MD element,
//                                   in sigma): what a mixture is drawn and weighed with
//   observables/*                   energies and box_x at every sample (their own step, time)
//
// A frame at the time of the last one (the final state after a periodic frame at the same
// instant) is not stored again: H5MD's time and step increase along an element.
#include <H5Cpp.h>

#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include "io/h5md_layout.hpp"
#include "io/hdf5_lock.hpp"
#include "io/outputs.hpp"
#include "shaker/version.hpp"

namespace shaker {

namespace {

// A time-dependent H5MD element: step, time and value datasets, or only value when it is
// sampled with another element (its step and time are then hard links to that one's). Rows are
// staged in memory and written together: each HDF5 write costs tens of microseconds whatever its
// size, which at 20 samples a cycle made a slow run (Table 1's run 26) spend most of its time in
// HDF5.
class Element {
 public:
  Element(H5::Group& parent, const std::string& name, std::vector<hsize_t> shape, const std::string& unit,
          const Element* clock = nullptr)
      : shape_(std::move(shape)), own_clock_(clock == nullptr) {
    group_ = parent.createGroup(name);
    if (own_clock_) {
      step_ = extendible(group_, "step", H5::PredType::NATIVE_INT64, {});
      time_ = extendible(group_, "time", H5::PredType::NATIVE_DOUBLE, {});
      h5md::set_unit(time_, h5md::time_unit);
    } else {
      for (const char* name : {"step", "time"})
        if (H5Lcreate_hard(clock->group_.getId(), name, group_.getId(), name, H5P_DEFAULT, H5P_DEFAULT) < 0)
          throw H5::GroupIException("Element", std::string("cannot link ") + name);
      step_ = group_.openDataSet("step");
      time_ = group_.openDataSet("time");
    }
    value_ = extendible(group_, "value", H5::PredType::NATIVE_DOUBLE, shape_);
    h5md::set_unit(value_, unit);
  }
  // An element an earlier run wrote, cut back to its first `rows` rows.
  Element(H5::Group& parent, const std::string& name, std::vector<hsize_t> shape, hsize_t rows, bool own_clock)
      : shape_(std::move(shape)), own_clock_(own_clock), rows_(rows) {
    group_ = parent.openGroup(name);
    step_ = group_.openDataSet("step");
    time_ = group_.openDataSet("time");
    value_ = group_.openDataSet("value");
    std::vector<H5::DataSet*> cut = {&value_};
    if (own_clock_) cut.insert(cut.end(), {&step_, &time_});
    for (H5::DataSet* ds : cut) {
      std::vector<hsize_t> dims(ds->getSpace().getSimpleExtentNdims());
      ds->getSpace().getSimpleExtentDims(dims.data());
      if (dims[0] < rows)
        throw std::runtime_error(fmt::format("{}/{} holds {} rows, the checkpoint expects at least {}",
                                             name, ds->getObjName(), dims[0], rows));
      dims[0] = rows;
      ds->extend(dims.data());  // H5Dset_extent: shrinks as well
    }
  }
  H5::DataSet& value() { return value_; }
  // The time of the last row on disk (-infinity when there is none).
  double last_time() const {
    if (rows_ == 0) return -INFINITY;
    H5::DataSpace file_space = time_.getSpace();
    const hsize_t offset = rows_ - 1, count = 1;
    file_space.selectHyperslab(H5S_SELECT_SET, &count, &offset);
    double time = 0;
    time_.read(&time, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &count), file_space);
    return time;
  }
  void stage(long step, double time, const double* values) {
    if (own_clock_) {
      staged_steps_.push_back(step);
      staged_times_.push_back(time);
    }
    staged_values_.insert(staged_values_.end(), values, values + row_size());
    ++staged_;
  }
  std::size_t staged() const { return staged_; }
  void append(long step, double time, const double* values) {  // at once (particle frames)
    stage(step, time, values);
    write_staged();
  }
  void write_staged() {
    const hsize_t count = staged_;
    if (count == 0) return;
    if (own_clock_) {
      append_rows(step_, H5::PredType::NATIVE_INT64, {}, count, staged_steps_.data());
      append_rows(time_, H5::PredType::NATIVE_DOUBLE, {}, count, staged_times_.data());
    }
    append_rows(value_, H5::PredType::NATIVE_DOUBLE, shape_, count, staged_values_.data());
    rows_ += count;
    staged_ = 0;
    staged_steps_.clear();
    staged_times_.clear();
    staged_values_.clear();
  }

 private:
  static H5::DataSet extendible(H5::Group& g, const std::string& name, const H5::PredType& type,
                                const std::vector<hsize_t>& shape) {
    std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk{64};
    hsize_t row = 1;
    for (hsize_t s : shape) {
      dims.push_back(s);
      max.push_back(s);
      row *= s;
    }
    // Chunks of about 64 KiB.
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(1024, 8192 / std::max<hsize_t>(1, row)));
    for (hsize_t s : shape) chunk.push_back(s);
    H5::DSetCreatPropList props;
    props.setChunk(static_cast<int>(chunk.size()), chunk.data());
    props.setFletcher32();  // a damaged file is an error when read, not different numbers
    H5::DataSpace space(static_cast<int>(dims.size()), dims.data(), max.data());
    return g.createDataSet(name, type, space, props);
  }
  std::size_t row_size() const {
    std::size_t size = 1;
    for (hsize_t s : shape_) size *= s;
    return size;
  }
  void append_rows(H5::DataSet& ds, const H5::PredType& type, const std::vector<hsize_t>& shape, hsize_t rows,
                   const void* data) {
    std::vector<hsize_t> dims{rows_ + rows}, offset{rows_}, count{rows};
    for (hsize_t s : shape) {
      dims.push_back(s);
      offset.push_back(0);
      count.push_back(s);
    }
    ds.extend(dims.data());
    H5::DataSpace file_space = ds.getSpace();
    file_space.selectHyperslab(H5S_SELECT_SET, count.data(), offset.data());
    H5::DataSpace mem_space(static_cast<int>(count.size()), count.data());
    ds.write(data, type, mem_space, file_space);
  }

  std::vector<hsize_t> shape_;
  bool own_clock_;
  H5::Group group_;
  H5::DataSet step_, time_, value_;
  hsize_t rows_ = 0;  // on disk
  std::size_t staged_ = 0;
  std::vector<long> staged_steps_;
  std::vector<double> staged_times_, staged_values_;
};

void string_attribute(H5::H5Object& obj, const std::string& name, const std::string& value) {
  H5::StrType type(H5::PredType::C_S1, value.size() + 1);
  obj.createAttribute(name, type, H5::DataSpace(H5S_SCALAR)).write(type, value.c_str());
}

}  // namespace

struct H5mdWriter::Impl {
  std::filesystem::path path, tmp;
  // Held by pointer: after a failed close (a full disk) HDF5 1.10 crashes when the file is
  // closed again, as ~H5File would; such a file is let go instead (see end()).
  std::unique_ptr<H5::H5File> file;
  // Particle frames: position holds the step and time the others link to.
  std::unique_ptr<Element> position, velocity, spin, edges, displacement, box_velocity;
  // Samples: kinetic_energy_lab holds the step and time the others link to.
  std::unique_ptr<Element> lab, box, com, rot, box_x;
  H5::Group particles, observables;
  long n = 0, samples = 0, frames = 0;
  long steps_per_cycle = 1;
  double box_side = 0;
  bool rough = false, periodic_x = false, periodic_yz = false;
  double last_frame_time = -INFINITY;
  bool failed = false;  // a write failed: the file is not finished, so never renamed into place
  std::vector<double> buffer;

  // HDF5's C++ exceptions are not std::exceptions: each write turns them into one that names
  // the file. HDF5 keeps chunks in its caches and allocates them whole, so the disk must hold
  // what is not flushed yet and a chunk's slack besides: a write that would eat into the
  // reserve then is refused before HDF5 sees it (HDF5 1.10 does not survive a full disk).
  static constexpr std::size_t kFlushEvery = std::size_t{4} << 20, kChunkSlack = std::size_t{2} << 20;
  std::size_t unflushed = 0;
  template <class F>
  void writing(F&& write, std::size_t bytes = 0) {
    ensure_free_space(tmp, unflushed + bytes + kChunkSlack);
    try {
      write();
    } catch (const H5::Exception& e) {
      fail(e);
    }
    unflushed += bytes;
    if (unflushed > kFlushEvery) flush_now();
  }
  [[noreturn]] void fail(const H5::Exception& e) {
    failed = true;
    throw std::runtime_error(fmt::format("cannot write '{}' (disk full?): {}", tmp.string(), e.getDetailMsg()));
  }
  // Observables are staged this many samples at a time (a few hundred kB at most).
  static constexpr std::size_t kSamplesPerWrite = 4096;
  void write_observed();

  // The observables, made and reopened in this order: the first holds the step and time the
  // others link to.
  struct Observable {
    std::unique_ptr<Element> Impl::*element;
    const char* name;
    bool vector;  // per axis; else a scalar
    const char* unit;
    bool rough_only;
    std::vector<hsize_t> shape() const { return vector ? std::vector<hsize_t>{3} : std::vector<hsize_t>{}; }
  };
  static constexpr Observable kObservables[] = {
      {&Impl::lab, "kinetic_energy_lab", true, h5md::energy_unit, false},
      {&Impl::box, "kinetic_energy_box", true, h5md::energy_unit, false},
      {&Impl::com, "kinetic_energy_com", true, h5md::energy_unit, false},
      {&Impl::rot, "rotational_energy", true, h5md::energy_unit, true},
      {&Impl::box_x, "box_x", false, h5md::length_unit, false},
  };
  void flush_now() {
    unflushed = 0;
    try {
      write_observed();
      file->flush(H5F_SCOPE_GLOBAL);
    } catch (const H5::Exception& e) {
      fail(e);
    }
  }
};

void H5mdWriter::Impl::write_observed() {
  for (const Observable& o : kObservables)
    if (Element* e = (this->*o.element).get()) e->write_staged();
}

H5mdWriter::H5mdWriter(const Scene& scene, const RunInfo& info) : impl_(std::make_unique<Impl>()) {
  std::lock_guard lock(hdf5_lock());
  auto& m = *impl_;
  m.path = scene.out_dir / "run.h5";
  m.tmp = scene.out_dir / "run.h5.tmp";
  m.n = info.n;
  m.rough = info.rough;
  m.box_side = info.box_side;
  m.periodic_x = info.periodic_x;
  m.periodic_yz = info.periodic_yz;
  m.steps_per_cycle = h5md::steps_per_cycle(scene.samples_per_cycle, scene.trajectory_every);
  H5::Exception::dontPrint();
  try {
    // The latest format checksums all metadata (with Fletcher-32 on the chunks, everything).
    H5::FileAccPropList access;
    access.setLibverBounds(H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    m.file = std::make_unique<H5::H5File>(m.tmp.string(), H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("cannot create '{}': {}", m.tmp.string(), e.getDetailMsg()));
  }
  h5md::write_metadata(*m.file, "shaker", version);

  m.particles = m.file->createGroup("particles");
  H5::Group all = m.particles.createGroup("all");
  const std::vector<hsize_t> per_particle{static_cast<hsize_t>(m.n), 3};
  m.position = std::make_unique<Element>(all, "position", per_particle, h5md::length_unit);
  h5md::set_frame(m.position->value(), "box");
  m.velocity = std::make_unique<Element>(all, "velocity", per_particle, h5md::velocity_unit, m.position.get());
  h5md::set_frame(m.velocity->value(), "lab");
  if (m.rough) {
    m.spin = std::make_unique<Element>(all, "angular_velocity", per_particle, h5md::angular_velocity_unit, m.position.get());
    h5md::set_frame(m.spin->value(), "lab");
  }
  H5::Group box = all.createGroup("box");
  h5md::write_box_attributes(box, info.periodic_x, info.periodic_yz);
  // A matrix of edge vectors, which H5MD 1.1 allows for any box and MDAnalysis 2.4 needs (it
  // reads a vector of edges as a box of zeros).
  m.edges = std::make_unique<Element>(box, "edges", std::vector<hsize_t>{3, 3}, h5md::length_unit, m.position.get());
  m.displacement = std::make_unique<Element>(box, "displacement", std::vector<hsize_t>{3}, h5md::length_unit, m.position.get());
  h5md::set_frame(m.displacement->value(), "lab");
  m.box_velocity = std::make_unique<Element>(box, "velocity", std::vector<hsize_t>{3}, h5md::velocity_unit, m.position.get());
  h5md::set_frame(m.box_velocity->value(), "lab");

  // Fixed per sphere: a time-independent element is a bare dataset.
  for (const auto& [name, values, scale, unit] : {std::tuple{"mass", &info.masses, 1.0, h5md::mass_unit},
                                                  std::tuple{"diameter", &info.radii, 2.0, h5md::length_unit}}) {
    std::vector<double> column(static_cast<std::size_t>(m.n), 1.0);  // one species: sigma = m = 1
    if (values->size() == column.size())
      for (std::size_t i = 0; i < column.size(); ++i) column[i] = scale * (*values)[i];
    const hsize_t count = column.size();
    H5::DataSet set = all.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(1, &count));
    set.write(column.data(), H5::PredType::NATIVE_DOUBLE);
    h5md::set_unit(set, unit);
  }

  m.observables = m.file->createGroup("observables");
  for (const Impl::Observable& o : Impl::kObservables)  // the first finds no clock to link to: it is the clock
    if (m.rough || !o.rough_only) m.*o.element = std::make_unique<Element>(m.observables, o.name, o.shape(), o.unit, m.lab.get());

  H5::Group params = m.file->createGroup("parameters");
  for (auto [name, value] : {std::pair{"N", static_cast<double>(scene.n)}, std::pair{"rho", scene.rho},
                             std::pair{"L", info.box_side}, std::pair{"lambda", info.lambda},
                             std::pair{"eps", scene.restitution.eps}, std::pair{"eps_w", scene.restitution.eps_w},
                             std::pair{"beta", scene.restitution.beta}, std::pair{"beta_w", scene.restitution.beta_w},
                             std::pair{"q", scene.restitution.q}, std::pair{"phase", scene.phase}})
    params.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR)).write(H5::PredType::NATIVE_DOUBLE, &value);
  string_attribute(params, "scene", scene.source.string());
  // What `shaker render` needs to redraw the frames without the scene: the box's law of motion
  // (X(t) = lambda tri(t + phase) for the saw-tooth), the run's name and its boundaries.
  string_attribute(params, "name", scene.name);
  string_attribute(params, "law", name_of(scene.law));
  string_attribute(params, "x_boundary", name_of(scene.x_boundary));
  string_attribute(params, "lateral", name_of(scene.lateral));
  for (auto [name, value] : {std::pair{"samples_per_cycle", scene.samples_per_cycle}, std::pair{"rough", info.rough ? 1 : 0}})
    params.createAttribute(name, H5::PredType::NATIVE_INT, H5::DataSpace(H5S_SCALAR)).write(H5::PredType::NATIVE_INT, &value);
  // step = round(time * steps_per_cycle) in every element (io/h5md_layout.hpp).
  params.createAttribute("steps_per_cycle", H5::PredType::NATIVE_LONG, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_LONG, &m.steps_per_cycle);
}

H5mdWriter::H5mdWriter(const Scene& scene, long samples, long frames) : impl_(std::make_unique<Impl>()) {
  std::lock_guard lock(hdf5_lock());
  auto& m = *impl_;
  m.path = scene.out_dir / "run.h5";
  m.tmp = scene.out_dir / "run.h5.tmp";
  m.n = scene.n;
  m.rough = scene.rough();
  m.box_side = scene.box_side();
  m.periodic_x = scene.x_boundary == Boundary::Periodic;
  m.periodic_yz = scene.lateral == Boundary::Periodic;
  m.steps_per_cycle = h5md::steps_per_cycle(scene.samples_per_cycle, scene.trajectory_every);
  m.samples = samples;
  m.frames = frames;
  H5::Exception::dontPrint();
  std::error_code ec;
  // An interrupted run renamed its file into place; a killed one left the temporary file.
  if (!std::filesystem::exists(m.tmp, ec) && std::filesystem::exists(m.path, ec)) std::filesystem::rename(m.path, m.tmp, ec);
  try {
    // A killed run never closed its file, so the superblock still marks it open for writing and
    // HDF5 refuses to open it; clear the mark as `h5clear -s` does (its property, HDF5 >= 1.10).
    // What the checkpoint promised was flushed before it was written.
    H5::FileAccPropList access;
    hbool_t clear = 1;
    if (H5Pset(access.getId(), "clear_status_flags", &clear) < 0)
      throw std::runtime_error("this HDF5 cannot clear a file's status flags");
    m.file = std::make_unique<H5::H5File>(m.tmp.string(), H5F_ACC_RDWR, H5::FileCreatPropList::DEFAULT, access);
    m.particles = m.file->openGroup("particles");
    H5::Group all = m.particles.openGroup("all");
    H5::Group box = all.openGroup("box");
    const std::vector<hsize_t> per_particle{static_cast<hsize_t>(m.n), 3}, vector{3};
    const auto f = static_cast<hsize_t>(frames), k = static_cast<hsize_t>(samples);
    m.position = std::make_unique<Element>(all, "position", per_particle, f, true);
    m.velocity = std::make_unique<Element>(all, "velocity", per_particle, f, false);
    if (m.rough) m.spin = std::make_unique<Element>(all, "angular_velocity", per_particle, f, false);
    m.edges = std::make_unique<Element>(box, "edges", std::vector<hsize_t>{3, 3}, f, false);
    m.displacement = std::make_unique<Element>(box, "displacement", vector, f, false);
    m.box_velocity = std::make_unique<Element>(box, "velocity", vector, f, false);
    m.last_frame_time = m.position->last_time();
    m.observables = m.file->openGroup("observables");
    for (const Impl::Observable& o : Impl::kObservables)
      if (m.rough || !o.rough_only)
        m.*o.element = std::make_unique<Element>(m.observables, o.name, o.shape(), k, o.element == &Impl::lab);
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("cannot resume '{}': {} (truncated or corrupted?)", m.tmp.string(), e.getDetailMsg()));
  }
}

void H5mdWriter::flush() {
  std::lock_guard lock(hdf5_lock());
  impl_->flush_now();
}

long H5mdWriter::samples() const { return impl_->samples; }
long H5mdWriter::frames() const { return impl_->frames; }

H5mdWriter::~H5mdWriter() {
  std::lock_guard lock(hdf5_lock());
  impl_.reset();
}

void H5mdWriter::begin(const RunInfo&) {}

void H5mdWriter::write(const Frame& f) {
  std::lock_guard lock(hdf5_lock());
  auto& m = *impl_;
  if (!(f.time > m.last_frame_time)) return;  // this instant is stored already
  const double L = m.box_side;
  m.buffer.resize(3 * m.n);
  for (long i = 0; i < m.n; ++i) {
    Vec3 r = f.position[i] - Vec3(f.energy.box_x, 0, 0);
    // A periodic axis: the image inside the box (the engine wraps at cell crossings only).
    for (int axis = 0; axis < 3; ++axis)
      if (axis == 0 ? m.periodic_x : m.periodic_yz) r[axis] -= L * std::floor(r[axis] / L);
    for (int axis = 0; axis < 3; ++axis) m.buffer[3 * i + axis] = r[axis];
  }
  const double edges[9] = {L, 0, 0, 0, L, 0, 0, 0, L};
  const double displacement[3] = {f.energy.box_x, 0, 0}, box_velocity[3] = {f.energy.box_v, 0, 0};
  const long step = h5md::step_at(f.time, m.steps_per_cycle);
  m.writing([&] {
    m.position->append(step, f.time, m.buffer.data());
    m.velocity->append(step, f.time, f.velocity.front().data());
    if (m.spin && !f.angular_velocity.empty()) m.spin->append(step, f.time, f.angular_velocity.front().data());
    m.edges->append(step, f.time, edges);
    m.displacement->append(step, f.time, displacement);
    m.box_velocity->append(step, f.time, box_velocity);
  }, (m.spin ? 9 : 6) * sizeof(double) * m.n);
  m.last_frame_time = f.time;
  ++m.frames;
}

void H5mdWriter::sample(const EnergySample& e, const CollisionCounts&) {
  std::lock_guard lock(hdf5_lock());
  auto& m = *impl_;
  const long step = h5md::step_at(e.time, m.steps_per_cycle);
  ++m.samples;
  m.lab->stage(step, e.time, e.lab.data());
  m.box->stage(step, e.time, e.box.data());
  m.com->stage(step, e.time, e.com.data());
  if (m.rot) m.rot->stage(step, e.time, e.rot.data());
  m.box_x->stage(step, e.time, &e.box_x);
  if (m.lab->staged() >= Impl::kSamplesPerWrite)
    m.writing([&] { m.write_observed(); }, Impl::kSamplesPerWrite * 32 * sizeof(double));
}

void H5mdWriter::end() {
  std::lock_guard lock(hdf5_lock());
  auto& m = *impl_;
  try {
    if (!m.failed) m.writing([&] { m.write_observed(); }, m.lab ? m.lab->staged() * 32 * sizeof(double) : 0);
    for (auto* e : {&m.position, &m.velocity, &m.spin, &m.edges, &m.displacement, &m.box_velocity, &m.lab, &m.box,
                    &m.com, &m.rot, &m.box_x})
      e->reset();
    if (m.failed) {
      (void)m.file.release();  // HDF5 failed a write: the file stays run.h5.tmp, never closed again
      return;
    }
    m.writing([&] {
      m.particles.close();
      m.observables.close();
      m.file->close();
    });
  } catch (const std::runtime_error&) {
    (void)m.file.release();  // as above: a file whose write or close failed is let go
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(m.tmp, m.path, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot rename '{}': {}", m.tmp.string(), ec.message()));
}

}  // namespace shaker
