// parse_superellipsoid: superellipsoid { <e, n> } (POV-Ray 3.7 reference 3.4.2.1.11), read as the
// mesh of common/shapes/superellipsoid.hpp: placed, textured and lit as a mesh is, and like a mesh
// it has no inside for CSG (the flattener refuses it as an operand, FILE:LINE:COL).
#include "common/scene/parser_impl.hpp"
#include "common/shapes/superellipsoid.hpp"

namespace ris::sdl {

void Parser::parse_superellipsoid_body(Node& n) {
  const SourcePos at = peek().pos;
  const DVec3 en = parse_vec3("the superellipsoid exponents <e, n>");
  // Below 1e-3 the powers 2/e overflow double for any coordinate above 1 in magnitude.
  if (!(en.x >= 1e-3 && en.y >= 1e-3 && en.x <= 1e3 && en.y <= 1e3))
    fail(at, "the superellipsoid exponents <e, n> must lie in [0.001, 1000]");
  const SuperellipsoidMesh mesh = tessellate_superellipsoid(en.x, en.y);
  n.kind = Node::Kind::Mesh;
  n.points = mesh.points;
  n.normals = mesh.normals;
  n.faces.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) {
    MeshFace face;
    face.v = f;
    if (glm::length(mesh.normals[f[0]]) > 0.0 && glm::length(mesh.normals[f[1]]) > 0.0 &&
        glm::length(mesh.normals[f[2]]) > 0.0)
      face.n = f;
    n.faces.push_back(face);
  }
}

}  // namespace ris::sdl
