#include "clearance/geometry/stpbv_binary.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include "clearance/geometry/error.hpp"

namespace clearance::geometry {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the STP-BV binary layout is little-endian; add byte swaps for this host");

constexpr char kMagic[8] = {'C', 'L', 'R', 'S', 'T', 'P', 'B', '\0'};

/// FNV-1a over 64-bit little-endian words (then the tail bytes): a check against damage, not
/// against tampering, at a few GB/s.
std::uint64_t fnv1a(const unsigned char* data, std::size_t size) {
  std::uint64_t h = 14695981039346656037ull;
  std::size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    std::uint64_t word;
    std::memcpy(&word, data + i, 8);
    h ^= word;
    h *= 1099511628211ull;
  }
  for (; i < size; ++i) {
    h ^= data[i];
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
 public:
  template <typename T>
  void put(T value) {
    const auto* p = reinterpret_cast<const unsigned char*>(&value);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  void put(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i)
      put(v[i]);
  }
  void cone(const StpBvConeLimit& c) {
    put(static_cast<std::int32_t>(c.neighbour));
    put(c.cos_angle);
    put(c.axis);
  }
  void plane(const StpBvPlaneLimit& p) {
    put(static_cast<std::int32_t>(p.neighbour));
    put(p.normal);
  }
  std::vector<unsigned char>& bytes() { return bytes_; }

 private:
  std::vector<unsigned char> bytes_;
};

class Reader {
 public:
  Reader(const std::string& path, const std::vector<unsigned char>& bytes, std::size_t end)
      : path_(path), bytes_(bytes), end_(end) {}
  template <typename T>
  T get(const char* what) {
    if (end_ - next_ < sizeof(T)) fail(std::string("truncated before ") + what);
    T value;
    std::memcpy(&value, bytes_.data() + next_, sizeof(T));
    next_ += sizeof(T);
    return value;
  }
  Eigen::Vector3d vector(const char* what) {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i)
      v[i] = get<double>(what);
    return v;
  }
  StpBvConeLimit cone() {
    StpBvConeLimit c;
    c.neighbour = get<std::int32_t>("a cone's neighbour");
    c.cos_angle = get<double>("a cone's cosine");
    c.axis = vector("a cone's axis");
    return c;
  }
  StpBvPlaneLimit plane() {
    StpBvPlaneLimit p;
    p.neighbour = get<std::int32_t>("a plane's neighbour");
    p.normal = vector("a plane's normal");
    return p;
  }
  /// A count that the rest of the file can hold, each item at least `item_bytes` long.
  std::size_t count(const char* what, std::size_t item_bytes) {
    const std::uint32_t n = get<std::uint32_t>(what);
    if (static_cast<std::size_t>(n) * item_bytes > end_ - next_)
      fail(std::string(what) + " " + std::to_string(n) + " is more than the file holds");
    return n;
  }
  bool done() const { return next_ == end_; }
  [[noreturn]] void fail(const std::string& message) const {
    throw GeometryError(path_ + ": not a valid STP-BV binary file: " + message);
  }

 private:
  const std::string& path_;
  const std::vector<unsigned char>& bytes_;
  std::size_t end_;
  std::size_t next_ = sizeof(kMagic);
};

constexpr std::size_t kConeBytes = 4 + 8 * 4, kPlaneBytes = 4 + 8 * 3;
constexpr std::size_t kSmallBytes = 8 * 4 + 4;
constexpr std::size_t kBigBytes = 8 * 4 + 8 * 9 + 3 * kPlaneBytes;
constexpr std::size_t kTorusBytes = 4 + 8 * 8 + 2 * kConeBytes + 2 * kPlaneBytes;

}  // namespace

void writeStpBvBinary(const StpBvDescription& d, const std::string& path) {
  Writer w;
  w.bytes().assign(std::begin(kMagic), std::end(kMagic));
  w.put(static_cast<std::uint32_t>(kStpBvBinaryVersion));
  w.put(d.r);
  w.put(d.R);
  w.put(static_cast<std::uint32_t>(d.small_spheres.size()));
  w.put(static_cast<std::uint32_t>(d.big_spheres.size()));
  w.put(static_cast<std::uint32_t>(d.tori.size()));
  for (const StpBvSmallSphere& s : d.small_spheres) {
    w.put(s.radius);
    w.put(s.center);
    w.put(static_cast<std::uint32_t>(s.cones.size()));
    for (const StpBvConeLimit& c : s.cones)
      w.cone(c);
  }
  for (const StpBvBigSphere& b : d.big_spheres) {
    w.put(b.radius);
    w.put(b.center);
    for (const Eigen::Vector3d& v : b.vertices)
      w.put(v);
    for (const StpBvPlaneLimit& p : b.planes)
      w.plane(p);
  }
  for (const StpBvTorus& t : d.tori) {
    w.put(static_cast<std::uint32_t>(t.real ? 1 : 0));
    w.put(t.circle_radius);
    w.put(t.sphere_radius);
    w.put(t.center);
    w.put(t.axis);
    for (const StpBvConeLimit& c : t.cones)
      w.cone(c);
    for (const StpBvPlaneLimit& p : t.planes)
      w.plane(p);
  }
  w.put(fnv1a(w.bytes().data(), w.bytes().size()));
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw GeometryError(path + ": cannot open the file for writing");
  out.write(reinterpret_cast<const char*>(w.bytes().data()),
            static_cast<std::streamsize>(w.bytes().size()));
  if (!out) throw GeometryError(path + ": cannot write the file");
}

StpBvDescription readStpBvBinary(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw GeometryError(path + ": cannot open the file for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) throw GeometryError(path + ": cannot read the file");
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), size))
    throw GeometryError(path + ": cannot read the file");
  if (bytes.size() < sizeof(kMagic) + 4 + sizeof(std::uint64_t) ||
      std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    throw GeometryError(path + ": not an STP-BV binary file (no CLRSTPB header)");
  const std::size_t end = bytes.size() - sizeof(std::uint64_t);
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + end, sizeof stored);
  Reader r(path, bytes, end);
  const auto version = r.get<std::uint32_t>("the version");
  if (version != kStpBvBinaryVersion)
    r.fail("version " + std::to_string(version) + ", expected " +
           std::to_string(kStpBvBinaryVersion));
  if (fnv1a(bytes.data(), end) != stored) r.fail("its hash does not match (a damaged file)");
  StpBvDescription d;
  d.r = r.get<double>("r");
  d.R = r.get<double>("R");
  const std::size_t small = r.count("the small-sphere count", kSmallBytes);
  const std::size_t big = r.count("the big-sphere count", kBigBytes);
  const std::size_t tori = r.count("the torus count", kTorusBytes);
  d.small_spheres.resize(small);
  for (StpBvSmallSphere& s : d.small_spheres) {
    s.radius = r.get<double>("a small sphere's radius");
    s.center = r.vector("a small sphere's centre");
    s.cones.resize(r.count("a small sphere's cone count", kConeBytes));
    for (StpBvConeLimit& c : s.cones)
      c = r.cone();
  }
  d.big_spheres.resize(big);
  for (StpBvBigSphere& b : d.big_spheres) {
    b.radius = r.get<double>("a big sphere's radius");
    b.center = r.vector("a big sphere's centre");
    for (Eigen::Vector3d& v : b.vertices)
      v = r.vector("a big sphere's vertex");
    for (StpBvPlaneLimit& p : b.planes)
      p = r.plane();
  }
  d.tori.resize(tori);
  for (StpBvTorus& t : d.tori) {
    t.real = r.get<std::uint32_t>("a torus's flag") != 0;
    t.circle_radius = r.get<double>("a torus's circle radius");
    t.sphere_radius = r.get<double>("a torus's sphere radius");
    t.center = r.vector("a torus's centre");
    t.axis = r.vector("a torus's axis");
    for (StpBvConeLimit& c : t.cones)
      c = r.cone();
    for (StpBvPlaneLimit& p : t.planes)
      p = r.plane();
  }
  if (!r.done()) r.fail("bytes left after the last torus");
  return d;
}

}  // namespace clearance::geometry
