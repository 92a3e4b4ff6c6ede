// smallpt.pov -- Kevin Beason's smallpt scene (www.kevinbeason.com/smallpt, 2008): nine spheres.
// Walls, floor and ceiling are spheres of radius 1e5, a mirror ball and a glass ball (ior 1.5)
// stand on the floor, and the light is an emissive sphere of radius 600 (radiance 12) whose cap
// pokes 0.27 below the ceiling. Values as in smallpt.cpp (diffuse albedos 0.75 / 0.25, mirror and
// glass 0.999). What it shows: a full global-illumination path tracer on the classic scene (ch08 -
// ch11), huge spheres far from the origin (a precision test), and a small emitter found mostly by
// next-event estimation.
// Camera: smallpt's (50, 52, 295.6) looking along (0, -0.042612, -1), image plane half-height 0.5135/2
// at unit distance: direction length 1/0.5135, right = aspect, up = 1. smallpt is right-handed,
// so `right -x*...` (§ 5) keeps the red wall on the left as in its images. smallpt starts its
// camera rays 140 units ahead of the camera, past its black front wall at z = 170; a pinhole
// cannot, so the front wall sits behind the camera at z = 300 instead. It is black (albedo 0, no
// emission), so moving it changes no light path.
// POV-Ray without radiosity never lets an emissive surface light anything: only the light's cap,
// the mirror and the glass show there. Compare with ris only.
//   povray -D -V +W320 +H240 +A0.0 +AM1 +R3 +J +L. +FE +Osmallpt.exr smallpt.pov
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 20 adc_bailout 0 }
#include "ris.inc"

camera {
  location <50, 52, 295.6>
  direction z*1.947420
  right -x*image_width/image_height
  up y
  look_at <50, 52 - 0.042612, 294.6>
}

#declare Matte = finish { ambient 0 diffuse 1 }
sphere { <1e5 + 1, 40.8, 81.6>, 1e5 texture { pigment { rgb <0.75, 0.25, 0.25> } finish { Matte } } }   // left
sphere { <-1e5 + 99, 40.8, 81.6>, 1e5 texture { pigment { rgb <0.25, 0.25, 0.75> } finish { Matte } } } // right
sphere { <50, 40.8, 1e5>, 1e5 texture { pigment { rgb 0.75 } finish { Matte } } }                       // back
sphere { <50, 40.8, -1e5 + 300>, 1e5 texture { pigment { rgb 0 } finish { Matte } } }                   // front
sphere { <50, 1e5, 81.6>, 1e5 texture { pigment { rgb 0.75 } finish { Matte } } }                       // bottom
sphere { <50, -1e5 + 81.6, 81.6>, 1e5 texture { pigment { rgb 0.75 } finish { Matte } } }               // top
sphere { <27, 16.5, 47>, 16.5 texture { pigment { rgb 1 } finish { ambient 0 diffuse 0 reflection 0.999 } } } // mirror
sphere { <73, 16.5, 78>, 16.5                                                                           // glass
  texture { pigment { rgbf <0.999, 0.999, 0.999, 1> }
            finish { ambient 0 diffuse 0 reflection { 0, 1 fresnel on } conserve_energy } }
  interior { ior 1.5 } }
sphere { <50, 681.6 - 0.27, 81.6>, 600                                                                  // light
  texture { pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 12 } } }
