// dof.pov -- depth of field: a diagonal row of diffuse spheres seen through a thin lens focused on
// the middle (green) sphere; the nearer and farther spheres blur more with their distance from the
// focal plane. What it shows: the thin lens, the focal plane and the circle of confusion (ch05).
// Lens: POV-Ray's aperture 0.8 is a lens of radius 0.2 (aperture/4, measured; DESIGN.md). Focus:
// the plane perpendicular to the view at |focal_point - location| = 7.28.
// Light: an isotropic PointLight of intensity 150 W/sr.
// Focal blur antialiases by itself, so render POV-Ray with -A:
//   povray -D -V +W320 +H240 -A +L. +FE +Odof.exr dof.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
#include "ris.inc"

#declare Focus = <0, 0.5, 2>;

camera {
  perspective
  location <0, 1.5, -5>
  look_at Focus
  right x*image_width/image_height
  angle 40
  aperture 0.8
  focal_point Focus
  blur_samples 64
}

PointLight(<3, 6, -4>, 150)

#declare Diffuse = finish { ambient 0 diffuse 1 }
sphere { <-1.2, 0.5, -1.0>, 0.5 texture { pigment { rgb <0.8, 0.2, 0.2> } finish { Diffuse } } }
sphere { <-0.6, 0.5, 0.5>, 0.5 texture { pigment { rgb <0.8, 0.6, 0.2> } finish { Diffuse } } }
sphere { <0.0, 0.5, 2.0>, 0.5 texture { pigment { rgb <0.2, 0.8, 0.2> } finish { Diffuse } } }
sphere { <0.6, 0.5, 3.5>, 0.5 texture { pigment { rgb <0.2, 0.5, 0.8> } finish { Diffuse } } }
sphere { <1.2, 0.5, 5.0>, 0.5 texture { pigment { rgb <0.6, 0.2, 0.8> } finish { Diffuse } } }
plane { y, 0 texture { pigment { rgb 0.5 } finish { Diffuse } } }
