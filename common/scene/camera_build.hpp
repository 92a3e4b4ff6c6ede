// camera_build: POV-Ray's camera rules (docs/povray-semantics.md § 5; parse.cpp Parse_Camera)
// turning the written camera items into the final vectors of a CameraDesc at clock t.
#pragma once

#include <string>
#include <vector>

#include "common/camera/camera.hpp"
#include "common/scene/sdl_tree.hpp"

namespace ris::sdl {

// 1. take location, direction, up, right as written (last wins; defaults 0, z, y, 1.33 x, sky y);
// 2. `angle` a: direction = normalize(direction) |right| / (2 tan(a/2)) (full horizontal FOV);
// 3. `look_at`: D = normalize(look_at - location), R = normalize(cross(sky, D)), U = cross(D, R),
//    lengths restored, right's sign kept from the handedness sign(dot(cross(up, direction), right));
// 4. focal distance |focal_point - location|, or |direction| when omitted;
// 5. the camera's transforms, last; the location is then taken relative to `origin` (Scene::origin).
// Throws SceneError at the camera when the final direction, right and up are linearly dependent
// (no image plane) or beyond float's range. `warnings` (if given) receives what POV-Ray would warn
// about or silently do: vectors that are not perpendicular (a sheared image), and an up parallel
// to direction with look_at (the handedness is 0 and the image mirrored).
CameraDesc build_camera(const CameraSpec& spec, double t, std::vector<std::string>* warnings = nullptr,
                        const DVec3& origin = DVec3(0.0));

}  // namespace ris::sdl
