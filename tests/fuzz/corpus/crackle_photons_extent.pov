#version 3.7;
global_settings { photons { spacing 0.02 gather 20, 100 media 10, 2 } }
light_source { <2, 4, -3> rgb 1 photons { refraction on reflection off } }
#declare U = union { sphere { 0, 1 } cylinder { 0, 2*y, 0.5 } rotate 20*x }
#declare Lo = min_extent(U);
#declare Hi = max_extent(U);
camera { location <0, 1, -5> look_at (Lo + Hi) / 2 }
plane { y, -1 pigment { crackle form <1, -1, 0> metric 3 offset 0.1 scale 0.5 } }
object { U no_reflection pigment { mandel 30 exterior 2, 0.5 interior 1, 1 scale 2 } photons { target collect off } }
