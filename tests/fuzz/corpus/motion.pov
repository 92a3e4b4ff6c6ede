#version 3.7;
#include "ris.inc"
#include "colors.inc"
camera { location <0,1,-4> look_at <0,1,0> right x*image_width/image_height angle 40 translate clock*<0.1,0,0> }
RectLight(<0,2,0>, <0.5,0,0>, <0,0,-0.5>, rgb 10)
SphereLight(<1,2,0>, 0.2, 5)
PointLight(<-1,2,0>, rgb <1,2,3>)
#declare Ball = sphere { <0,0.5,0>, 0.5 texture { pigment { Red } finish { diffuse 0.8 phong 0.3 phong_size 20 } } }
union { object { Ball translate <clock,0,0> } object { Ball translate <-1,0,0> rotate y*30 } pigment { White } }
plane { y, 0 pigment { rgb 0.5 } finish { reflection { 0, 1 fresnel on } } }
disc { <0,0.01,0>, y, 1, 0.5 pigment { color red 0.2 green 0.3 blue 0.4 } }
box { -1, 1 scale <1,2,3> matrix <1,0,0, 0,1,0, 0,0,1, 0,0,0> pigment { rgbf <1,1,1,0.9> } interior { ior 1.5 } }
