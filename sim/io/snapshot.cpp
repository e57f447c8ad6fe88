#include "sim/io/snapshot.hpp"

#include "sim/io/files.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace je::io {

static_assert(std::endian::native == std::endian::little,
              "snapshot format is little-endian; add byte swapping for this host");

namespace {

constexpr char kMagic[8] = {'J', 'E', 'S', 'N', 'A', 'P', 0, 0};
constexpr char kEnd[8] = {'J', 'E', 'E', 'N', 'D', 0, 0, 0};
constexpr const char* kFieldNames[] = {"speed", "pressure", "vorticity", "ux", "uy", "shear"};

class Writer {
 public:
  template <class T> void put(T v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    buf_.insert(buf_.end(), p, p + sizeof(T));
  }
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const char*>(p);
    buf_.insert(buf_.end(), c, c + n);
  }
  void str(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  const std::vector<char>& data() const { return buf_; }

 private:
  std::vector<char> buf_;
};

class Reader {
 public:
  Reader(const std::string& path, std::vector<char> b) : path_(path), buf_(std::move(b)) {}
  template <class T> T get(const char* what) {
    T v;
    require(sizeof(T), what);
    std::memcpy(&v, buf_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  void bytes(void* out, std::size_t n, const char* what) {
    require(n, what);
    if (n) std::memcpy(out, buf_.data() + pos_, n);
    pos_ += n;
  }
  std::string str(const char* what) {
    const auto n = get<std::uint32_t>(what);
    if (n > 1u << 20) fail(std::string("implausible length ") + std::to_string(n) + " of " + what);
    std::string s(n, '\0');
    bytes(s.data(), n, what);
    return s;
  }
  // A count whose items take at least `min_item_bytes` each must fit in what is left,
  // so a corrupt count fails as "truncated" instead of allocating gigabytes.
  std::uint32_t count(const char* what, std::size_t min_item_bytes) {
    const auto n = get<std::uint32_t>(what);
    if (static_cast<std::uint64_t>(n) * min_item_bytes > buf_.size() - pos_)
      truncated(what, static_cast<std::uint64_t>(n) * min_item_bytes);
    return n;
  }
  void require(std::uint64_t n, const char* what) const {
    if (n > buf_.size() - pos_) truncated(what, n);
  }
  std::size_t pos() const { return pos_; }
  std::size_t size() const { return buf_.size(); }
  [[noreturn]] void fail(const std::string& msg) const {
    throw InputError(path_, "snapshot", "snapshot " + path_ + ": " + msg + " (at byte " +
                                            std::to_string(pos_) + ")");
  }

 private:
  [[noreturn]] void truncated(const char* what, std::uint64_t n) const {
    throw InputError(path_, "snapshot", "snapshot " + path_ + ": truncated at byte " +
                                            std::to_string(buf_.size()) + " while reading " + what +
                                            " (needs " + std::to_string(n) + " bytes at byte " +
                                            std::to_string(pos_) + ")");
  }
  std::string path_;
  std::vector<char> buf_;
  std::size_t pos_ = 0;
};

void put_field(Writer& w, const FieldView& f) {
  if (f.empty()) return;
  const std::size_t n = static_cast<std::size_t>(f.nx) * f.ny;
  ensure(f.nx > 0 && f.ny > 0 && f.data.size() >= n, "write_snapshot: field size mismatch");
  w.str(f.name);
  w.str(f.unit);
  w.put<std::int32_t>(f.nx);
  w.put<std::int32_t>(f.ny);
  w.bytes(f.data.data(), n * sizeof(float));
}

}  // namespace

void write_snapshot(const std::string& path, const FrameView& v) {
  Writer w;
  w.bytes(kMagic, sizeof kMagic);
  w.put<std::uint32_t>(kSnapshotVersion);
  w.str(v.scene_name);
  w.str(v.effects);
  for (double d : {v.time_s, v.inlet_velocity, v.lx, v.ly, v.dx, v.jet_axis_x}) w.put<double>(d);
  const FieldView* fields[] = {&v.speed, &v.pressure, &v.vorticity, &v.ux, &v.uy, &v.shear};
  std::uint32_t nf = 0;
  for (const FieldView* f : fields) nf += !f->empty();
  w.put<std::uint32_t>(nf);
  for (int k = 0; k < 6; ++k) {
    if (fields[k]->empty()) continue;
    FieldView named = *fields[k];
    named.name = kFieldNames[k];  // the slot defines the name (readers restore by name)
    put_field(w, named);
  }
  w.put<std::uint32_t>(static_cast<std::uint32_t>(v.disks.size()));
  for (const DiskDraw& d : v.disks) {
    w.put<float>(d.x); w.put<float>(d.y); w.put<float>(d.r);
    w.put<std::uint8_t>(static_cast<std::uint8_t>(d.kind));
    w.put<float>(d.speed); w.put<float>(d.displacement);
    w.put<std::uint8_t>(d.prominent); w.put<std::uint8_t>(d.first_mover);
  }
  w.put<std::uint32_t>(static_cast<std::uint32_t>(v.nozzles.size()));
  for (const Segment& s : v.nozzles) {
    w.put<float>(s.x0); w.put<float>(s.y0); w.put<float>(s.x1); w.put<float>(s.y1);
  }
  w.bytes(kEnd, sizeof kEnd);

  try {
    write_file_atomic(path, w.data().data(), w.data().size());  // checked, atomic (files.hpp)
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("write_snapshot " + path + ": " + e.what());
  }
}

Snapshot Snapshot::read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "snapshot", "snapshot " + path + ": cannot open file");
  std::vector<char> buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Reader r(path, std::move(buf));
  char magic[8] = {};
  const std::size_t head = std::min<std::size_t>(sizeof magic, r.size());
  r.bytes(magic, head, "magic");
  if (head == 0 || std::memcmp(magic, kMagic, std::min<std::size_t>(head, 6)) != 0)
    r.fail("bad magic: not a jeterosion snapshot (expected \"JESNAP\")");
  r.require(sizeof magic - head, "magic");  // a prefix of the magic: truncated
  const auto version = r.get<std::uint32_t>("format version");
  if (version == 0 || version > kSnapshotVersion)
    r.fail("unsupported version " + std::to_string(version) + " (this build reads up to " +
           std::to_string(kSnapshotVersion) + ")");
  Snapshot s;
  s.scene_name = r.str("scene name");
  s.effects = r.str("effects");
  s.time_s = r.get<double>("time");
  s.inlet_velocity = r.get<double>("inlet velocity");
  s.lx = r.get<double>("lx");
  s.ly = r.get<double>("ly");
  s.dx = r.get<double>("dx");
  s.jet_axis_x = r.get<double>("jet axis");
  const std::uint32_t nf = r.count("field count", 16);
  if (nf > 6) r.fail("field count " + std::to_string(nf) + " > 6");
  for (std::uint32_t k = 0; k < nf; ++k) {
    Field f;
    f.name = r.str("field name");
    f.unit = r.str("field unit");
    f.nx = r.get<std::int32_t>("field nx");
    f.ny = r.get<std::int32_t>("field ny");
    bool known = false;
    for (const char* n : kFieldNames) known |= f.name == n;
    if (!known) r.fail("unknown field '" + f.name + "'");
    for (const Field& g : s.fields)
      if (g.name == f.name) r.fail("field '" + f.name + "' stored twice");
    if (f.nx <= 0 || f.ny <= 0 || f.nx > (1 << 20) || f.ny > (1 << 20))
      r.fail("field '" + f.name + "' has bad size " + std::to_string(f.nx) + " x " + std::to_string(f.ny));
    const std::uint64_t n = static_cast<std::uint64_t>(f.nx) * f.ny;
    r.require(n * sizeof(float), "field data");  // before allocating
    f.data.resize(n);
    r.bytes(f.data.data(), n * sizeof(float), "field data");
    s.fields.push_back(std::move(f));
  }
  const std::uint32_t nd = r.count("disk count", 23);
  s.disks.resize(nd);
  for (DiskDraw& d : s.disks) {
    d.x = r.get<float>("disk");
    d.y = r.get<float>("disk");
    d.r = r.get<float>("disk");
    const auto kind = r.get<std::uint8_t>("disk");
    if (kind > static_cast<std::uint8_t>(DiskKind::Grain)) r.fail("bad disk kind " + std::to_string(kind));
    d.kind = static_cast<DiskKind>(kind);
    d.speed = r.get<float>("disk");
    d.displacement = r.get<float>("disk");
    d.prominent = r.get<std::uint8_t>("disk") != 0;
    d.first_mover = r.get<std::uint8_t>("disk") != 0;
  }
  const std::uint32_t nn = r.count("nozzle count", 16);
  s.nozzles.resize(nn);
  for (Segment& g : s.nozzles) {
    g.x0 = r.get<float>("nozzle");
    g.y0 = r.get<float>("nozzle");
    g.x1 = r.get<float>("nozzle");
    g.y1 = r.get<float>("nozzle");
  }
  char end[8];
  r.bytes(end, sizeof end, "end marker");
  if (std::memcmp(end, kEnd, sizeof end) != 0) r.fail("bad end marker (file corrupt)");
  if (r.pos() != r.size()) r.fail("trailing bytes after the end marker");
  return s;
}

FrameView Snapshot::view() const {
  FrameView v;
  v.scene_name = scene_name;
  v.effects = effects;
  v.time_s = time_s;
  v.inlet_velocity = inlet_velocity;
  v.lx = lx;
  v.ly = ly;
  v.dx = dx;
  v.jet_axis_x = jet_axis_x;
  for (const Field& f : fields) {
    FieldView fv{f.data, f.nx, f.ny, f.name, f.unit};
    if (f.name == "speed") v.speed = fv;
    else if (f.name == "pressure") v.pressure = fv;
    else if (f.name == "vorticity") v.vorticity = fv;
    else if (f.name == "ux") v.ux = fv;
    else if (f.name == "uy") v.uy = fv;
    else if (f.name == "shear") v.shear = fv;
  }
  v.disks = disks;
  v.nozzles = nozzles;
  return v;
}

}  // namespace je::io
