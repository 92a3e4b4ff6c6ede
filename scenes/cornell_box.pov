// cornell_box.pov -- the Cornell box: diffuse walls (white, red, green), two white blocks, lit by
// one square Lambertian RectLight under the ceiling. What it shows: direct light and soft shadows
// from an area light (ch03), then colour bleeding once paths bounce (ch08-ch11).
// Units: the box's interior is x, z in [-1, 1], y in [0, 2]; its front (z = -1) is open.
// Emitter: 0.5 x 0.5, radiance 25 (power pi * 25 * 0.25 = 19.6 W per channel), facing down.
// POV-Ray renders direct light only (no radiosity): compare it with --max-depth 1.
//   povray -D -V +W320 +H240 +A0.0 +AM1 +R3 +J +L. +FE +Ocornell_box.exr cornell_box.pov
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 10 adc_bailout 0 }
#include "ris.inc"

// Lambertian albedo = pigment x diffuse (DESIGN.md), so every finish is { ambient 0 diffuse 1 }.
#declare Matte = finish { ambient 0 diffuse 1 }
#declare White = texture { pigment { rgb <0.73, 0.73, 0.73> } finish { Matte } }
#declare Red   = texture { pigment { rgb <0.63, 0.065, 0.05> } finish { Matte } }
#declare Green = texture { pigment { rgb <0.14, 0.45, 0.091> } finish { Matte } }

camera {
  perspective
  location <0, 1, -3.9>
  look_at  <0, 1, 0>
  right x*image_width/image_height
  angle 40
}

// Edge1 x Edge2 = x x z = -y: the emitter faces down, 1 cm below the ceiling.
RectLight(<0, 1.99, 0>, x*0.5, z*0.5, 25)

polygon { 5, <-1, 0, -1>, <1, 0, -1>, <1, 0, 1>, <-1, 0, 1>, <-1, 0, -1> texture { White } }   // floor
polygon { 5, <-1, 2, -1>, <1, 2, -1>, <1, 2, 1>, <-1, 2, 1>, <-1, 2, -1> texture { White } }   // ceiling
polygon { 5, <-1, 0, 1>, <1, 0, 1>, <1, 2, 1>, <-1, 2, 1>, <-1, 0, 1> texture { White } }      // back
polygon { 5, <-1, 0, -1>, <-1, 0, 1>, <-1, 2, 1>, <-1, 2, -1>, <-1, 0, -1> texture { Red } }   // left
polygon { 5, <1, 0, -1>, <1, 0, 1>, <1, 2, 1>, <1, 2, -1>, <1, 0, -1> texture { Green } }      // right

box { <-0.3, 0, -0.3>, <0.3, 1.2, 0.3> rotate y*20 translate <-0.35, 0, 0.35> texture { White } }  // tall
box { <-0.3, 0, -0.3>, <0.3, 0.6, 0.3> rotate -y*20 translate <0.4, 0, -0.3> texture { White } }  // short
