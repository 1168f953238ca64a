#include "clearance/proximity/collision_bodies.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <set>

#include "clearance/geometry/stpbv_binary.hpp"
#include "clearance/geometry/stpbv_simplify.hpp"
#include "clearance/proximity/error.hpp"

namespace clearance::proximity {
namespace fs = std::filesystem;

namespace {

struct Fnv1a {
  std::uint64_t h = 14695981039346656037ull;
  void add(const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < size; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  }
};

std::shared_ptr<const geometry::StpBv> readCached(const std::string& file) {
  if (!fs::exists(file)) return nullptr;
  try {
    return std::make_shared<const geometry::StpBv>(geometry::readStpBvBinary(file));
  } catch (const std::exception&) {
    return nullptr;  // a damaged entry is rebuilt and overwritten
  }
}

void writeCached(const geometry::StpBv& volume, const std::string& dir, const std::string& file) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return;  // an unwritable cache only costs start-up time
  // Write then rename, so that a concurrent reader never sees half a file.
  const std::string tmp = file + ".tmp" + std::to_string(std::random_device{}());
  try {
    geometry::writeStpBvBinary(volume.description(), tmp);
    fs::rename(tmp, file, ec);
  } catch (const std::exception&) {
  }
  fs::remove(tmp, ec);
}

}  // namespace

std::string simplifyKey(double max_error, int max_vertices) {
  Fnv1a f;
  f.add(&max_error, sizeof max_error);
  f.add(&max_vertices, sizeof max_vertices);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(f.h));
  return hex;
}

std::string stpbvCacheKey(const std::vector<Eigen::Vector3d>& points, const Radii& radii) {
  Fnv1a f;
  f.add(kStpBvCacheVersion, std::strlen(kStpBvCacheVersion));
  for (const auto& p : points)
    f.add(p.data(), 3 * sizeof(double));
  f.add(&radii.r, sizeof radii.r);
  f.add(&radii.R, sizeof radii.R);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(f.h));
  return hex;
}

std::vector<CollisionBody> buildCollisionBodies(const model::RobotDescription& robot,
                                                const ProximityConfig& config,
                                                BodyBuildStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  std::set<std::string> links;
  for (const auto& b : robot.bodies)
    links.insert(b.link);
  for (const auto& [link, radii] : config.overrides)
    if (!links.count(link))
      throw ConfigError("proximity.overrides." + link +
                        ": no body of that name (links with collision geometry only)");
  for (const auto& [link, simplify] : config.simplify_links)
    if (!links.count(link))
      throw ConfigError("proximity.simplify.links." + link +
                        ": no body of that name (links with collision geometry only)");

  std::vector<CollisionBody> bodies;
  BodyBuildStats local;
  for (const auto& geometry : robot.bodies) {
    CollisionBody body;
    body.link = geometry.link;
    body.link_index = geometry.link_index;
    const auto it = config.overrides.find(geometry.link);
    const Radii requested = it != config.overrides.end() ? it->second : config.radii;
    const auto sit = config.simplify_links.find(geometry.link);
    const ProximityConfig::Simplify simplify =
        sit != config.simplify_links.end() ? sit->second : config.simplify;
    const std::string key =
        stpbvCacheKey(geometry.points, requested) +
        (simplify.max_error > 0.0 ? "-s" + simplifyKey(simplify.max_error, simplify.max_vertices)
                                  : "");
    const std::string file =
        config.cache_dir.empty()
            ? ""
            : (fs::path(config.cache_dir) / (geometry.link + "-" + key + ".stpbv")).string();
    if (!file.empty()) body.volume = readCached(file);
    if (body.volume) {
      body.from_cache = true;
      ++local.from_cache;
    } else {
      geometry::StpBvOptions options;
      options.r = requested.r;
      options.R = requested.R;
      geometry::StpBvBuildReport report;
      try {
        if (simplify.max_error > 0.0) {
          geometry::StpBvSimplifyReport reduced;
          body.volume = std::make_shared<const geometry::StpBv>(geometry::simplifyStpBv(
              geometry.points, options, {simplify.max_error, simplify.max_vertices}, &reduced));
          report.note =
              "simplified: " + std::to_string(reduced.hull_vertices) + " -> " +
              std::to_string(reduced.vertices) + " vertices, support within " +
              std::to_string(reduced.bound) + " m above the unsimplified body's" +
              (reduced.max_vertices_met ? "" : " (more than max_vertices: max_error wins)");
        } else {
          body.volume = std::make_shared<const geometry::StpBv>(
              geometry::buildStpBv(geometry.points, options, &report));
        }
      } catch (const std::exception& e) {
        throw ConfigError("body '" + geometry.link + "': cannot build its STP-BV: " + e.what());
      }
      body.note = report.note;
      ++local.built;
      if (!file.empty()) writeCached(*body.volume, config.cache_dir, file);
    }
    body.radii = Radii{body.volume->smallRadius(), body.volume->bigRadius()};
    if (body.radii.R != requested.R && body.note.empty())
      body.note =
          "R enlarged from " + std::to_string(requested.R) + " to " + std::to_string(body.radii.R);
    body.bound = body.volume->boundingSphere();  // contains the hull too: the broad phase holds
    if (config.volumes == ProximityConfig::Volumes::Hull) {
      try {
        body.shape = std::make_shared<const geometry::ConvexPolytope>(
            geometry::ConvexPolytope::fromPoints(geometry.points));
      } catch (const std::exception& e) {
        throw ConfigError("body '" + geometry.link + "': cannot build its hull: " + e.what());
      }
    } else {
      body.shape = body.volume;
    }
    bodies.push_back(std::move(body));
  }
  local.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (stats) *stats = local;
  return bodies;
}

}  // namespace clearance::proximity
