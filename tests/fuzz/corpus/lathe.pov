#version 3.7;
global_settings { assumed_gamma 1.0 }
#default { texture { pigment { rgb 0.7 } } }
camera { location <0, 3, -7> look_at <0, 1, 0> }
light_source { <3, 6, -4>, 1 }
lathe { linear_spline 4, <0,0>, <1,0>, <1,1>, <0,1> translate -2.5*x }
lathe { quadratic_spline 6, <0,0>, <0,0.1>, <1,0.3>, <1.2,1.2>, <0.5,1.8>, <0.6,2> sturm }
lathe { cubic_spline 7 <-0.2,-0.2> <0,0> <1,0.2> <1.4,1> <0.7,1.8> <0,2> <0,2.2> rotate 20*z translate 2.5*x }
lathe { bezier_spline 8, <0,0>, <0.8,-0.1>, <1.5,0.4>, <1.3,1>, <1.3,1>, <1.1,1.6>, <0.6,2>, <1,2.6>, scale 0.5 translate <0, 0, 2> }
difference { lathe { 5, <1,0>, <2,0>, <2,1>, <1,1>, <1,0> } sphere { <1.5, 1, 0>, 0.4 } translate <0, 0, -2> }
plane { y, 0 }
