#include "clearance/model/mesh_loader.hpp"

#include <assimp/config.h>
#include <assimp/matrix4x4.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "clearance/model/error.hpp"

namespace clearance::model {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw ModelError("mesh '" + path + "': " + what);
}

// assimp stores affine transforms row-major in floats; promote once per node so the accumulated
// product over a deep tree is taken in double.
Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4,  //
      m.b1, m.b2, m.b3, m.b4,     //
      m.c1, m.c2, m.c3, m.c4,     //
      m.d1, m.d2, m.d3, m.d4;
  return out;
}

// Depth-first over the node tree: a mesh is placed by the product of the transforms from the
// root down to every node that instances it (a mesh instanced twice contributes twice). Meshes no
// node refers to are not part of the scene and are skipped, as every renderer does.
void collect(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& parent,
             const std::string& path, std::vector<Eigen::Vector3d>& out) {
  const Eigen::Matrix4d world = parent * toEigen(node.mTransformation);
  const Eigen::Matrix3d linear = world.topLeftCorner<3, 3>();
  const Eigen::Vector3d translation = world.topRightCorner<3, 1>();
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const unsigned index = node.mMeshes[i];
    if (index >= scene.mNumMeshes) {
      fail(path, "node '" + std::string(node.mName.C_Str()) + "' refers to mesh " +
                     std::to_string(index) + " but the file has " +
                     std::to_string(scene.mNumMeshes) + " meshes");
    }
    const aiMesh& mesh = *scene.mMeshes[index];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      const Eigen::Vector3d local(p.x, p.y, p.z);
      if (!local.allFinite()) {
        fail(path, "vertex " + std::to_string(v) + " of mesh '" + mesh.mName.C_Str() +
                       "' is not finite; expected finite coordinates");
      }
      out.emplace_back(linear * local + translation);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    collect(scene, *node.mChildren[c], world, path, out);
  }
}

}  // namespace

std::vector<Eigen::Vector3d> loadMeshVertices(const std::string& path) {
  // assimp's "Unable to open file" says neither that the file is missing nor what was expected;
  // check first so the common mistake (a wrong package path) reads clearly.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    fail(path, "file not found; expected a mesh file (STL, COLLADA .dae, OBJ)");
  }
  if (!std::filesystem::is_regular_file(status)) {
    fail(path, "not a regular file; expected a mesh file (STL, COLLADA .dae, OBJ)");
  }

  Assimp::Importer importer;
  // COLLADA: assimp 5.2 turns a Z_UP or X_UP file into Y_UP by composing a rotation into the root
  // node transform. A robot's meshes are in their link frame whatever <up_axis> says (JVRC-1's
  // convex hulls, built from the same Z_UP files, agree only without the rotation), so keep the
  // file's own frame. The <unit meter=...> scale is applied by assimp on the root node whatever
  // this flag says (checked by the tests), so it is not applied here again.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // A file with bones but no mesh would otherwise get a synthetic skeleton mesh whose vertices
  // are not geometry.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);

  // Only vertex positions are used (collision bodies are point sets, hulled later), so no
  // post-processing step is requested: normals, UVs, vertex welding or triangulation would cost
  // load time and change nothing. assimp picks the importer from the extension case-insensitively
  // and falls back to sniffing the content. Its logger is a silent null logger unless someone
  // creates one, so nothing is printed.
  const aiScene* scene = importer.ReadFile(path, 0u);
  if (scene == nullptr) {
    fail(path, std::string("cannot be read as a mesh (assimp: ") + importer.GetErrorString() +
                   "); expected a valid STL, COLLADA .dae or OBJ file");
  }
  if (scene->mRootNode == nullptr) {
    fail(path, "has no scene graph; expected at least one mesh with vertices");
  }

  std::vector<Eigen::Vector3d> vertices;
  unsigned total = 0;
  for (unsigned i = 0; i < scene->mNumMeshes; ++i)
    total += scene->mMeshes[i]->mNumVertices;
  vertices.reserve(total);
  collect(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), path, vertices);
  if (vertices.empty()) {
    fail(path, "has no vertices (the file holds " + std::to_string(scene->mNumMeshes) +
                   " mesh(es), none with a vertex); expected at least one mesh with vertices");
  }
  return vertices;
}

}  // namespace clearance::model
