// soft_shadow.pov -- a diffuse sphere on a diffuse floor under a large square RectLight, placed to
// the side so that the shadow has a wide penumbra. What it shows: umbra and penumbra of an area
// light, and the variance of area versus solid-angle light sampling (ch03) in the penumbra.
// Emitter: 1.5 x 1.5, radiance 40, centre <-1.5, 4, -1>, facing down (Edge1 x Edge2 = x x z = -y).
//   povray -D -V +W320 +H240 +A0.0 +AM1 +R3 +J +L. +FE +Osoft_shadow.exr soft_shadow.pov
#version 3.7;
global_settings { assumed_gamma 1.0 }
#include "ris.inc"

camera {
  location <0, 2.5, -6>
  look_at  <0, 0.7, 0>
  right x*image_width/image_height
  angle 45
}

RectLight(<-1.5, 4, -1>, x*1.5, z*1.5, 40)

sphere { <0, 1, 0>, 1 texture { pigment { rgb <0.7, 0.3, 0.2> } finish { ambient 0 diffuse 1 } } }
plane { y, 0 texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }
