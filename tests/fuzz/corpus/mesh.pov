#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 10 adc_bailout 0 radiosity { count 10 } }
#declare T = texture { pigment { srgb <0.5,0.5,0.5> } finish { emission 2 } }
mesh { triangle { <0,0,0>, <1,0,0>, <0,1,0> texture { T } } smooth_triangle { <0,0,1>, y, <1,0,1>, y, <0,1,1>, z } }
mesh2 { vertex_vectors { 4, <0,0,0>, <1,0,0>, <1,1,0>, <0,1,0> } normal_vectors { 1, z }
  face_indices { 2, <0,1,2>, <0,2,3> } normal_indices { 2, <0,0,0>, <0,0,0> } rotate <10,20,30> }
polygon { 8, <0,0>, <2,0>, <2,2>, <0,2>, <0,0>, <0.5,0.5>, <1,0.5>, <1,1> }
light_source { <0,5,0>, color rgb 1 spotlight point_at <0,0,0> radius 20 falloff 30 tightness 2
  area_light <1,0,0>, <0,0,1>, 4, 4 jitter adaptive 1 circular orient area_illumination on fade_distance 1 fade_power 2 }
light_source { <0,5,0>, 1 parallel point_at 0 shadowless }
#declare V = (clock < 0.5 ? 1 : 2) + vlength(vcross(x, y)) + vdot(<1,2,3>, 1) + pow(2, 3) + max(1, 2, 3);
sphere { <V, sin(pi/2), cos(0)>.x * x, abs(-tan(radians(45))) + sqrt(4) scale <1, 2, 1> }
