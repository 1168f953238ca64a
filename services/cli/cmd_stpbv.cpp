// `clearance stpbv`: builds the STP-BV of a body and writes it in the reference text layout.
//
//   clearance stpbv (--urdf FILE [--package-path NAME=DIR]... --link LINK | --hull FILE |
//                    --points FILE) --r R1 --R R2 --out FILE.txt [--mesh FILE.obj] [--no-volume]
//                   [--simplify-error E [--simplify-vertices N]]
//                   [--json]
//
// --urdf: the link's collision points in the link frame; --hull: a qhull `.otp` or `-ch.txt`
// (its hull vertices); --points: "x y z" lines. Metres, in the file's (link's) frame.
// Prints the patch counts (`small`, `big` triangles, real `tori`), the R used (a body too large
// for R gets a larger one, see buildStpBv), the hull volume, the STP-BV volume (inscribed
// tessellations at two resolutions, Richardson-extrapolated; `volume_error` is the estimate of
// its error, see stpbv_mesh.hpp) and volume_increase = volume / hull_volume - 1.

#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "clearance/geometry/convex_hull.hpp"
#include "clearance/geometry/sch_io.hpp"
#include "clearance/geometry/stpbv_builder.hpp"
#include "clearance/geometry/stpbv_mesh.hpp"
#include "clearance/geometry/stpbv_simplify.hpp"
#include "cli.hpp"

#include <clearance/model/urdf_loader.hpp>

namespace clearance::cli {
namespace {

/// Tessellation level of the OBJ file, and the most the volume estimate uses (levels 3 and 4
/// are meshed); large bodies get a coarser level within kVolumePointBudget support points.
constexpr int kVolumeSubdivisions = 3;
constexpr std::size_t kVolumePointBudget = 300000;

std::vector<Eigen::Vector3d> pointsFromUrdf(const Args& args) {
  model::LoadOptions options;
  for (const auto& spec : args.all("package-path")) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
      throw UsageError("--package-path expects NAME=DIR, got '" + spec + "'");
    options.package_paths.add(spec.substr(0, eq), spec.substr(eq + 1));
  }
  options.floating_base = false;
  const std::string link = args.require("link");
  const model::RobotDescription robot = model::loadUrdf(args.require("urdf"), options);
  for (const auto& body : robot.bodies)
    if (body.link == link) {
      if (body.points.empty())
        throw UsageError("--link: link '" + link + "' has no collision points");
      return body.points;
    }
  std::string known;
  for (const auto& body : robot.bodies)
    known += (known.empty() ? "" : ", ") + body.link;
  throw UsageError("--link: no link with collision geometry named '" + link + "' (links: " + known +
                   ")");
}

int runStpBv(const std::vector<std::string>& argv) {
  const Args args(argv, {"json", "no-volume"},
                  {"urdf", "package-path", "link", "hull", "points", "r", "R", "out", "mesh",
                   "simplify-error", "simplify-vertices"});
  const int sources =
      (args.get("urdf") ? 1 : 0) + (args.get("hull") ? 1 : 0) + (args.get("points") ? 1 : 0);
  if (sources != 1) throw UsageError("give exactly one of --urdf (with --link), --hull, --points");
  if (args.get("link") && !args.get("urdf")) throw UsageError("--link goes with --urdf");

  std::vector<Eigen::Vector3d> points;
  std::string source;
  if (args.get("urdf")) {
    points = pointsFromUrdf(args);
    source = args.require("urdf") + "#" + args.require("link");
  } else if (args.get("hull")) {
    source = args.require("hull");
    points = geometry::readPolyhedronPoints(source);
  } else {
    source = args.require("points");
    points = geometry::readPointsText(source);
  }

  geometry::StpBvOptions options;
  options.r = args.number("r");
  options.R = args.number("R");
  options.allow_larger_R = true;
  geometry::StpBvBuildReport report;
  const geometry::StpBv original = geometry::buildStpBv(points, options, &report);
  // --simplify-error E [--simplify-vertices N]: the bounded simplification (stpbv_simplify.hpp);
  // the file then holds the simplified body, and the JSON says what it cost.
  std::optional<geometry::StpBv> reduced;
  geometry::StpBvSimplifyReport simplify_report;
  if (args.get("simplify-error")) {
    geometry::StpBvSimplifyOptions simplify;
    simplify.max_error = args.number("simplify-error");
    if (!(simplify.max_error > 0))
      throw UsageError("--simplify-error: expected a positive error in metres");
    if (args.get("simplify-vertices")) {
      const double n = args.number("simplify-vertices");
      if (n != static_cast<int>(n) || n < 4)
        throw UsageError("--simplify-vertices: expected a whole number >= 4");
      simplify.max_vertices = static_cast<int>(n);
    }
    reduced = geometry::simplifyStpBv(points, options, simplify, &simplify_report);
  } else if (args.get("simplify-vertices")) {
    throw UsageError("--simplify-vertices goes with --simplify-error (the error bound wins)");
  }
  const geometry::StpBv& stpbv = reduced ? *reduced : original;
  const std::string out = args.require("out");
  geometry::writeStpBvText(stpbv, out);
  if (const auto mesh = args.get("mesh"))
    geometry::writeObj(geometry::tessellateStpBv(stpbv, kVolumeSubdivisions + 1), *mesh);

  const double hull_volume = geometry::computeConvexHull(points).volume;
  // The estimate meshes the volume at two resolutions, within a point budget: at level 3 for
  // every body, a 5000-vertex one took 92 s (6·10⁶ support points); its patches are small enough
  // for level 1, where it takes under a second and states an error of about 1e-5 of the volume.
  // --no-volume skips it.
  const bool with_volume = !args.flag("no-volume");
  const int volume_level =
      geometry::volumeSubdivisions(stpbv, kVolumePointBudget, kVolumeSubdivisions);
  const std::optional<geometry::VolumeEstimate> integrated =
      with_volume ? geometry::integrateStpBvVolume(stpbv) : std::nullopt;
  const geometry::VolumeEstimate volume = !with_volume ? geometry::VolumeEstimate{}
                                          : integrated
                                              ? *integrated
                                              : geometry::estimateStpBvVolume(stpbv, volume_level);
  nlohmann::json result;
  if (reduced) {
    const auto original_volume = geometry::integrateStpBvVolume(original);
    result["simplified"] = {
        {"hull_vertices", simplify_report.hull_vertices},
        {"vertices", simplify_report.vertices},
        {"max_vertices_met", simplify_report.max_vertices_met},
        {"r_grown_by", simplify_report.grown_radius},
        {"support_bound", simplify_report.bound},
        {"volume_increase", original_volume && with_volume && volume.volume > 0
                                ? nlohmann::json(volume.volume / original_volume->volume - 1.0)
                                : nlohmann::json(nullptr)}};
  }
  result["source"] = source;
  result["out"] = out;
  result["patches"] = {{"small", stpbv.smallSphereCount()},
                       {"big", stpbv.bigSphereCount()},
                       {"tori", stpbv.realTorusCount()}};
  result["r"] = stpbv.smallRadius();
  result["R"] = stpbv.bigRadius();
  result["R_requested"] = report.R_requested;
  result["R_enlarged"] = report.R_enlarged;
  result["hull_vertices"] = report.hull_vertices;
  result["dropped_vertices"] = report.dropped_vertices;
  result["faces"] = report.faces;
  result["merged_faces"] = report.merged_faces;
  result["hull_volume"] = hull_volume;
  result["volume"] = with_volume ? nlohmann::json(volume.volume) : nlohmann::json(nullptr);
  result["volume_error"] =
      with_volume ? nlohmann::json(volume.error_estimate) : nlohmann::json(nullptr);
  result["volume_method"] = !with_volume ? nlohmann::json(nullptr)
                            : integrated ? nlohmann::json("patches")
                                         : nlohmann::json("mesh");
  result["volume_subdivisions"] =
      with_volume && !integrated ? nlohmann::json(volume_level) : nlohmann::json(nullptr);
  result["volume_increase"] = with_volume && hull_volume > 0.0
                                  ? nlohmann::json(volume.volume / hull_volume - 1.0)
                                  : nlohmann::json(nullptr);
  result["note"] = report.note;
  result["perturbation"] = report.perturbation;  // m; see geometry::kPerturbationLadder
  if (args.flag("json")) {
    std::cout << result.dump() << "\n";
  } else {
    std::cout << "STP-BV of " << source << " written to " << out << "\n"
              << "  patches: " << stpbv.smallSphereCount() << " small spheres, "
              << stpbv.bigSphereCount() << " big spheres, " << stpbv.realTorusCount() << " tori\n"
              << "  r = " << stpbv.smallRadius() << " m, R = " << stpbv.bigRadius() << " m"
              << (report.R_enlarged ? " (enlarged)" : "") << "\n"
              << "  volume "
              << (with_volume ? std::to_string(volume.volume) + " m^3 (+-" +
                                    std::to_string(volume.error_estimate) + ")"
                              : std::string("not estimated (--no-volume)"))
              << ", hull " << hull_volume << " m^3\n";
    if (!report.note.empty()) std::cout << "  note: " << report.note << "\n";
  }
  return 0;
}

}  // namespace

CLEARANCE_CLI_VERB("stpbv", "build a body's STP-BV and write it (sch text layout)", runStpBv);

}  // namespace clearance::cli
