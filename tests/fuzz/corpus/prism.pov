#version 3.7;
global_settings { assumed_gamma 1.0 }
#default { texture { pigment { rgb 0.7 } } }
camera { location <0, 4, -6> look_at <0, 0.5, 0> }
light_source { <3, 6, -4>, 1 }
light_source { <-4, 5, -3>, 0.5 }
prism { linear_sweep linear_spline 0, 1, 8, <0,0>, <1,0>, <0,1>, <0,0>, <2,2>, <3,2>, <2,3>, <2,2> pigment { rgb 0.7 } }
prism { quadratic_spline -0.5, 0.5, 8, <-0.7,0.8>, <0,0>, <2,0.2>, <3,1.5>, <1.5,3>, <-0.5,2>, <-0.7,0.8>, <0,0> open translate -x }
prism { cubic_spline 0, 1, 9, <-0.7,0.8>, <0,0>, <2,0.2>, <3,1.5>, <1.5,3>, <-0.5,2>, <-0.7,0.8>, <0,0>, <2,0.2> sturm rotate 30*y }
prism { bezier_spline conic_sweep 0, 1, 8, <0,0>, <1,0>, <1,0>, <1,0>, <1,0>, <1,1>, <1,1>, <0,0> scale 2 }
difference { prism { conic_sweep 0, 1, 4, <-1,-1>, <1,-1>, <1,1>, <-1,1> } sphere { y, 0.5 } translate 2*x }
plane { y, 0 }
